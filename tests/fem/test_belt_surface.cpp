// The coupling surface: nodes lie on the belt surface, the triangles cover it, and forces on the
// nodes reach the control points with their total force unchanged (partition of unity).
#include <catch2/catch.hpp>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_surface.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

TEST_CASE("belt surface: triangles, positions and force lumping", "[fem]") {
  BeltModel model(BeltMesh(test::strip(1.0, 0.4, 6, 3)), test::material(1, 1, 0.5));
  BeltSurface surf(model.mesh(), 2);
  CHECK(surf.node_count() == 13u * 7u);
  CHECK(surf.triangles().size() == 2u * 12u * 6u);
  Eigen::VectorXd x = model.mesh().reference();
  for (int i = 0; i < model.mesh().control_points(); ++i) x[3 * i + 2] = 0.1 * x[3 * i] * x[3 * i];
  const auto p = surf.positions(x);
  std::vector<Vec3> F(p.size());
  Vec3 total = Vec3::Zero();
  for (size_t k = 0; k < p.size(); ++k) {
    F[k] = Vec3(0.1 * k, -0.05, 1.0 + 0.01 * k);
    total += F[k];
  }
  const Eigen::VectorXd f = surf.nodal_loads(model, F);
  Vec3 total_cp = Vec3::Zero();
  for (int i = 0; i < model.mesh().control_points(); ++i) total_cp += f.segment<3>(3 * i);
  CHECK((total_cp - total).norm() < 1e-12 * total.norm());
  CHECK(p.front().x() == Approx(0.0).margin(1e-15));
  CHECK(p.back().x() == Approx(1.0));
  CHECK(p.back().z() == Approx(0.1).epsilon(1e-12));
}
