// Verification 4: rolling resistance. A solid sphere rolls on a horizontal
// plane under gravity; once the rolling spring is saturated the resisting torque is the cap
// |Mr| = mu_r R Fn with Fn = m g. Derivation of the deceleration: with the friction force F
// (along x) at the contact point -R z and the rolling torque -Mr y,
//   m dv/dt = F,     I domega/dt = -R F - mu_r R m g,
// and rolling without slip, v = R omega (kept by the static friction, |F| << mu_s m g):
//   (I/R + m R) dv/dt = -mu_r R m g   =>   dv/dt = -mu_r R^2 m g / (I + m R^2) = -(5/7) mu_r g
// for I = 2/5 m R^2. Every rolling model with a cap (epsd2: kr = kt R^2; epsd: kr = 2.25 kn
// mu_r^2 R^2 with dashpot off at the cap; cdt: the cap from the first instant) must give it.
#include <catch2/catch.hpp>

#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

constexpr double kRadius = 5e-3, kGravity = 9.81, kSpeed = 0.4;  // m, m/s2, m/s

/// A grit sphere of 5 mm rolling without slip at 0.4 m/s on a steel plane under gravity, from
/// its static Hertz overlap m g = 4/3 E* sqrt(R) delta^1.5 (one thread).
std::unique_ptr<DemSystem> sphere_rolling_on_plane(RollingModel model, double mu_r) {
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
  o.gravity = Vec3(0, 0, -kGravity);
  // Rayleigh time of grit spheres of 5 mm: 1.95e-4 s; dt = 5 % of it (typical production step).
  o.dt = 1e-5;
  o.domain_min = Vec3(-0.1, -0.1, -0.1);
  o.domain_max = Vec3(0.5, 0.1, 0.1);
  o.law.rolling = model;
  auto sys = std::make_unique<DemSystem>(o, t);
  auto plane = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1));
  plane->set_material(iw);
  sys->add_wall(std::move(plane));
  const double m = sphere_mass(kRadius, kGrit.density);
  const double delta =
      std::pow(m * kGravity / (4.0 / 3.0 * E_eff(kGrit, kSteel) * std::sqrt(kRadius)), 2.0 / 3.0);
  sys->particles().add(Vec3(0, 0, kRadius - delta), Vec3(kSpeed, 0, 0),
                       Vec3(0, kSpeed / kRadius, 0), kRadius, kGrit.density, ia);
  return sys;
}

}  // namespace

TEST_CASE("rolling resistance: deceleration 5/7 mu_r g", "[dem][rolling]") {
  ThreadScope one_thread(1);
  const RollingModel model = GENERATE(RollingModel::Epsd2, RollingModel::Epsd, RollingModel::Cdt);
  const double mu_r = GENERATE(0.05, 0.2);
  const double R = kRadius, g = kGravity, v0 = kSpeed;
  const auto system = sphere_rolling_on_plane(model, mu_r);
  DemSystem& sys = *system;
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
  ContactLawSpec law;
  law.rolling = model;
  INFO(law.describe() << " mu_r=" << mu_r << ": a = " << slope << " theory " << a_th << " (rel err "
                      << rel_err(slope, a_th) << "), max slip " << max_slip << " m/s");
  // 2 %: the tolerance of the brief. The theory is exact for this law once saturated; what the
  // measurement can add is the start-up transient (excluded by t0) and the lever arm R versus
  // R - delta (delta/R = 2e-4 here), so the 2 % is a generous bound.
  CHECK(rel_err(slope, a_th) < 0.02);
  // still rolling without slip (no gross sliding): slip << v
  CHECK(max_slip < 1e-3 * v0);
}

TEST_CASE("constant directional torque: a rolling sphere stops where v0^2 / (2 a) says, and rests",
          "[dem][rolling]") {
  // The cdt model has no spring: once the sphere stops, the torque must not reverse its spin
  // step after step (Ai et al. 2011, section 2.1, the oscillation of model A at rest). With the
  // torque limited to what halts the relative rolling in one step, the sphere comes to rest at
  // the distance of the constant deceleration a = 5/7 mu_r g, x_stop = v0^2 / (2 a), and stays.
  ThreadScope one_thread(1);
  const double mu_r = 0.2, R = kRadius, g = kGravity, v0 = kSpeed;
  const auto system = sphere_rolling_on_plane(RollingModel::Cdt, mu_r);
  DemSystem& sys = *system;
  const double a = 5.0 / 7.0 * mu_r * g;
  const double t_stop = v0 / a, x_stop = v0 * v0 / (2 * a);  // 0.29 s, 5.8 cm
  while (sys.time() < 1.5 * t_stop) sys.step();
  const double x_rest = sys.particles().position[0].x();
  double max_speed = 0, max_spin = 0;
  while (sys.time() < 2.5 * t_stop) {  // a further 0.29 s at rest
    sys.step();
    max_speed = std::max(max_speed, sys.particles().velocity[0].norm());
    max_spin = std::max(max_spin, sys.particles().omega[0].norm());
  }
  const double drift = std::abs(sys.particles().position[0].x() - x_rest);
  INFO("x_rest " << x_rest << " m, theory " << x_stop << " m; at rest: max |v| " << max_speed
                 << " m/s, max |w| " << max_spin << " rad/s, drift " << drift << " m");
  // 1 %: the deceleration is constant from the first step (no spring to wind up), so the
  // stopping distance is exact up to the lever arm R - delta (2e-4 relative) and the start-up of
  // the normal spring; 1 % is a bound with room, 2.5x tighter than an epsd2 transient allows.
  CHECK(rel_err(x_rest, x_stop) < 0.01);
  // At rest means at rest. With the torque unlimited (plain model A) this case does not even
  // stop at x_stop: the check above fails. With the limit the residue is the normal spring's
  // slow settling and the halt's use of the no-slip inertia 7/5 m R^2 (the contact's sliding
  // spring takes part of the spin-down): measured max |v| 7.2e-6 m/s, max |w| R 7.2e-6 m/s,
  // creep 2.0e-6 m over the 0.29 s. Bounds: 5e-5 of v0 (20 um/s) and 10 um, a few times those.
  CHECK(max_speed < 5e-5 * v0);
  CHECK(max_spin * R < 5e-5 * v0);
  CHECK(drift < 1e-5);
}
