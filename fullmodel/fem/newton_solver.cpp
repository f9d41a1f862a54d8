#include "newton_solver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace beltlab::fem {

namespace {
double free_norm(const Eigen::VectorXd& r, const std::vector<char>& fixed) {
  double s = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (!fixed[i]) s += r[i] * r[i];
  return std::sqrt(s);
}
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

NewtonReport NewtonSolver::solve(const NewtonSystem& sys, Eigen::VectorXd& x,
                                 const std::string& label) {
  NewtonReport rep;
  const auto& fixed = sys.fixed;
  SparseMatrix K = sys.pattern;
  Eigen::VectorXd r, r_trial, dx, x_trial;
  bool symmetric = true;
  double scale = 0;
  auto evaluate = [&](const Eigen::VectorXd& at, Eigen::VectorXd& res, SparseMatrix* Kp) {
    const auto t0 = std::chrono::steady_clock::now();
    if (Kp) Kp->coeffs().setZero();
    bool sym = true;
    double sc = 0;
    sys.evaluate(at, res, Kp, sym, sc);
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
    std::ostringstream m;
    m << "Newton solve of step '" << label << "' did not converge: " << why << " after "
      << rep.iterations << " iterations; residual history |r| (N):";
    for (double v : rep.residuals) m << " " << v;
    m << "; tolerance " << std::max(opt_.relative_tolerance * scale, opt_.absolute_tolerance)
      << " N";
    if (!opt_.failure_state_path.empty()) {
      std::ofstream f(opt_.failure_state_path);
      f << "# beltlab FEM state at Newton failure, step '" << label << "'\n"
        << "# dof,x_m,residual_N\n";
      f.precision(17);
      for (Eigen::Index i = 0; i < x.size(); ++i) f << i << "," << x[i] << "," << r[i] << "\n";
      m << "; state saved to " << opt_.failure_state_path;
    }
    throw NewtonFailure(m.str(), rep);
  };
  for (;;) {
    rep.residuals.push_back(rn);
    const double tol = std::max(opt_.relative_tolerance * scale, opt_.absolute_tolerance);
    if (rn <= tol) break;
    if (rep.iterations >= opt_.max_iterations) fail("iteration limit reached");
    if (!std::isfinite(rn)) fail("non-finite residual");
    BlockPattern::fix_dofs(K, fixed);
    if (opt_.tangent_shift > 0) {
      double d = 0;
      int nd = 0;
      for (Eigen::Index i = 0; i < K.outerSize(); ++i)
        if (!fixed[i]) d += std::abs(K.coeff(i, i)), ++nd;
      const double mu = opt_.tangent_shift * std::min(1.0, rn / r0) * d / std::max(nd, 1);
      for (Eigen::Index i = 0; i < K.outerSize(); ++i)
        if (!fixed[i]) K.coeffRef(i, i) += mu;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!linear_.solve(K, r, dx, symmetric)) fail("singular tangent (structure not restrained?)");
    rep.solve_s += seconds_since(t0);
    ++rep.iterations;
    ++total_iterations_;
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

}  // namespace beltlab::fem
