// Verification 8: the time-step report (DESIGN.md section 3) against values computed by hand
// (python, double precision, from the formulas below; not from the code).
//   Rayleigh: dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
//   Hertz contact time at impact speed v: t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
#include <catch2/catch.hpp>

#include "dem_test_util.hpp"
#include "fullmodel/dem/time_step.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {
// The hand values are given to 13+ digits; the code evaluates the same closed forms, so they
// agree to round-off: 1e-12 relative.
constexpr double kTol = 1e-12;
}  // namespace

TEST_CASE("rayleigh_time against a hand-computed value", "[dem][timestep]") {
  // grit, R = 2 mm, rho = 2600, E = 5e7, nu = 0.25 (G = 2e7): pi * 2e-3 * sqrt(1.3e-4) / 0.917375
  CHECK(rel_err(rayleigh_time(2e-3, 2600, 2e7, 0.25), 7.809165803068691e-05) < kTol);
  // steel ball R = 1 mm, rho = 7800, G = 8.0769e10 (E = 2.1e11, nu = 0.3)
  const double G = 2.1e11 / 2.6;
  CHECK(rel_err(rayleigh_time(1e-3, 7800, G, 0.3),
                M_PI * 1e-3 * std::sqrt(7800 / G) / (0.1631 * 0.3 + 0.8766)) < kTol);
}

TEST_CASE("time_step_report: limits, automatic step and warnings", "[dem][timestep]") {
  MaterialTable t;
  const int ia = t.add_material({"grit", 2600, 5e7, 0.25});
  const int iw = t.add_material({"steel", 7800, 2e11, 0.3});
  t.set_pair(ia, ia, PairProperties{});
  t.set_pair(ia, iw, PairProperties{});
  DemOptions o;
  o.dt = 1e-6;
  o.domain_min = Vec3(-0.05, -0.05, -0.05);
  o.domain_max = Vec3(0.05, 0.05, 0.05);
  DemSystem sys(o, t);
  auto plane = std::make_unique<PlaneWall>(Vec3(0, 0, -0.04), Vec3(0, 0, 1));
  plane->set_material(iw);
  sys.add_wall(std::move(plane));
  // radii 2 and 3 mm: the limits come from the smallest (2 mm) sphere
  sys.particles().add(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 2600, ia);
  sys.particles().add(Vec3(0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), 3e-3, 2600, ia);
  // Hand values at v = 2 m/s: grit-grit (m* = m/2, R* = 1 mm, E* = 2.6667e7) 1.917054388630626e-4
  // s, grit-steel (m* = m, R* = 2 mm) 1.6690547599590457e-4 s: the smaller one is reported.
  const double tR = 7.809165803068691e-05, tH = 1.6690547599590457e-04;
  SECTION("automatic") {
    const TimeStepReport r = time_step_report(sys, 0.0, 2.0, 0.2);
    CHECK(rel_err(r.rayleigh_s, tR) < kTol);
    CHECK(rel_err(r.hertz_s, tH) < kTol);
    // min(0.2 * 7.809e-5, 0.05 * 1.669e-4) = 8.345273799795228e-06 (the Hertz limit governs)
    CHECK(rel_err(r.dt_s, 8.345273799795228e-06) < kTol);
    CHECK(rel_err(r.fraction_rayleigh, 8.345273799795228e-06 / tR) < kTol);
    CHECK(rel_err(r.fraction_hertz, 0.05) < kTol);
    CHECK(r.warnings.empty());
  }
  SECTION("given step above the safe fractions") {
    const TimeStepReport r = time_step_report(sys, 2e-5, 2.0, 0.2);
    CHECK(r.dt_s == 2e-5);
    CHECK(rel_err(r.fraction_rayleigh, 2e-5 / tR) < kTol);  // 0.256 > 0.2
    CHECK(rel_err(r.fraction_hertz, 2e-5 / tH) < kTol);     // 0.120 > 0.05
    CHECK(r.warnings.size() == 2);
  }
  SECTION("given safe step") {
    const TimeStepReport r = time_step_report(sys, 5e-6, 2.0, 0.2);
    CHECK(r.warnings.empty());
  }
}
