#pragma once
// The belt's equations as Newton sees them: internal forces of the BeltModel plus configuration-
// dependent contributions (roll contact, end moments) against dead loads times a load factor,
// with prescribed dofs. Static load stepping lives here; implicit dynamics in
// generalized_alpha.hpp builds on the same pieces.
#include <vector>

#include "belt_model.hpp"
#include "force_contribution.hpp"
#include "newton_solver.hpp"

namespace beltlab::fem {

/// Where a static load ramp stands after a converged increment: with the belt state and the
/// contributions' history, all that its next increment reads (a restart file saves it,
/// docs/restart.md "The static scenes"). Trivially copyable.
struct LoadRamp {
  double load_factor = 0;    // reached
  double increment = 0;      // of the next increment: a failed one halves it for the rest
  double min_increment = 0;  // a failure below twice this stops the ramp (1/64 of the first)
  bool recovered = false;    // an increment was halved and the ramp went on
  /// From lambda0 to 1 in `steps` equal increments.
  static LoadRamp start(double lambda0, int steps);
  bool done() const { return load_factor >= 1.0 - 1e-12; }
};

class BeltProblem {
 public:
  explicit BeltProblem(const BeltModel& model);

  const BeltModel& model() const { return model_; }
  /// 1 for prescribed dofs (their value is whatever x holds).
  std::vector<char> fixed;
  /// Dead load (N per dof), scaled by the load factor, on top of the constant base load
  /// (the loads of earlier phases, e.g. pretension before gravity).
  Eigen::VectorXd dead_load, base_load;
  /// Non-owning; must outlive the problem's use.
  std::vector<ForceContribution*> contributions;

  /// Fixes component c (0 x, 1 y, 2 z) of control point cp.
  void fix(int cp, int component) { fixed[3 * cp + component] = 1; }
  /// Static equilibrium at load factor lambda.
  NewtonSystem static_system(double load_factor) const;
  /// Internal + contribution forces at x (what the dead load must balance), N per dof.
  Eigen::VectorXd resisting_forces(const Eigen::VectorXd& x) const;
  /// Ramps the load factor from 0 to 1 in `steps` equal increments (halving a failing increment
  /// down to 1/64 of it before giving up); commits contributions after each converged step.
  /// Returns the total Newton iterations.
  int solve_static(NewtonSolver& newton, Eigen::VectorXd& x, int steps, const std::string& label,
                   double lambda_start = 0.0,
                   const std::function<void(double lambda)>& on_step = nullptr);
  /// The same ramp from `ramp` on (LoadRamp::start, or a ramp a restart file saved), kept up to
  /// date; after_increment(ramp) after each converged increment and its commit, with the state
  /// the next increment starts from. Continuing a saved ramp repeats the unbroken ramp's
  /// increments exactly (sizes after a halving included).
  int solve_static(NewtonSolver& newton, Eigen::VectorXd& x, LoadRamp& ramp,
                   const std::string& label,
                   const std::function<void(const LoadRamp& ramp)>& after_increment);
  void commit(const Eigen::VectorXd& x);
  /// ForceContribution::begin_step for every contribution.
  void begin_step(double dt_s, double evaluation_fraction);

 private:
  const BeltModel& model_;
};

}  // namespace beltlab::fem
