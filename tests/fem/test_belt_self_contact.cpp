// Belt self-contact in the overlap of a rolled belt (fullmodel/fem/belt_self_contact.hpp): a
// strip rolled into a spiral whose layers are a known distance apart, so that the penalty's
// pressure, the contact area, the balance of the forces and the tangent have exact values.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_self_contact.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

TEST_CASE("belt self-contact: spiral layers at a known distance", "[fem][self_contact]") {
  // Strip 0.2 m x 0.7 m, 5 mm elements across, t = 8 mm; one turn is 0.63 m, on an element
  // boundary, so the overlap [0.63, 0.7] of the inner layer lies over [0, 0.07] of the outer.
  const double L = 0.2, W = 0.7, t = 0.008, turn = 0.63, kn = 1e9;
  const double r0 = turn / (2 * M_PI);
  // Penetration: the layers' radial distance is t - delta; below 5 % of t, where the tangent is
  // the full consistent one.
  const double delta = 3e-4;
  StripSpec spec = test::strip(L, W, 4, 140);
  const BeltMesh mesh0(spec);
  OverlapZone zone;
  zone.turn_length_m = turn;
  zone.inner_width_m = zone.outer_width_m = 0.1;
  const auto coupled = BeltSelfContact::coupled_control_points(mesh0, zone);
  BeltModel model(mesh0, test::material(1.0, 1.0, 0.5, 0.0, 1e8, t), 0.0, coupled);
  const auto& mesh = model.mesh();
  // Archimedean spiral r = r0 - (t - delta) eta / turn: a point and the point one turn further
  // in are t - delta apart radially at the same angle.
  const double g0 = t - delta;
  const auto spiral = [&](double eta) {
    const double phi = eta / r0, r = r0 - g0 * eta / turn;
    return Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
  };
  const Eigen::VectorXd x = mesh.shaped(spiral);
  const BeltSelfContact contact(model, zone, kn);

  // The closest-point distance is the radial one times cos(alpha), alpha the spiral's pitch
  // angle (g0 / turn per radian of arc, 0.012 rad: a 7e-5 relative difference).
  const double alpha = std::atan(g0 / turn);
  const double penetration = t - g0 * std::cos(alpha);
  // The inner layer's quadrature points over the outer layer: those with eta > turn, each
  // weighted by the edge ramp, a smoothstep over the outer layer's first element (h = 5 mm).
  int over = 0;
  double area = 0;
  const double h_edge = W / 140;
  for (const auto& q : model.quadrature())
    if (q.eta > turn) {
      ++over;
      const double v = std::min(1.0, (q.eta - turn) / h_edge);
      area += q.area * v * v * (3 - 2 * v);
    }
  const auto s = contact.summary(x);
  std::printf(
      "self-contact spiral: %d points in contact (%d expected), force %.4f N (k_n delta A "
      "= %.4f N), max penetration %.4e m (%.4e)\n",
      s.points_in_contact, over, s.normal_force_N, kn * penetration * area, s.max_penetration_m,
      penetration);
  CHECK(s.points_in_contact == over);
  CHECK(s.points_projected == over);
  // 1 %: the quadratic spline through the spiral's Greville points deviates from it by about
  // h^2 / (8 r) = 3e-5 m, by the same amount on both layers to within their 8 % difference of
  // radius and position along the spiral, so the distance is off by a few 1e-6 m, 1 % of delta.
  CHECK(s.normal_force_N == Approx(kn * penetration * area).epsilon(0.01));
  CHECK(s.max_penetration_m == Approx(penetration).epsilon(0.01));

  // Action and reaction: sum_a N_a = 1 on both layers, so the forces on the belt sum to zero
  // (round-off of ~1e4 terms of the force's size: 1e-10 of it).
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.dofs());
  SparseMatrix K = model.pattern().zero_matrix();
  bool sym = true;
  contact.add(x, f, &K, sym);
  Vec3 net = Vec3::Zero();
  for (int c = 0; c < mesh.control_points(); ++c) net += f.segment<3>(3 * c);
  CHECK(net.norm() < 1e-10 * s.normal_force_N);

  // The tangent against central differences of f along random directions (every dof, both
  // layers, sliding included): consistent to the differences' accuracy.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd d(model.dofs());
    for (int i = 0; i < d.size(); ++i) d[i] = u(rng);
    const double h = 1e-8;
    Eigen::VectorXd fp = Eigen::VectorXd::Zero(model.dofs()), fm = fp;
    contact.add(x + h * d, fp, nullptr, sym);
    contact.add(x - h * d, fm, nullptr, sym);
    const Eigen::VectorXd fd = (fp - fm) / (2 * h), Kd = K * d;
    const double err = (fd - Kd).norm() / Kd.norm();
    std::printf("self-contact tangent, random direction %d: |K d - fd| / |K d| = %.2e\n", trial,
                err);
    // 1e-5: central differences with h = 1e-8 m against penetrations of 3e-4 m (truncation
    // (h / pen)^2, round-off 1e-16 f / (h K) ~ 1e-7); the projection converges to 1e-11 m.
    CHECK(err < 1e-5);
  }
}

TEST_CASE("belt self-contact: layers apart do not touch; overlapping zones are refused",
          "[fem][self_contact]") {
  const double W = 0.7, t = 0.008, turn = 0.63, r0 = turn / (2 * M_PI);
  StripSpec spec = test::strip(0.2, W, 2, 70);
  OverlapZone zone;
  zone.turn_length_m = turn;
  zone.inner_width_m = zone.outer_width_m = 0.1;
  BeltModel model(BeltMesh(spec), test::material(1.0, 1.0, 0.5, 0.0, 1e8, t), 0.0,
                  BeltSelfContact::coupled_control_points(BeltMesh(spec), zone));
  const auto spiral = [&](double eta) {
    const double phi = eta / r0, r = r0 - 1.5 * t * eta / turn;
    return Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
  };
  const BeltSelfContact contact(model, zone, 1e9);
  const auto s = contact.summary(model.mesh().shaped(spiral));
  CHECK(s.points_in_contact == 0);
  CHECK(s.points_projected > 0);
  // Min distance 1.5 t within the spline's deviation (about 1e-4 m at 10 mm elements).
  CHECK(s.min_distance_m == Approx(1.5 * t).margin(2e-4));
  // Zones that reach into each other (0.4 + 0.4 > 0.7) would let one layer touch itself.
  OverlapZone wide = zone;
  wide.inner_width_m = wide.outer_width_m = 0.4;
  CHECK_THROWS_WITH(BeltSelfContact(model, wide, 1e9), Catch::Contains("share control points"));
}
