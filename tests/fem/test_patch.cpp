// Patch tests on a distorted (non-uniform knot) mesh. Membrane: a finite homogeneous in-plane
// deformation x = F X imposed on the boundary must be reproduced exactly inside, with the same
// Green-Lagrange strain at every quadrature point (the kinematics are exact for any stretch).
// Bending: the linearised plate problem with a quadratic deflection (constant curvature)
// imposed on the two outer rings of control points (deflection and slope) must be reproduced
// inside. Both to round-off: quadratic B-splines contain linear and quadratic fields exactly.
#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {
StripSpec distorted() {
  StripSpec s;
  s.breaks_x = {0.0, 0.13, 0.2, 0.45, 0.61, 1.0};
  s.breaks_y = {0.0, 0.1, 0.32, 0.4, 0.7};
  return s;
}
bool on_ring(const BeltMesh& m, int i, int j, int depth) {
  return i < depth || j < depth || i >= m.nx() - depth || j >= m.ny() - depth;
}
}  // namespace

TEST_CASE("patch test: membrane, finite homogeneous deformation", "[fem]") {
  BeltModel model(BeltMesh(distorted()), test::material(1.0, 0.8, 0.3, 0.25, 1e6, 0.01));
  const auto& mesh = model.mesh();
  BeltProblem prob(model);
  Eigen::Matrix3d F;
  F << 1.2, 0.15, 0, -0.05, 0.9, 0, 0, 0, 1;
  Eigen::VectorXd x = mesh.reference(), exact = x;
  for (int c = 0; c < mesh.control_points(); ++c) exact.segment<3>(3 * c) = F * x.segment<3>(3 * c);
  for (int j = 0; j < mesh.ny(); ++j)
    for (int i = 0; i < mesh.nx(); ++i)
      if (on_ring(mesh, i, j, 1))
        for (int k = 0; k < 3; ++k) {
          prob.fix(mesh.cp(i, j), k);
          x[3 * mesh.cp(i, j) + k] = exact[3 * mesh.cp(i, j) + k];
        }
  NewtonSolver newton;
  newton.solve(prob.static_system(0.0), x, "membrane patch");
  CHECK((x - exact).lpNorm<Eigen::Infinity>() < 1e-12);
  // Every point carries E = (F^T F - I)/2 (covariant = Cartesian here: flat, unit metric).
  const Eigen::Matrix3d E = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
  for (const auto& s : model.point_states(x)) {
    CHECK(std::abs(s.membrane_strain[0] - E(0, 0)) < 1e-12);
    CHECK(std::abs(s.membrane_strain[1] - E(1, 1)) < 1e-12);
    CHECK(std::abs(s.membrane_strain[2] - 2 * E(0, 1)) < 1e-12);
    CHECK(s.curvature.norm() < 1e-10);
  }
}

TEST_CASE("patch test: bending, constant curvature (linearised plate)", "[fem]") {
  BeltModel model(BeltMesh(distorted()), test::material(2.0, 1.0, 0.4, 0.3, 1e6, 0.01));
  const auto& mesh = model.mesh();
  const double kx = 0.3, ky = -0.2, kxy = 0.1;
  auto w = [&](double X, double Y) {
    return 0.5 * kx * X * X + 0.5 * ky * Y * Y + kxy * X * Y + 0.1 * X - 0.2 * Y;
  };
  // Control values of the quadratic w: tensor-product interpolation at the Greville points.
  auto collocation = [](const BSplineBasis& b) {
    const auto g = b.greville();
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(b.functions(), b.functions());
    for (int i = 0; i < b.functions(); ++i) {
      const int e = b.element_of(g[i]);
      const auto v = b.evaluate(e, g[i]);
      for (int a = 0; a <= b.degree(); ++a) C(i, b.first_function(e) + a) = v.d[0][a];
    }
    return C;
  };
  const auto gx = mesh.basis_x().greville(), gy = mesh.basis_y().greville();
  Eigen::MatrixXd W(mesh.nx(), mesh.ny());
  for (int i = 0; i < mesh.nx(); ++i)
    for (int j = 0; j < mesh.ny(); ++j) W(i, j) = w(gx[i], gy[j]);
  const Eigen::MatrixXd Cx = collocation(mesh.basis_x()), Cy = collocation(mesh.basis_y());
  const Eigen::MatrixXd Z =
      Cx.partialPivLu().solve(Cy.partialPivLu().solve(W.transpose()).transpose());
  Eigen::VectorXd u = Eigen::VectorXd::Zero(mesh.dofs());
  for (int i = 0; i < mesh.nx(); ++i)
    for (int j = 0; j < mesh.ny(); ++j) u[3 * mesh.cp(i, j) + 2] = Z(i, j);
  // Tangent at the flat, stress-free reference: the linear plate stiffness.
  Eigen::VectorXd f;
  SparseMatrix K = model.pattern().zero_matrix();
  model.internal_forces(mesh.reference(), nullptr, f, &K);
  std::vector<char> fixed(mesh.dofs(), 0);
  for (int j = 0; j < mesh.ny(); ++j)
    for (int i = 0; i < mesh.nx(); ++i)
      for (int k = 0; k < 3; ++k)
        if (on_ring(mesh, i, j, 2) || k < 2) fixed[3 * mesh.cp(i, j) + k] = 1;
  // Solve K_ff u_f = -K_fb u_b.
  const Eigen::MatrixXd Kd(K);
  std::vector<int> fr, bd;
  for (int d = 0; d < mesh.dofs(); ++d) (fixed[d] ? bd : fr).push_back(d);
  Eigen::MatrixXd Kff(fr.size(), fr.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(fr.size());
  for (size_t a = 0; a < fr.size(); ++a) {
    for (size_t b = 0; b < fr.size(); ++b) Kff(a, b) = Kd(fr[a], fr[b]);
    for (int b : bd) rhs[a] -= Kd(fr[a], b) * u[b];
  }
  const Eigen::VectorXd uf = Kff.ldlt().solve(rhs);
  double err = 0;
  for (size_t a = 0; a < fr.size(); ++a) err = std::max(err, std::abs(uf[a] - u[fr[a]]));
  INFO("max interior deflection error " << err);
  CHECK(err < 1e-12);
}
