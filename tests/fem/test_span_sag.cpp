// A pretensioned span on two simple supports under a uniform load. The horizontal tension is the
// end force F exactly (dead load at a free end), so the string sag is z = q l^2/(8 F) and, with
// bending stiffness EI = Dx b, the tensioned-beam sag (simply supported, EI w'''' - F w'' = q):
//   z = q l^2/(8 F) - q EI/F^2 (1 - 1/cosh(k l/2)),  k^2 = F/EI.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {
/// Mid-span sag, span length between the supports, for bending stiffness Dx.
std::pair<double, double> span_sag(double Dx, double F, double q, double b) {
  // vxy = 0: no plate (anticlastic) coupling, so the strip is the beam of the formula.
  BeltModel model(BeltMesh(test::strip(1.0, b, 40, 1)),
                  test::material(Dx, Dx, 0.5 * Dx, 0.0, 6e8, 0.01));
  const auto& mesh = model.mesh();
  BeltProblem prob(model);
  test::simply_support(prob);
  prob.base_load = model.end_line_load(1, Vec3(F / b, 0, 0));
  prob.dead_load = model.traction_load(Vec3(0, 0, -q / b));
  Eigen::VectorXd x = mesh.reference();
  NewtonSolver newton;
  prob.solve_static(newton, x, 2, "span");
  const double L =
      mesh.point(x, mesh.sample(1.0, 0.5 * b)).x() - mesh.point(x, mesh.sample(0.0, 0.5 * b)).x();
  const double z = -mesh.point(x, mesh.sample(0.5, 0.5 * b)).z();
  return {z, L};
}
}  // namespace

TEST_CASE("span sag: negligible bending stiffness gives the string sag q l^2/(8F)", "[fem]") {
  const double F = 10000, q = 800, b = 0.8;  // sag ratio 0.01
  // Dx b = 1e-3 N m2: k l = sqrt(F/EI) = 3162, the bending correction 8 EI/(F l^2) = 8e-7.
  const auto [z, L] = span_sag(1e-3 / b, F, q, b);
  const double z_string = q * L * L / (8 * F);
  std::printf("string span: sag %.6e m, q l^2/(8F) %.6e m, ratio %.5f, sag/l %.4f\n", z, z_string,
              z / z_string, z / L);
  // 2 %: the remaining differences are the load per reference (not horizontal) length
  // and the parabola vs catenary shape, both O((z/l)^2) ~ 1e-4 at z/l = 0.01.
  CHECK(z / z_string == Approx(1.0).epsilon(0.02));
  CHECK(z / L < 0.02);
}

TEST_CASE("span sag: with bending stiffness, against the tensioned-beam solution", "[fem]") {
  const double F = 2000, q = 400, b = 0.8, EI = 100.0;  // k l = 4.47
  const auto [z, L] = span_sag(EI / b, F, q, b);
  const double k = std::sqrt(F / EI);
  const double z_beam = q * L * L / (8 * F) - q * EI / (F * F) * (1 - 1 / std::cosh(0.5 * k * L));
  const double z_string = q * L * L / (8 * F);
  std::printf("tensioned beam: sag %.6e m, beam %.6e m (string %.6e m), ratio %.5f\n", z, z_beam,
              z_string, z / z_beam);
  // The bending correction is 28 % of the string sag here; 1 % leaves room for the geometric
  // nonlinearity (sag ratio 0.0125) that the linear beam formula omits.
  CHECK(z / z_beam == Approx(1.0).epsilon(0.01));
}
