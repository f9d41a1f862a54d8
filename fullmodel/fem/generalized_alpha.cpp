#include "generalized_alpha.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"

namespace beltlab::fem {

GeneralizedAlpha::GeneralizedAlpha(BeltProblem& problem, double rho) : prob_(problem) {
  if (!(rho >= 0 && rho <= 1))
    throw InputError("generalised-alpha spectral radius rho_inf = " + std::to_string(rho) +
                     ": allowed [0, 1]");
  // Chung & Hulbert (1993), eqs. 25 and 17: second order, unconditionally stable.
  am_ = (2 * rho - 1) / (rho + 1);
  af_ = rho / (rho + 1);
  gamma_ = 0.5 - am_ + af_;
  beta_ = 0.25 * (1 - am_ + af_) * (1 - am_ + af_);
}

Eigen::VectorXd GeneralizedAlpha::resisting(const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                                            SparseMatrix* K, double cK, double cC, bool& symmetric,
                                            Eigen::VectorXd* f_measured,
                                            Eigen::VectorXd* f_rate) const {
  Eigen::VectorXd f;
  prob_.model().internal_forces(x, &v, f, K, cK, cC, f_rate);
  // The Coriolis term of a moving belt adds cC G, G unsymmetric, to the tangent.
  if (K && cC != 0 && prob_.model().belt_speed() != 0) symmetric = false;
  if (f_measured) f_measured->setZero(f.size());
  Eigen::VectorXd before;
  for (const auto* c : prob_.contributions) {
    const bool measured =
        f_measured && std::find(measured_.begin(), measured_.end(), c) != measured_.end();
    // A measured contribution's force is what its add() changed f by: f itself is summed as
    // without the measurement, to the bit (the difference's round-off, 1e-16 of |f| per dof,
    // is far below any energy the balance resolves).
    if (measured) before = f;
    c->add(x, f, K, symmetric, cK);
    if (measured) *f_measured += f - before;
  }
  return f;
}

void GeneralizedAlpha::start(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double t) {
  x_ = x;
  v_ = v;
  t_ = t;
  bool sym = true;
  const Eigen::VectorXd r = prob_.base_load + prob_.dead_load - resisting(x, v, nullptr, 1, 0, sym);
  SparseMatrix M = prob_.model().mass();
  BlockPattern::fix_dofs(M, prob_.fixed);
  Eigen::VectorXd rf = r;
  for (Eigen::Index i = 0; i < rf.size(); ++i)
    if (prob_.fixed[i]) rf[i] = 0;
  SparseDirectSolver solver;
  if (!solver.solve(M, rf, a_, true)) throw InstabilityError("mass matrix is singular");
}

void GeneralizedAlpha::restore(const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& a, double t) {
  const Eigen::Index n = prob_.model().dofs();
  if (x.size() != n || v.size() != n || a.size() != n)
    throw std::invalid_argument("GeneralizedAlpha::restore: a state of " +
                                std::to_string(x.size()) + " dofs for a belt of " +
                                std::to_string(n));
  x_ = x;
  v_ = v;
  a_ = a;
  t_ = t;
}

std::string GeneralizedAlpha::reuse_key(double dt) const {
  // The iteration matrix of a step depends on the problem, dt and the method's parameters
  // (the (1 - am) / (beta dt^2) M term dominates it): steps that agree in these may share a
  // factorisation (modified Newton, NewtonOptions::reuse_factorisation).
  std::ostringstream key;
  key.precision(17);
  key << "generalised-alpha " << static_cast<const void*>(&prob_) << " dt " << dt << " rho " << am_
      << " " << af_;
  return key.str();
}

NewtonReport GeneralizedAlpha::step(NewtonSolver& newton, double dt, double lambda) {
  const Eigen::VectorXd x0 = x_, v0 = v_, a0 = a_;
  const double b = beta_, g = gamma_, am = am_, af = af_;
  auto kinematics = [=](const Eigen::VectorXd& x1, Eigen::VectorXd& v1, Eigen::VectorXd& a1) {
    a1 = (x1 - x0 - dt * v0) / (b * dt * dt) - (0.5 / b - 1.0) * a0;
    v1 = v0 + dt * ((1 - g) * a0 + g * a1);
  };
  NewtonSystem sys;
  sys.pattern = &prob_.model().pattern().zero_pattern();
  sys.fixed = prob_.fixed;
  sys.reuse_key = reuse_key(dt);
  const SparseMatrix& M = prob_.model().mass();
  // The measured contributions' force and f_int's rate part at the last evaluation, and the x1
  // they were made at.
  Eigen::VectorXd measured_f, rate_f, measured_at;
  const bool measure = !measured_.empty(), damping = measure_damping_;
  sys.evaluate = [&, dt](const Eigen::VectorXd& x1, Eigen::VectorXd& r, SparseMatrix* K,
                         bool& symmetric, double& scale) {
    Eigen::VectorXd v1, a1;
    kinematics(x1, v1, a1);
    const Eigen::VectorXd xf = (1 - af) * x1 + af * x0, vf = (1 - af) * v1 + af * v0;
    const Eigen::VectorXd am_acc = (1 - am) * a1 + am * a0;
    const Eigen::VectorXd f =
        resisting(xf, vf, K, 1 - af, (1 - af) * g / (b * dt), symmetric,
                  measure ? &measured_f : nullptr, damping ? &rate_f : nullptr);
    if (measure || damping) measured_at = x1;
    const Eigen::VectorXd inertia = M * am_acc;
    r = prob_.base_load + lambda * prob_.dead_load - inertia - f;
    if (K) *K += ((1 - am) / (b * dt * dt)) * M;
    // The loads in play: inertia, the internal forces (1 %: they hold the pretension, whose
    // round-off must not set the tolerance), and the external loads, base and dead.
    scale =
        std::max({inertia.norm(), f.norm() * 1e-2, prob_.dead_load.norm(), prob_.base_load.norm()});
  };
  // The forces are evaluated at the alpha_f point, (1 - af) of the way through the step.
  prob_.begin_step(dt, 1 - af);
  // Predictor: constant velocity.
  Eigen::VectorXd x1 = x0 + dt * v0;
  for (Eigen::Index i = 0; i < x1.size(); ++i)
    if (prob_.fixed[i]) x1[i] = x0[i];
  const auto rep = newton.solve(sys, x1, "dynamic step at t = " + std::to_string(t_ + dt) + " s");
  Eigen::VectorXd v1, a1;
  kinematics(x1, v1, a1);
  measured_work_J_ = 0;
  damping_work_J_ = 0;
  // The solve's last evaluation is almost always at the converged x1 (an accepted iterate);
  // where it was not (a rejected trial), the forces are evaluated there, before the commit:
  // the contributions' friction state is still the step's.
  const bool evaluated_at_x1 = measured_at.size() == x1.size() && measured_at == x1;
  if ((measure || damping) && !evaluated_at_x1) {
    const Eigen::VectorXd xf = (1 - af) * x1 + af * x0;
    if (measure) {
      measured_f = Eigen::VectorXd::Zero(x1.size());
      bool symmetric = true;
      for (const auto* c : measured_) c->add(xf, measured_f, nullptr, symmetric);
    }
    if (damping) {
      const Eigen::VectorXd vf = (1 - af) * v1 + af * v0;
      Eigen::VectorXd f_total;
      prob_.model().internal_forces(xf, &vf, f_total, nullptr, 1.0, 0.0, &rate_f);
    }
  }
  if (measure) measured_work_J_ = -measured_f.dot(x1 - x0);
  if (damping) damping_work_J_ = rate_f.dot(x1 - x0);
  x_ = x1;
  v_ = v1;
  a_ = a1;
  t_ += dt;
  prob_.commit(x_);
  return rep;
}

}  // namespace beltlab::fem
