#pragma once
// The assembled tangent of a BeltProblem against central finite differences of its residual
// (shared by the tangent tests of open and periodic strips).
#include <catch2/catch.hpp>

#include "fullmodel/fem/belt_problem.hpp"

namespace beltlab::fem::test {

inline void check_tangent(const BeltProblem& prob, const Eigen::VectorXd& x) {
  const auto sys = prob.static_system(1.0);
  SparseMatrix K = *sys.pattern;
  Eigen::VectorXd r;
  bool sym = true;
  double scale = 0;
  sys.evaluate(x, r, &K, sym, scale);
  const Eigen::MatrixXd Kd = Eigen::MatrixXd(K);
  const double h = 1e-7;
  double max_err = 0, max_k = Kd.cwiseAbs().maxCoeff();
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x, rp, rm;
    xp[i] += h;
    xm[i] -= h;
    sys.evaluate(xp, rp, nullptr, sym, scale);
    sys.evaluate(xm, rm, nullptr, sym, scale);
    const Eigen::VectorXd col = -(rp - rm) / (2 * h);
    max_err = std::max(max_err, (col - Kd.col(i)).cwiseAbs().maxCoeff());
  }
  INFO("max |K - K_fd| = " << max_err << ", max |K| = " << max_k);
  // Central differences with h = 1e-7 on forces of size ~|K| h: relative 1e-6 is their accuracy.
  CHECK(max_err < 1e-6 * max_k);
}

}  // namespace beltlab::fem::test
