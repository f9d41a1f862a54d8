// NewtonOptions::max_increment, the trust region on the Newton increment (docs/fem.md, "Newton
// increment limit"). The analytic case is Newton's classic failure: the root of atan(x - c) = 0
// from |x0 - c| above 1.39, where each full step overshoots further (x1 - c = (x0 - c) -
// (1 + (x0 - c)^2) atan(x0 - c): from 3 to -9.5, then to 124, ...). Bounding the step keeps the
// iterates where the tangent describes the residual, and Newton converges to the known root.
#include <catch2/catch.hpp>
#include <cmath>

#include "fullmodel/fem/newton_solver.hpp"

using namespace beltlab;

namespace {

// Two uncoupled dofs, r_i = -atan(x_i - c_i) (r = f_ext - f_int with f_int = atan(x - c)), the
// tangent -dr/dx = diag(1 / (1 + (x - c)^2)): symmetric positive definite (CHOLMOD).
struct AtanSystem {
  Eigen::Vector2d c{0.7, -1.2};
  double longest_increment = 0;  // |x_trial - x|_inf over the evaluations, m
  Eigen::VectorXd last_x;
  fem::SparseMatrix pattern;
  fem::NewtonSystem system() {
    fem::NewtonSystem s;
    pattern.resize(2, 2);
    pattern.insert(0, 0) = 1;
    pattern.insert(1, 1) = 1;
    pattern.makeCompressed();
    s.pattern = &pattern;
    s.fixed.assign(2, 0);
    s.evaluate = [this](const Eigen::VectorXd& x, Eigen::VectorXd& r, fem::SparseMatrix* K,
                        bool& symmetric, double& scale) {
      if (last_x.size() == 2)
        longest_increment = std::max(longest_increment, (x - last_x).lpNorm<Eigen::Infinity>());
      r.resize(2);
      for (int i = 0; i < 2; ++i) {
        const double u = x[i] - c[i];
        r[i] = -std::atan(u);
        if (K) K->coeffRef(i, i) = 1.0 / (1.0 + u * u);
      }
      if (K) last_x = x;  // the iterate the next trial steps from
      symmetric = true;
      scale = 1.0;  // |atan| <= pi/2: the residual's own scale
    };
    return s;
  }
};

}  // namespace

TEST_CASE("Newton increment limit: atan from far away converges to the root", "[fem][newton]") {
  const Eigen::Vector2d start(0.7 + 3.0, -1.2 - 2.5);  // 3 and 2.5 from the roots
  SECTION("without the limit the full steps run away") {
    AtanSystem a;
    fem::NewtonSolver newton;  // max_increment = 0: no limit
    newton.options().max_iterations = 40;
    Eigen::VectorXd x = start;
    // The non-monotone first iterations accept the overshoots (|r| stays below pi/2, far
    // under the growth limit), after which the iterates are so far out that the halvings of
    // the line search cannot bring a step back into the basin: no convergence in 40.
    CHECK_THROWS_AS(newton.solve(a.system(), x, "atan"), fem::NewtonFailure);
  }
  SECTION("with a 0.5 limit Newton converges quadratically once inside the basin") {
    AtanSystem a;
    fem::NewtonSolver newton;
    newton.options().max_increment = 0.5;
    newton.options().max_iterations = 40;
    Eigen::VectorXd x = start;
    const fem::NewtonReport rep = newton.solve(a.system(), x, "atan");
    // The root is exact (atan(0) = 0); the tolerance is the solver's (1e-9 of the unit
    // scale), and |x - c| = |atan(x - c)| near the root.
    CHECK(std::abs(x[0] - a.c[0]) < 1e-9);
    CHECK(std::abs(x[1] - a.c[1]) < 1e-9);
    // No trial moved any dof by more than the limit (round-off aside).
    CHECK(a.longest_increment <= 0.5 * (1 + 1e-12));
    // 3 / 0.5 = 6 bounded steps to the basin, then a few Newton steps: well under 40.
    CHECK(rep.iterations <= 15);
  }
  SECTION("a negative limit is refused, naming the option") {
    fem::NewtonOptions o;
    o.max_increment = -1;
    std::string why;
    CHECK_FALSE(o.IsValid(&why));
    CHECK_THAT(why, Catch::Contains("max_increment"));
  }
}
