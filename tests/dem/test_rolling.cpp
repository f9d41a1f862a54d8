// Verification 4: rolling resistance. A solid sphere rolls on a horizontal
// plane under gravity; once the rolling spring is saturated the resisting torque is the cap
// |Mr| = mu_r R Fn with Fn = m g. Derivation of the deceleration: with the friction force F
// (along x) at the contact point -R z and the rolling torque -Mr y,
//   m dv/dt = F,     I domega/dt = -R F - mu_r R m g,
// and rolling without slip, v = R omega (kept by the static friction, |F| << mu_s m g):
//   (I/R + m R) dv/dt = -mu_r R m g   =>   dv/dt = -mu_r R^2 m g / (I + m R^2) = -(5/7) mu_r g
// for I = 2/5 m R^2. Both rolling models (epsd2: kr = kt R^2; epsd: kr = 2.25 kn mu_r^2 R^2 with
// dashpot off at the cap) must give it.
#include <catch2/catch.hpp>

#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

TEST_CASE("rolling resistance: deceleration 5/7 mu_r g", "[dem][rolling]") {
  ThreadScope one_thread(1);
  const RollingModel model = GENERATE(RollingModel::Epsd2, RollingModel::Epsd);
  const double mu_r = GENERATE(0.05, 0.2);
  const double R = 5e-3, g = 9.81, v0 = 0.4;
  MaterialTable t;
  const int ia = add_material(t, kGrit);
  const int iw = add_material(t, kSteel);
  PairProperties pp;
  pp.restitution = 0.5;  // damps the start-up oscillations of the normal and tangential springs
  pp.friction = 0.5;
  pp.rolling_friction = mu_r;
  pp.rolling_damping = 0.3;
  t.set_pair(ia, ia, pp);
  t.set_pair(ia, iw, pp);
  DemOptions o;
  o.gravity = Vec3(0, 0, -g);
  // Rayleigh time of grit spheres of 5 mm: 1.95e-4 s; dt = 5 % of it (typical production step).
  o.dt = 1e-5;
  o.domain_min = Vec3(-0.1, -0.1, -0.1);
  o.domain_max = Vec3(0.5, 0.1, 0.1);
  o.law.rolling = model;
  DemSystem sys(o, t);
  auto plane = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1));
  plane->set_material(iw);
  sys.add_wall(std::move(plane));
  // Start at the static Hertz overlap m g = 4/3 E* sqrt(R) delta^1.5 and rolling.
  const double m = sphere_mass(R, kGrit.density);
  const double delta =
      std::pow(m * g / (4.0 / 3.0 * E_eff(kGrit, kSteel) * std::sqrt(R)), 2.0 / 3.0);
  sys.particles().add(Vec3(0, 0, R - delta), Vec3(v0, 0, 0), Vec3(0, v0 / R, 0), R, kGrit.density,
                      ia);
  const double a_th = -5.0 / 7.0 * mu_r * g;
  // Sample v(t) over [t0, t1] well inside the rolling phase (the sphere stops at v0/|a|:
  // 1.16 s at mu_r = 0.05, 0.29 s at 0.2) and fit a line: the least-squares slope averages
  // out the residual (damped) spring oscillations.
  const double t_stop = v0 / -a_th;
  const double t0 = 0.1 * t_stop, t1 = 0.8 * t_stop;
  double s0 = 0, s1 = 0, s2 = 0, sv = 0, stv = 0;
  double max_slip = 0;
  while (sys.time() < t1) {
    sys.step();
    const double tt = sys.time();
    if (tt < t0) continue;
    const double v = sys.particles().velocity[0].x();
    s0 += 1, s1 += tt, s2 += tt * tt, sv += v, stv += tt * v;
    max_slip = std::max(max_slip, std::abs(v - R * sys.particles().omega[0].y()));
  }
  const double slope = (s0 * stv - s1 * sv) / (s0 * s2 - s1 * s1);
  INFO((model == RollingModel::Epsd2 ? "epsd2" : "epsd")
       << " mu_r=" << mu_r << ": a = " << slope << " theory " << a_th << " (rel err "
       << rel_err(slope, a_th) << "), max slip " << max_slip << " m/s");
  // 2 %: the tolerance of the brief. The theory is exact for this law once saturated; what the
  // measurement can add is the start-up transient (excluded by t0) and the lever arm R versus
  // R - delta (delta/R = 2e-4 here), so the 2 % is a generous bound.
  CHECK(rel_err(slope, a_th) < 0.02);
  // still rolling without slip (no gross sliding): slip << v
  CHECK(max_slip < 1e-3 * v0);
}
