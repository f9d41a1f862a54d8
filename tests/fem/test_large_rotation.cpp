// A cantilever strip under an end moment rolls up into a full circle (the classic large-rotation
// benchmark; e.g. Ibrahimbegovic & Frey, or Kiendl et al. 2009 for Kirchhoff-Love IGA): with
// curvature kappa = M/(Dx b), the tip is at x = sin(kappa L)/kappa, z = (1 - cos(kappa L))/kappa.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"
#include "fullmodel/fem/end_moment.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

TEST_CASE("large rotation: an end moment rolls a cantilever into a full circle", "[fem]") {
  const double L = 1.0, b = 0.1, Dx = 1.0;
  const double EI = Dx * b;
  // vxy = 0: no anticlastic coupling, so the strip bends into an exact cylinder.
  BeltModel model(BeltMesh(test::strip(L, b, 64, 2)), test::material(Dx, 1.0, 0.5, 0.0, 1e7, 0.01));
  BeltProblem prob(model);
  const auto& mesh = model.mesh();
  for (int j = 0; j < mesh.ny(); ++j)
    for (int i = 0; i < 2; ++i)  // two rows: position and slope clamped
      for (int c = 0; c < 3; ++c) prob.fix(mesh.cp(i, j), c);
  const double M_full = 2 * M_PI * EI / L;
  EndMoment moment(model, Vec3(0, -1, 0), M_full);
  prob.contributions.push_back(&moment);
  Eigen::VectorXd x = mesh.reference();
  NewtonSolver newton;
  const int steps = 40;
  double max_err = 0;
  const auto tip = mesh.sample(L, 0.5 * b);
  for (int k = 1; k <= steps; ++k) {
    const double M = M_full * k / steps;
    moment.set_moment(M);
    newton.solve(prob.static_system(0.0), x, "end moment " + std::to_string(k));
    prob.commit(x);
    const double kappa = M / EI;
    const Vec3 p = mesh.point(x, tip);
    const double xe = std::sin(kappa * L) / kappa, ze = (1 - std::cos(kappa * L)) / kappa;
    max_err = std::max(max_err, std::hypot(p.x() - xe, p.z() - ze) / L);
    if (k % 10 == 0)
      std::printf(
          "M/M_circle = %.2f: tip (%.5f, %.5f) m, exact (%.5f, %.5f) m, rotation %.1f deg\n",
          double(k) / steps, p.x(), p.z(), xe, ze, moment.rotation(x) * 180 / M_PI);
  }
  std::printf("large rotation: max tip error / L = %.3e, Newton iterations %lld\n", max_err,
              newton.total_iterations());
  // 1 % of L, over the whole path up to the closed circle.
  CHECK(max_err < 0.01);
  CHECK(moment.rotation(x) == Approx(2 * M_PI).epsilon(0.01));
}
