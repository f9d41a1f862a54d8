#pragma once
// Implicit dynamics of the belt: the generalised-alpha method (Chung & Hulbert, J. Appl. Mech.
// 60, 1993) with the high-frequency spectral radius rho_inf as its one parameter
// (rho_inf = 1: trapezoidal rule, no numerical damping; lower values damp the mesh modes).
// Equilibrium at the intermediate point: M a(n+1-am) + f_int(x(n+1-af), v(n+1-af))
// + contributions(x(n+1-af)) = f_ext, solved for x(n+1) by Newton; Kelvin-Voigt and mass-
// proportional damping enter through f_int (BeltModel::internal_forces).
#include <string>
#include <vector>

#include "belt_problem.hpp"

namespace beltlab::fem {

class GeneralizedAlpha {
 public:
  GeneralizedAlpha(BeltProblem& problem, double rho_inf);
  /// Starts at (x, v); the initial acceleration is solved from M a = f_ext - f(x, v).
  void start(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double t = 0.0);
  /// Puts back a state (x, v, a at time t) saved from position(), velocity(), acceleration() and
  /// time() after a step: the next step reads nothing else of the integrator (a restart,
  /// docs/restart.md). std::invalid_argument if the sizes differ from the problem's.
  void restore(const Eigen::VectorXd& x, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
               double t);
  /// One step of dt with the dead load times `load_factor` (plus the base load).
  NewtonReport step(NewtonSolver& newton, double dt, double load_factor = 1.0);
  /// The NewtonSystem::reuse_key of this integrator's steps of dt: steps with the same key may
  /// share a modified Newton factorisation. It names this problem in this process (its
  /// address), so a restart file does not store it: a resumed run asks for its own.
  std::string reuse_key(double dt) const;

  const Eigen::VectorXd& position() const { return x_; }
  const Eigen::VectorXd& velocity() const { return v_; }
  const Eigen::VectorXd& acceleration() const { return a_; }
  double time() const { return t_; }
  double alpha_m() const { return am_; }
  double alpha_f() const { return af_; }

  /// From the next step on, measures the work that these force contributions (rolls, the belt's
  /// self-contact, end moments) do on the belt in each step: -sum_c f_c(x_f) . (x(n+1) - x(n)),
  /// the forces as the scheme applies them (at the alpha_f point, with the friction state of
  /// the step, before its commit). Penalty contact stores energy and friction dissipates it, so
  /// an energy balance of the belt needs this work (coupling::CouplingBalance). Taken from the
  /// Newton solve's evaluation at the converged state (another evaluation only where the last
  /// one was elsewhere); an empty list turns it off.
  void measure_work_of(std::vector<const ForceContribution*> contributions) {
    measured_ = std::move(contributions);
  }
  /// That work over the last step, J (0 when nothing is measured).
  double measured_work_J() const { return measured_work_J_; }
  /// From the next step on (or off), measures the work the belt's own damping (Kelvin-Voigt,
  /// mass-proportional, and on a moving belt the Coriolis force: the part of f_int linear in v,
  /// BeltModel::internal_forces's f_rate) does in each step, f_rate(x_f, v_f) . (x(n+1) - x(n)),
  /// as the scheme applies it; endpoint powers would count a mode ringing at the step's Nyquist
  /// frequency as dissipating. Taken from the same evaluation as measure_work_of's work.
  void measure_damping_work(bool on) { measure_damping_ = on; }
  /// That work over the last step, J, positive when dissipated (0 when not measured).
  double damping_work_J() const { return damping_work_J_; }

 private:
  /// f_int(x, v) + contributions(x); with f_measured, the measured contributions' part of it
  /// is also set there (measure_work_of); with f_rate, f_int's part linear in v
  /// (measure_damping_work).
  Eigen::VectorXd resisting(const Eigen::VectorXd& x, const Eigen::VectorXd& v, SparseMatrix* K,
                            double cK, double cC, bool& symmetric,
                            Eigen::VectorXd* f_measured = nullptr,
                            Eigen::VectorXd* f_rate = nullptr) const;
  BeltProblem& prob_;
  double am_, af_, beta_, gamma_;
  Eigen::VectorXd x_, v_, a_;
  double t_ = 0;
  std::vector<const ForceContribution*> measured_;
  double measured_work_J_ = 0;
  bool measure_damping_ = false;
  double damping_work_J_ = 0;
};

}  // namespace beltlab::fem
