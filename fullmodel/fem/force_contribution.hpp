#pragma once
// A configuration-dependent force on the belt besides its own elasticity: roll contact, an end
// moment. It adds to the internal force (the force the belt must balance) and its tangent.
#include <Eigen/Core>

#include "block_pattern.hpp"

namespace beltlab::fem {

class ForceContribution {
 public:
  virtual ~ForceContribution() = default;
  /// Adds the force at x to f (same sign as the internal force: r = f_ext - f) and, if K is
  /// given, tangent_scale df/dx to K. Clears `symmetric` if its tangent is unsymmetric.
  virtual void add(const Eigen::VectorXd& x, Eigen::VectorXd& f, SparseMatrix* K, bool& symmetric,
                   double tangent_scale = 1.0) const = 0;
  /// Called before a dynamic step of dt_s, whose forces are evaluated at the fraction
  /// evaluation_fraction of the step (generalised-alpha's 1 - alpha_f) and committed at its end:
  /// what a history variable carried by the moving material needs (RollContact). Static solves
  /// do not call it.
  virtual void begin_step(double dt_s, double evaluation_fraction) {}
  /// Called when a step has converged at x (history variables such as friction slip).
  virtual void commit(const Eigen::VectorXd& x) {}
  /// Scale of its force for the Newton tolerance, N.
  virtual double force_scale() const { return 0.0; }
};

}  // namespace beltlab::fem
