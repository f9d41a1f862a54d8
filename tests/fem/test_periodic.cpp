// Periodic belt ends in x: the periodic B-spline strip whose period P is an extra dof
// conjugate to the axial force T (docs/fem.md, "Periodic ends"). Pretension alone, a span on one
// roll per period, the tangent with the period coupling, and the trough of seed 001 periodic.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"
#include "fullmodel/fem/belt_surface.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "fullmodel/fem/roll_contact.hpp"
#include "fullmodel/fullmodel.hpp"
#include "tangent_check.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {
StripSpec periodic_strip(double length, double width, int ex, int ey) {
  StripSpec s = test::strip(length, width, ex, ey);
  s.periodic_x = true;
  return s;
}
}  // namespace

TEST_CASE("periodic basis: the wrapped columns continue the first ones", "[fem][periodic]") {
  // Non-uniform breakpoints: the periodic extension must repeat the first and last intervals.
  // Degree 3 (C2): shape, slope and curvature continuous across the seam as across any knot
  // (degree 2 is C1: its curvature jumps at the seam as at every knot).
  StripSpec s = periodic_strip(1.0, 0.3, 0, 3);
  s.degree = 3;
  s.breaks_x = {0.0, 0.1, 0.25, 0.45, 0.7, 1.0};
  const BeltMesh mesh(s);
  CHECK(mesh.nx() == 5);
  CHECK(mesh.dofs() == 3 * 5 * mesh.ny() + 1);
  Eigen::VectorXd x = mesh.reference();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int i = 0; i < x.size(); ++i) x[i] += u(rng);
  // Position, slope and curvature at the seam: xi = x0 from the first element, xi = x0 + L from
  // the last, whose value is the image one period P further along x. Both are sums of the same
  // control points (the basis is a translate), so only round-off separates them: 1e-12.
  const double P = mesh.period(x);
  for (double eta : {0.0, 0.13, 0.3}) {
    const auto a = mesh.sample(0.0, eta), b = mesh.sample(1.0, eta);
    CHECK(a.element != b.element);
    const Vec3 d0 = mesh.point(x, b, 0) - mesh.point(x, a, 0) - Vec3(P, 0, 0);
    CHECK(d0.norm() < 1e-12);
    for (int k = 1; k < 6; ++k) CHECK((mesh.point(x, b, k) - mesh.point(x, a, k)).norm() < 1e-12);
  }
  // Linear precision: the reference surface is x = xi exactly, across the seam too.
  for (double xi : {0.0, 0.05, 0.5, 0.93, 1.0})
    CHECK(mesh.point(mesh.reference(), mesh.sample(xi, 0.1)).x() == Approx(xi).margin(1e-14));
}

TEST_CASE("periodic strip under pretension alone: uniform force T/B, stretch T L/(Ex t B)",
          "[fem][periodic]") {
  const double L = 1.0, B = 0.4, T = 5000, E = 1e9, t = 0.01;
  // vxy != 0: the width contracts freely (edges free), which the uniform state must show too.
  BeltModel model(BeltMesh(periodic_strip(L, B, 8, 3)), test::material(1.0, 1.0, 0.5, 0.3, E, t));
  const auto& mesh = model.mesh();
  BeltProblem prob(model);
  NewtonOptions opt;
  opt.relative_tolerance = 1e-12;
  NewtonSolver newton(opt);
  const Eigen::VectorXd x = test::pretension_periodic_in_plane(prob, T, newton);

  // The homogeneous stretch is in the B-spline space (linear in xi, eta), so the discrete
  // solution is the exact one: the nominal axial force per width dpsi/da1 . e_x (A1 = e_x) is
  // T/B at every quadrature point to round-off and solver tolerance (1e-12 relative: the
  // residual is converged to 1e-12 of T).
  double worst = 0;
  for (const auto& s : model.point_states(x))
    worst = std::max(worst, std::abs(s.gradient[0] - T / B) / (T / B));
  std::printf("periodic pretension: max |n_x - T/B|/(T/B) = %.2e\n", worst);
  CHECK(worst < 1e-9);
  // The jump of the images: exact for the St Venant-Kirchhoff law, Ex t B lambda (lambda^2-1)/2
  // = T (uniaxial: the free edges leave S22 = 0), to solver tolerance; and the small-strain
  // T L/(Ex t B), which differs from it by 3 eps/2 relative (eps = 1.25e-3 here): 2.5 eps.
  const double jump = mesh.period(x) - L, eps = T / (E * t * B);
  const double lambda = 1 + jump / L;
  CHECK(0.5 * lambda * (lambda * lambda - 1) == Approx(eps).epsilon(1e-9));
  std::printf("periodic pretension: jump %.9e m, T L/(Ex t B) %.9e m\n", jump, eps * L);
  CHECK(jump == Approx(eps * L).epsilon(2.5 * eps));
}

namespace {
struct PeriodicSpan {
  double sag = 0, span = 0, reaction = 0, applied = 0, seam_slope_jump = 0, mirror = 0;
};
/// A pretensioned belt over one flat roll per period (the roll at x = 0 and its image at P),
/// under its weight plus a uniform load q.
/// Breakpoints on [0, 1] graded towards the seam (the roll): the string kinks there by 8 z/l,
/// which a C1 spline spreads over about one element, lifting the belt near the roll by about
/// (4 z/l) h/4 (2.5 % of the sag at h = 25 mm); 2 mm elements at the roll bring that to 0.2 %.
/// Symmetric about 0 and 0.5, with an element centred on 0.5 (a Greville point there).
std::vector<double> seam_graded_breaks() {
  std::vector<double> half{0.0};  // [0, 0.5 - 0.0125], then the middle element's half
  double h = 0.002;
  while (half.back() + h < 0.5 - 0.0125 - 0.0125) {
    half.push_back(half.back() + h);
    h = std::min(1.3 * h, 0.025);
  }
  half.push_back(0.5 - 0.0125);
  std::vector<double> b = half;
  for (auto it = half.rbegin(); it != half.rend(); ++it) b.push_back(1.0 - *it);
  return b;
}
/// A pretensioned belt over one flat roll per period (the roll at x = 0 and its image at P),
/// under its weight plus a uniform load q.
PeriodicSpan periodic_span(double T, double q, double B) {
  // Dx b = 1e-3 N m2 as in test_span_sag.cpp: the bending correction 8 EI/(T l^2) ~ 1e-6.
  StripSpec spec = periodic_strip(1.0, B, 0, 3);
  spec.breaks_x = seam_graded_breaks();
  BeltModel model(BeltMesh(spec), test::material(1e-3 / B, 1e-3 / B, 0.5e-3 / B, 0.0, 6e8, 0.01));
  const auto& mesh = model.mesh();
  RollContact contact(model, flat_station(0, 0.0, RollSize{1.0, 0.108, 0.005}), {});
  BeltProblem prob(model);
  prob.contributions.push_back(&contact);
  // Held at mid-span (x = 0.5, a mirror plane: the symmetric solution does not move it), the
  // station scaling with the period about it (RollContact::set_period_origin).
  const auto g = mesh.basis_x().greville();
  int column = 0;
  while (g[column] < 0.5 - 1e-12) ++column;
  REQUIRE(g[column] == Approx(0.5).margin(1e-12));
  const int held = mesh.cp(column, mesh.ny() / 2);
  prob.fix(held, 0);
  prob.fix(held, 1);
  contact.set_period_origin(0.5);
  Eigen::VectorXd x = mesh.reference();
  // Lower surface 2e-4 m into the roll top: contact from the start (the nearest Gauss points
  // lie 0.2 mm from the roll line).
  for (int c = 0; c < mesh.control_points(); ++c) x[3 * c + 2] += 0.005 - 2e-4;
  NewtonOptions opt;
  // As the scenes (solver.tangent_shift): while the weightless belt floats on the roll the
  // contact is at its switching point and z is free; the shift vanishes at convergence.
  opt.tangent_shift = 1e-6;
  NewtonSolver newton(opt);
  prob.dead_load = model.period_load(T);
  prob.solve_static(newton, x, 1, "pretension");
  const Eigen::VectorXd load =
      model.gravity_load(Vec3(0, 0, -9.81)) + model.traction_load(Vec3(0, 0, -q / B));
  prob.base_load = prob.dead_load;
  prob.dead_load = load;
  prob.solve_static(newton, x, 2, "load");
  PeriodicSpan out;
  const double eta = 0.5 * B;
  const Vec3 at_roll = mesh.point(x, mesh.sample(0.0, eta));
  out.sag = at_roll.z() - mesh.point(x, mesh.sample(0.5, eta)).z();
  out.span = mesh.period(x);
  const auto f = contact.roll_forces(x);
  out.reaction = -f[0].total.z();
  out.applied = -load.sum();  // z components only
  // Across the seam: slope of the image (xi = L) against the start (xi = 0), and the mirror
  // symmetry of the sag about the roll, z(d) = z(L - d).
  out.seam_slope_jump =
      (mesh.point(x, mesh.sample(1.0, eta), 1) - mesh.point(x, mesh.sample(0.0, eta), 1)).norm();
  for (double d : {0.01, 0.1, 0.3})
    out.mirror = std::max(out.mirror, std::abs(mesh.point(x, mesh.sample(d, eta)).z() -
                                               mesh.point(x, mesh.sample(1.0 - d, eta)).z()));
  return out;
}
}  // namespace

TEST_CASE("periodic span on one roll per period: string sag, equilibrium, seam",
          "[fem][periodic]") {
  const double T = 10000, q = 700, B = 0.8;  // with the belt weight (90 N/m): sag ratio 0.01
  const auto s = periodic_span(T, q, B);
  const double qt = q + 1000 * 0.01 * B * 9.81;
  const double z_string = qt * s.span * s.span / (8 * T);
  std::printf("periodic span: sag %.6e m, q P^2/(8T) %.6e m, ratio %.5f, sag/P %.4f\n", s.sag,
              z_string, s.sag / z_string, s.sag / s.span);
  // 2 % as in test_span_sag.cpp; here the belt also wraps the roll over the angle
  // 2 x 4z/l = 0.08 rad, which shortens the free span by 2 R 4z/l = 4 mm (-0.9 % of the sag)
  // and lowers the belt's tangent points by R (4z/l)^2/2 (+0.4 %), and the C1 spline rounds
  // the kink over the 2 mm elements at the roll (-0.2 %): about -0.7 % estimated, -1.1 % found.
  CHECK(s.sag / z_string == Approx(1.0).epsilon(0.02));
  CHECK(s.sag / s.span < 0.02);
  // Equilibrium: the roll carries the belt weight plus load, 0.1 %; the Newton
  // tolerance (1e-9 of the forces) leaves ~1e-9.
  CHECK(std::abs(s.reaction - s.applied) < 1e-3 * s.applied);
  // Seam: slope continuous to round-off (1e-12; a translate of the same basis), and the belt
  // mirror symmetric about the roll at the seam to the solver tolerance (1e-9 relative of the
  // sag is the Newton residual's level; 1e-6 of the sag is kept as margin).
  CHECK(s.seam_slope_jump < 1e-12);
  CHECK(s.mirror < 1e-6 * s.sag);
}

TEST_CASE("periodic tangent: shell, period coupling and rolls at the seam vs finite differences",
          "[fem][periodic]") {
  BeltModel model(BeltMesh(periodic_strip(0.6, 0.3, 6, 3)),
                  test::material(2.0, 1.0, 0.5, 0.1, 1e5, 0.01), 3.0);
  BeltProblem prob(model);
  RollSize size{0.4, 0.1, 0.01};
  // A roll at the seam (x = 0: both sides), one mid-period (scales with the period), one
  // inclined near the seam's far side.
  std::vector<IdlerRoll> rolls = flat_station(0, 0.0, size, 0.0);
  rolls.push_back(flat_station(1, 0.3, size, 0.0)[0]);
  auto r2 = flat_station(2, 0.55, size, 0.0)[0];
  r2.inner_end = Vec3(0.55, -0.2, -0.05);
  r2.axis = Vec3(0, 1, 0.3).normalized();
  rolls.push_back(r2);
  ContactParameters cp;
  cp.friction = 0.5;
  cp.tangential_penalty_Pa_m = 1e4;  // soft, so that the points stick
  RollContact contact(model, rolls, cp);
  prob.contributions.push_back(&contact);
  prob.dead_load = model.gravity_load(Vec3(0, 0, -9.81)) + model.period_load(3.0);
  const auto& mesh = model.mesh();
  Eigen::VectorXd x = mesh.reference();
  for (int i = 0; i < mesh.control_points(); ++i) {
    x[3 * i + 2] += -0.002 - 0.01 * x[3 * i + 1] + 0.003 * std::cos(2 * M_PI * x[3 * i] / 0.6);
    x[3 * i + 1] += 0.001 * std::sin(2 * M_PI * x[3 * i] / 0.6);
  }
  x[mesh.period_dof()] += 0.004;
  // Commit at a nearby state so that friction has an elastic slip history.
  contact.commit(x + Eigen::VectorXd::Constant(x.size(), 1e-4));
  REQUIRE(contact.roll_forces(x)[0].contact_points > 0);
  REQUIRE(contact.roll_forces(x)[1].contact_points > 0);
  test::check_tangent(prob, x);
}

TEST_CASE("periodic belt surface: closed seam triangles wrap, open one ends on the image",
          "[fem][periodic]") {
  BeltModel model(BeltMesh(periodic_strip(1.0, 0.4, 6, 3)), test::material(1, 1, 0.5));
  const auto& mesh = model.mesh();
  Eigen::VectorXd x = mesh.reference();
  x[mesh.period_dof()] = 1.01;
  const BeltSurface open(mesh, 2), closed(mesh, 2, SurfaceSeam::Closed);
  CHECK(open.node_count() == 13u * 7u);
  CHECK(closed.node_count() == 12u * 7u);
  CHECK(closed.triangles().size() == 2u * 12u * 6u);  // as many cells as nodes along x
  CHECK(closed.seam_triangles().size() == 2u * 6u);
  const auto po = open.positions(x), pc = closed.positions(x);
  CHECK(po[12].x() - po[0].x() == Approx(1.01));  // the last open column: image, P further
  for (int k : closed.seam_triangles()) {
    double lo = 1e9, hi = -1e9;
    for (int n : closed.triangles()[k]) lo = std::min(lo, pc[n].x()), hi = std::max(hi, pc[n].x());
    CHECK(hi - lo > 0.5);  // a seam triangle's nodes are about a period apart (minimum image)
  }
  // Forces on the closed surface keep their total (partition of unity), 1e-12.
  std::vector<Vec3> F(pc.size(), Vec3(0.3, -0.1, 1.0));
  const Eigen::VectorXd f = closed.nodal_loads(model, F);
  Vec3 total = Vec3::Zero();
  for (int c = 0; c < mesh.control_points(); ++c) total += f.segment<3>(3 * c);
  CHECK((total - F.size() * F[0]).norm() < 1e-12 * F.size());
  CHECK_THROWS_AS(BeltSurface(BeltMesh(test::strip(1, 0.4, 6, 3)), 1, SurfaceSeam::Closed),
                  std::invalid_argument);
}
