#include "newton_solver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/atomic_file.hpp"
#include "core/options_validity.hpp"

namespace beltlab::fem {

namespace {

/// The pseudo-transient shift K + mu I on the free dofs, mu = shift |r|/|r0| times the mean
/// free diagonal (Kelley & Keyes 1998, header): strong while far from the solution, gone at it.
void shift_tangent(SparseMatrix& K, const std::vector<char>& fixed, double shift, double rn,
                   double r0) {
  if (!(shift > 0)) return;
  double d = 0;
  int nd = 0;
  for (Eigen::Index i = 0; i < K.outerSize(); ++i)
    if (!fixed[i]) d += std::abs(K.coeff(i, i)), ++nd;
  const double mu = shift * std::min(1.0, rn / r0) * d / std::max(nd, 1);
  for (Eigen::Index i = 0; i < K.outerSize(); ++i)
    if (!fixed[i]) K.coeffRef(i, i) += mu;
}

}  // namespace

namespace {
double free_norm(const Eigen::VectorXd& r, const std::vector<char>& fixed) {
  double s = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (!fixed[i]) s += r[i] * r[i];
  return std::sqrt(s);
}
/// The test at the top of every Newton iteration, with the residual norm rn recorded: true once
/// rn <= max(relative_tolerance x the force scale, absolute_tolerance); otherwise `fail` (which
/// throws) at the iteration limit or for a non-finite residual.
template <class Fail>
bool converged(const NewtonOptions& opt, NewtonReport& rep, double rn, double scale,
               const Fail& fail) {
  rep.residuals.push_back(rn);
  const double tol = std::max(opt.relative_tolerance * scale, opt.absolute_tolerance);
  if (rn <= tol) return true;
  if (rep.iterations >= opt.max_iterations) fail("iteration limit reached");
  if (!std::isfinite(rn)) fail("non-finite residual");
  return false;
}
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// Returns the note for the diagnosis: where the state went, or why it could not be saved.
std::string save_failure_state(const std::string& path, const std::string& label,
                               const Eigen::VectorXd& x, const Eigen::VectorXd& r) {
  std::ostringstream f;
  f << "# beltlab FEM state at Newton failure, step '" << label << "'\n"
    << "# dof,x_m,residual_N\n";
  f.precision(17);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    f << i << "," << x[i] << "," << (i < r.size() ? r[i] : NAN) << "\n";
  try {
    write_file_atomically(path, f.str());
  } catch (const OutputError& e) {
    return "; the state could not be saved: " + std::string(e.what());
  }
  return "; state saved to " + path;
}
}  // namespace

bool NewtonOptions::IsValid(std::string* why) const {
  if (!(reuse_contraction > 0 && reuse_contraction < 1))
    return invalid(
        why, "Newton reuse_contraction " + std::to_string(reuse_contraction) +
                 ": allowed (0, 1) (the residual must fall in every modified Newton iteration)");
  if (reuse_max_solves < 0)
    return invalid(why, "Newton reuse_max_solves " + std::to_string(reuse_max_solves) +
                            ": allowed 0 (no limit) or more");
  if (!(max_increment >= 0))
    return invalid(why, "Newton max_increment " + std::to_string(max_increment) +
                            " m: allowed 0 (no limit) or more");
  if (symmetric_iteration_matrix && !reuse_factorisation)
    return invalid(why,
                   "Newton symmetric_iteration_matrix without reuse_factorisation: the symmetric "
                   "approximation is an iteration matrix of the modified Newton only; enable "
                   "reuse_factorisation");
  return true;
}

void NewtonSolver::limit_increment(Eigen::VectorXd& dx) const {
  // A trust region on the displacements: far from the solution (a belt meeting its rolls, a
  // pretension applied at once) the linearised step can be many elements long and land where
  // the residual is orders of magnitude higher, from where Newton crawls back (trough_empty at
  // 4 m/s, bench/RESULTS.md). Its direction is kept, its length bounded.
  if (!(opt_.max_increment > 0)) return;
  const double n = dx.lpNorm<Eigen::Infinity>();
  if (n > opt_.max_increment) dx *= opt_.max_increment / n;
}

std::string NewtonSolver::failure_diagnosis(const std::string& what, const std::string& label,
                                            const std::string& why, const NewtonReport& rep,
                                            double scale, const Eigen::VectorXd& x,
                                            const Eigen::VectorXd& r) const {
  std::ostringstream m;
  m << what << " of step '" << label << "' did not converge: " << why << " after " << rep.iterations
    << " iterations; residual history |r| (N):";
  for (double v : rep.residuals) m << " " << v;
  m << "; tolerance " << std::max(opt_.relative_tolerance * scale, opt_.absolute_tolerance) << " N";
  if (!opt_.failure_state_path.empty())
    m << save_failure_state(opt_.failure_state_path, label, x, r);
  return m.str();
}

const HeldFactorisation* NewtonSolver::held_factorisation() const {
  return linear_.has_factorisation() && !held_.key.empty() ? &held_ : nullptr;
}

bool NewtonSolver::restore_held_factorisation(HeldFactorisation held) {
  drop_held();
  if (held.key.empty() || !linear_.factorise(held.matrix, held.symmetric)) return false;
  held_ = std::move(held);
  return true;
}

void NewtonSolver::drop_held() {
  linear_.forget_factorisation();
  held_ = {};
}

NewtonReport NewtonSolver::solve(const NewtonSystem& sys, Eigen::VectorXd& x,
                                 const std::string& label) {
  std::string why;
  if (!opt_.IsValid(&why)) throw InputError(why);
  if (!sys.pattern || sys.pattern->rows() != x.size() || sys.pattern->cols() != x.size())
    throw std::invalid_argument("NewtonSolver::solve: the system's pattern must be a square " +
                                std::to_string(x.size()) + " x " + std::to_string(x.size()) +
                                " matrix (one row and column per unknown)");
  if (opt_.reuse_factorisation) return solve_modified(sys, x, label);
  drop_held();  // the factorisations below are not kept for reuse
  NewtonReport rep;
  const auto& fixed = sys.fixed;
  SparseMatrix K = *sys.pattern;
  Eigen::VectorXd r, r_trial, dx, x_trial;
  bool symmetric = true;
  double scale = 0;
  auto evaluate = [&](const Eigen::VectorXd& at, Eigen::VectorXd& res, SparseMatrix* Kp) {
    const auto t0 = std::chrono::steady_clock::now();
    if (Kp) Kp->coeffs().setZero();
    bool sym = true;
    double sc = 0;
    sys.evaluate(at, res, Kp, sym, sc);
    ++rep.residual_evaluations;
    if (Kp) ++rep.tangent_evaluations;
    for (Eigen::Index i = 0; i < res.size(); ++i)
      if (fixed[i]) res[i] = 0;
    if (Kp) {
      symmetric = sym;
      scale = sc;
    }
    rep.assemble_s += seconds_since(t0);
    const double n = free_norm(res, fixed);
    return std::isfinite(n) ? n : INFINITY;
  };
  double rn = evaluate(x, r, &K);
  const double r0 = rn;
  auto fail = [&](const std::string& why) {
    throw NewtonFailure(failure_diagnosis("Newton solve", label, why, rep, scale, x, r), rep);
  };
  for (;;) {
    if (converged(opt_, rep, rn, scale, fail)) break;
    BlockPattern::fix_dofs(K, fixed);
    shift_tangent(K, fixed, opt_.tangent_shift, rn, r0);
    const auto t0 = std::chrono::steady_clock::now();
    if (!linear_.solve(K, r, dx, symmetric)) fail("singular tangent (structure not restrained?)");
    ++rep.factorisations;
    rep.solve_s += seconds_since(t0);
    ++rep.iterations;
    ++total_iterations_;
    limit_increment(dx);
    // Line search on |r|. In the first iterations of a step a full Newton step may raise |r|
    // (the linearised membrane strain misses the w'^2/2 term of a rotating thin shell; the next
    // iteration removes it), so a bounded rise is accepted there; later iterations backtrack
    // until |r| decreases (Armijo condition on |r|^2).
    const bool monotone = rep.iterations > opt_.nonmonotone_iterations;
    // The full step is evaluated with its tangent: accepted (the usual case), it is the next
    // iterate's; rejected, the shorter trials need the residual only.
    auto accept = [&](double rt, double a) {
      return monotone ? rt < (1.0 - 1e-4 * a) * rn
                      : rt < opt_.residual_growth_limit * std::max(rn, r0);
    };
    double alpha = 1.0;
    x_trial = x + dx;
    double rn_trial = evaluate(x_trial, r_trial, &K);
    if (accept(rn_trial, 1.0)) {
      x.swap(x_trial);
      r.swap(r_trial);
      rn = rn_trial;
    } else {
      for (int h = 1; h <= opt_.line_search_halvings; ++h) {
        alpha *= 0.5;
        x_trial = x + alpha * dx;
        rn_trial = evaluate(x_trial, r_trial, nullptr);
        if (accept(rn_trial, alpha)) break;
      }
      if (!std::isfinite(rn_trial)) fail("non-finite residual along the Newton direction");
      x = x_trial;
      rn = evaluate(x, r, &K);
    }
    if (opt_.verbose || std::getenv("BELTLAB_NEWTON_VERBOSE")) {
      Eigen::Index imax = 0;
      dx.cwiseAbs().maxCoeff(&imax);
      std::fprintf(stderr, "newton %s it %d |r| %.3e alpha %.3g |dx| %.3e (dof %ld) %s\n",
                   label.c_str(), rep.iterations, rn, alpha, dx.lpNorm<Eigen::Infinity>(),
                   static_cast<long>(imax), linear_.last_method().c_str());
    }
    // Round-off floor: an increment at the level of the coordinates' round-off with a residual
    // far below where it started is converged (stiff membranes leave |r| ~ eps E t).
    const double step = (alpha * dx).lpNorm<Eigen::Infinity>();
    if (step <= opt_.increment_tolerance * (1.0 + x.lpNorm<Eigen::Infinity>()) &&
        rn <= 1e-3 * std::max(r0, rep.residuals.front())) {
      rep.residuals.push_back(rn);
      break;
    }
  }
  return rep;
}

NewtonReport NewtonSolver::solve_modified(const NewtonSystem& sys, Eigen::VectorXd& x,
                                          const std::string& label) {
  NewtonReport rep;
  const auto& fixed = sys.fixed;
  // K takes the pattern at the first tangent evaluation: most solves reuse a held
  // factorisation and evaluate none.
  SparseMatrix K, Ks;
  Eigen::VectorXd r, r_trial, dx, x_trial;
  bool symmetric = true;
  // Evaluates the residual (and, if Kp, the tangent) at `at`; returns |r| and its force scale.
  auto evaluate = [&](const Eigen::VectorXd& at, Eigen::VectorXd& res, SparseMatrix* Kp,
                      double& sc) {
    const auto t0 = std::chrono::steady_clock::now();
    if (Kp && Kp->rows() == 0) *Kp = *sys.pattern;
    if (Kp) Kp->coeffs().setZero();
    bool sym = true;
    sc = 0;
    sys.evaluate(at, res, Kp, sym, sc);
    for (Eigen::Index i = 0; i < res.size(); ++i)
      if (fixed[i]) res[i] = 0;
    if (Kp) symmetric = sym;
    ++rep.residual_evaluations;
    if (Kp) ++rep.tangent_evaluations;
    rep.assemble_s += seconds_since(t0);
    const double n = free_norm(res, fixed);
    return std::isfinite(n) ? n : INFINITY;
  };
  // The held factorisation serves this solve if it was made for the same equations (key, size)
  // and has not reached its solve limit.
  const bool reusable = linear_.has_factorisation() && !sys.reuse_key.empty() &&
                        held_.key == sys.reuse_key && held_.size == x.size() &&
                        (opt_.reuse_max_solves == 0 || held_.solves < opt_.reuse_max_solves);
  if (!reusable) drop_held();
  double scale = 0;
  // tangent_at_x: K holds the tangent at x (it was evaluated there).
  bool tangent_at_x = !reusable;
  double rn = evaluate(x, r, tangent_at_x ? &K : nullptr, scale);
  const double r0 = rn;
  // fresh: the held factorisation was made at the current x (its step is a Newton step).
  bool fresh = false, refactorise = !reusable;
  auto fail = [&](const std::string& why) {
    const std::string m = failure_diagnosis("Newton solve (modified, reused factorisation)", label,
                                            why, rep, scale, x, r);
    drop_held();
    throw NewtonFailure(m, rep);
  };
  if (reusable) ++held_.solves;
  for (;;) {
    if (converged(opt_, rep, rn, scale, fail)) break;
    if (refactorise) {
      if (!tangent_at_x) {
        rn = evaluate(x, r, &K, scale);
        tangent_at_x = true;
      }
      BlockPattern::fix_dofs(K, fixed);
      shift_tangent(K, fixed, opt_.tangent_shift, rn, r0);
      const auto t0 = std::chrono::steady_clock::now();
      const bool symmetric_part = !symmetric && opt_.symmetric_iteration_matrix;
      if (symmetric_part) {
        Ks = SparseMatrix(K.transpose());
        Ks += K;
        Ks *= 0.5;
      }
      const SparseMatrix& M = symmetric_part ? Ks : K;
      const bool ok = linear_.factorise(M, symmetric || symmetric_part);
      rep.solve_s += seconds_since(t0);
      if (!ok) fail("singular tangent (structure not restrained?)");
      ++rep.factorisations;
      // Its source is kept (a copy, cheap against the factorisation) for a restart file.
      held_.matrix = M;
      held_.symmetric = symmetric || symmetric_part;
      held_.key = sys.reuse_key;
      held_.size = x.size();
      held_.solves = 1;
      fresh = true;
      refactorise = false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!linear_.solve_factorised(r, dx)) fail("non-finite solution of the linear system");
    rep.solve_s += seconds_since(t0);
    ++rep.iterations;
    ++total_iterations_;
    limit_increment(dx);
    x_trial = x + dx;
    double sc_trial = 0;
    double rn_trial = evaluate(x_trial, r_trial, nullptr, sc_trial);
    double alpha = 1.0;
    if (fresh) {
      // A Newton step (the factorisation is of the tangent at x): the full iteration's
      // acceptance and line search (solve() above).
      const bool monotone = rep.iterations > opt_.nonmonotone_iterations;
      auto accept = [&](double rt, double a) {
        return monotone ? rt < (1.0 - 1e-4 * a) * rn
                        : rt < opt_.residual_growth_limit * std::max(rn, r0);
      };
      if (!accept(rn_trial, 1.0)) {
        for (int h = 1; h <= opt_.line_search_halvings; ++h) {
          alpha *= 0.5;
          x_trial = x + alpha * dx;
          rn_trial = evaluate(x_trial, r_trial, nullptr, sc_trial);
          if (accept(rn_trial, alpha)) break;
        }
        if (!std::isfinite(rn_trial)) fail("non-finite residual along the Newton direction");
      }
      // A shortened step or a poor contraction: the tangent has changed, take it again.
      refactorise = alpha < 1.0 || !(rn_trial <= opt_.reuse_contraction * rn);
      x.swap(x_trial);
      r.swap(r_trial);
      rn = rn_trial;
      scale = sc_trial;
      tangent_at_x = false;
      fresh = false;
    } else if (rn_trial < (1.0 - 1e-4) * rn) {
      // A chord step that lowered |r|: accepted; refactorised at the new iterate if it
      // contracted by less than reuse_contraction.
      refactorise = !(rn_trial <= opt_.reuse_contraction * rn);
      x.swap(x_trial);
      r.swap(r_trial);
      rn = rn_trial;
      scale = sc_trial;
      tangent_at_x = false;
    } else {
      // The reused factorisation no longer gives a descent step: rejected, refactorise at x.
      refactorise = true;
      alpha = 0;
    }
    if (opt_.verbose || std::getenv("BELTLAB_NEWTON_VERBOSE")) {
      Eigen::Index imax = 0;
      dx.cwiseAbs().maxCoeff(&imax);
      std::fprintf(stderr,
                   "newton(modified) %s it %d |r| %.3e alpha %.3g |dx| %.3e (dof %ld) %s%s\n",
                   label.c_str(), rep.iterations, rn, alpha, dx.lpNorm<Eigen::Infinity>(),
                   static_cast<long>(imax), linear_.last_method().c_str(),
                   refactorise ? " refactorise" : "");
    }
    const double step = (alpha * dx).lpNorm<Eigen::Infinity>();
    if (alpha > 0 && step <= opt_.increment_tolerance * (1.0 + x.lpNorm<Eigen::Infinity>()) &&
        rn <= 1e-3 * std::max(r0, rep.residuals.front())) {
      rep.residuals.push_back(rn);
      break;
    }
  }
  return rep;
}

}  // namespace beltlab::fem
