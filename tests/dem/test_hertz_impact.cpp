// Verification 1: elastic Hertz normal impact against Hertz theory
// (Johnson, Contact Mechanics, 1985, section 11.4):
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),  F_max = 4/3 E* sqrt(R*) delta_max^1.5,
//   t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5),
// sphere-sphere (two sizes, two materials) and sphere-plane, no gravity, e = 1.
#include <catch2/catch.hpp>

#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

// dt = t_c / 500. Velocity Verlet is second order: the extreme values of a smooth contact
// history sampled every dt are off by O((dt/t_c)^2) ~ 1e-5 relative, and the interpolated
// contact duration by O(dt^2) too; even unsampled, a duration would be off by at most
// dt/t_c = 0.2 %. Either way far below the 1 % tolerance, which therefore tests the force law
// (stiffness, effective radius, mass and modulus) and not the discretisation.
constexpr double kStepsPerContact = 500;
// Tolerance of the issue: 1 %.
constexpr double kTol = 0.01;

// The options of an impact: no gravity, kStepsPerContact steps over the Hertz contact time, a
// 40 mm box; damping 0: none, 1: restitution damping (with e = 1).
DemOptions impact_options(const HertzTheory& th, int damping) {
  DemOptions o;
  o.gravity = Vec3::Zero();
  o.dt = th.duration / kStepsPerContact;
  o.domain_min = Vec3(-0.02, -0.02, -0.02);
  o.domain_max = Vec3(0.02, 0.02, 0.02);
  o.law.damping = damping == 0 ? DampingModel::None : DampingModel::Restitution;
  return o;
}

}  // namespace

TEST_CASE("Hertz impact sphere-sphere: overlap, force, duration", "[dem][hertz]") {
  ThreadScope one_thread(1);
  const int ma = GENERATE(0, 1, 2);
  const int mb = GENERATE(0, 2);
  const double v = GENERATE(0.3, 3.0);
  const int damp = GENERATE(0, 1);  // none, or restitution damping with e = 1
  const Mat A = kMats[ma], B = kMats[mb];
  const double r1 = 5e-3, r2 = 3e-3;
  const double m1 = sphere_mass(r1, A.density), m2 = sphere_mass(r2, B.density);
  const double m_eff = m1 * m2 / (m1 + m2), r_eff = r1 * r2 / (r1 + r2);
  const HertzTheory th(m_eff, r_eff, E_eff(A, B), v);

  MaterialTable t;
  const int ia = add_material(t, A);
  const int ib = ma == mb ? ia : add_material(t, B);
  PairProperties pp;
  pp.restitution = 1.0;
  pp.friction = 0.5;
  t.set_pair(ia, ia, pp);
  t.set_pair(ia, ib, pp);
  t.set_pair(ib, ib, pp);
  DemSystem sys(impact_options(th, damp), t);
  // Head-on along x, each moving with its share of v so that the centre of mass rests; gap
  // of 0.1 delta_max so the contact begins within a few steps.
  const double gap = 0.1 * th.delta_max;
  sys.particles().add(Vec3(-r1 - gap / 2, 0, 0), Vec3(v * m2 / (m1 + m2), 0, 0), Vec3::Zero(), r1,
                      A.density, ia);
  sys.particles().add(Vec3(r2 + gap / 2, 0, 0), Vec3(-v * m1 / (m1 + m2), 0, 0), Vec3::Zero(), r2,
                      B.density, ib);
  const ImpactResult r = run_impact(sys, static_cast<long>(3 * kStepsPerContact));
  REQUIRE(r.separated);
  INFO(A.name << "-" << B.name << " v=" << v << " damping " << damp << ": overlap err "
              << rel_err(r.max_overlap, th.delta_max) << ", force err "
              << rel_err(r.max_force, th.force_max) << ", duration err "
              << rel_err(r.duration, th.duration));
  CHECK(rel_err(r.max_overlap, th.delta_max) < kTol);
  CHECK(rel_err(r.max_force, th.force_max) < kTol);
  CHECK(rel_err(r.duration, th.duration) < kTol);
  // The impact speed the DEM records at the contact's onset: without gravity the spheres
  // approach at exactly v until they touch (1e-12: the round-off of splitting v by the masses).
  CHECK(sys.max_impact_speed() == Approx(v).epsilon(1e-12));
}

TEST_CASE("Hertz impact sphere-plane: overlap, force, duration", "[dem][hertz]") {
  ThreadScope one_thread(1);
  const int ma = GENERATE(0, 1, 2);
  const int mw = GENERATE(1, 2);
  const double v = GENERATE(0.3, 3.0);
  const int damp = GENERATE(0, 1);
  const Mat A = kMats[ma], W = kMats[mw];
  const double r = 4e-3;
  const double m = sphere_mass(r, A.density);
  const HertzTheory th(m, r, E_eff(A, W), v);

  MaterialTable t;
  const int ia = add_material(t, A);
  const int iw = t.add_material({std::string(W.name) + "_wall", W.density, W.E, W.nu});
  PairProperties pp;
  pp.restitution = 1.0;
  t.set_pair(ia, ia, pp);
  t.set_pair(ia, iw, pp);
  DemSystem sys(impact_options(th, damp), t);
  auto plane = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1));
  plane->set_material(iw);
  sys.add_wall(std::move(plane));
  sys.particles().add(Vec3(0, 0, r + 0.1 * th.delta_max), Vec3(0, 0, -v), Vec3::Zero(), r,
                      A.density, ia);
  const ImpactResult res = run_impact(sys, static_cast<long>(3 * kStepsPerContact));
  REQUIRE(res.separated);
  const double vz = sys.particles().velocity[0].z();
  INFO(A.name << " on " << W.name << " v=" << v << " damping " << damp << ": overlap err "
              << rel_err(res.max_overlap, th.delta_max) << ", force err "
              << rel_err(res.max_force, th.force_max) << ", duration err "
              << rel_err(res.duration, th.duration) << ", rebound " << vz / v);
  CHECK(rel_err(res.max_overlap, th.delta_max) < kTol);
  CHECK(rel_err(res.max_force, th.force_max) < kTol);
  CHECK(rel_err(res.duration, th.duration) < kTol);
  // e = 1: the rebound speed equals the impact speed (Verlet is symplectic; 1e-4 is ~10x the
  // O((dt/t_c)^2) energy error of one contact sampled at 500 steps).
  CHECK(std::abs(vz / v - 1.0) < 1e-4);
  // The recorded impact speed is the approach speed at the onset, v exactly (no gravity, no
  // force before the contact); the rebound is no new impact.
  CHECK(sys.max_impact_speed() == Approx(v).epsilon(1e-12));
  sys.reset_impact_speed();
  CHECK(sys.max_impact_speed() == 0.0);
}
