// Verification 2: the coefficient of restitution given as input is
// recovered by a normal impact, for the hertz and hooke normal laws with the `restitution`
// damping (dashpot calibrated on the clipped contact ODE, restitution_damping.cpp), sphere-sphere
// and sphere-wall. Plus a record of how far the LIGGGHTS `viscoelastic` damping is off for
// Hertz (it is exact only for a linear, unclipped spring-dashpot).
#include <catch2/catch.hpp>

#include "dem_test_util.hpp"
#include "fullmodel/dem/restitution_damping.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

struct Rebound {
  double e = 0;  // measured restitution: -(separation speed)/(approach speed)
  bool separated = false;
};

// One normal impact at speed v; sphere-sphere (two unequal spheres) or sphere-plane.
// dt = t_c/500. The clipped dashpot force jumps at first touch (hooke: gn v at delta = 0) and at
// the clipping instant, so the error of the discrete impact is first order, O(b pi dt/t_c)
// depending on the phase of the touch within a step: measured up to 0.57 % (hooke pair, e = 0.2),
// 0.26 % for hertz (whose dashpot vanishes as delta^1/4 at touch). The 1 % tolerance of the
// issue holds with this margin; a smaller dt shrinks the error proportionally.
Rebound impact(NormalModel nm, DampingModel dm, double e, bool wall, double v) {
  const Mat A = kGrit;
  MaterialTable t;
  const int ia = t.add_material({A.name, A.density, A.E, A.nu});
  const int iw = t.add_material({"steel", kSteel.density, kSteel.E, kSteel.nu});
  PairProperties pp;
  pp.restitution = e;
  pp.friction = 0.5;
  pp.normal_stiffness_N_m = 2e4;  // hooke only
  t.set_pair(ia, ia, pp);
  t.set_pair(ia, iw, pp);
  const double r1 = 5e-3, r2 = wall ? 0 : 3.5e-3;
  const double m1 = sphere_mass(r1, A.density), m2 = wall ? 0 : sphere_mass(r2, A.density);
  const double m_eff = wall ? m1 : m1 * m2 / (m1 + m2);
  const double r_eff = wall ? r1 : r1 * r2 / (r1 + r2);
  const double tc = nm == NormalModel::Hertz
                        ? HertzTheory(m_eff, r_eff, E_eff(A, wall ? kSteel : A), v).duration
                        : M_PI * std::sqrt(m_eff / pp.normal_stiffness_N_m);
  DemOptions o;
  o.gravity = Vec3::Zero();
  o.dt = tc / 500;
  o.domain_min = Vec3(-0.02, -0.02, -0.02);
  o.domain_max = Vec3(0.02, 0.02, 0.02);
  o.law.normal = nm;
  o.law.damping = dm;
  DemSystem sys(o, t);
  const double gap = 1e-6;
  if (wall) {
    auto plane = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(1, 0, 0));
    plane->set_material(iw);
    sys.add_wall(std::move(plane));
    sys.particles().add(Vec3(r1 + gap, 0, 0), Vec3(-v, 0, 0), Vec3::Zero(), r1, A.density, ia);
  } else {
    sys.particles().add(Vec3(-r1 - gap, 0, 0), Vec3(v * m2 / (m1 + m2), 0, 0), Vec3::Zero(), r1,
                        A.density, ia);
    sys.particles().add(Vec3(r2 + gap, 0, 0), Vec3(-v * m1 / (m1 + m2), 0, 0), Vec3::Zero(), r2,
                        A.density, ia);
  }
  const ImpactResult r = run_impact(sys, 4000);
  Rebound out;
  out.separated = r.separated;
  const auto& p = sys.particles();
  // indices may have been reordered: use ids
  Vec3 v1 = Vec3::Zero(), v2 = Vec3::Zero();
  for (size_t i = 0; i < p.size(); ++i) (p.id[i] == 0 ? v1 : v2) = p.velocity[i];
  out.e = (wall ? v1.x() : v2.x() - v1.x()) / v;
  return out;
}

}  // namespace

TEST_CASE("restitution damping recovers the input e", "[dem][restitution]") {
  ThreadScope one_thread(1);
  const NormalModel nm = GENERATE(NormalModel::Hertz, NormalModel::Hooke);
  const double e = GENERATE(0.2, 0.3, 0.5, 0.7, 0.9, 1.0);
  const bool wall = GENERATE(false, true);
  const double v = GENERATE(0.5, 2.0);
  const Rebound r = impact(nm, DampingModel::Restitution, e, wall, v);
  REQUIRE(r.separated);
  INFO((nm == NormalModel::Hertz ? "hertz" : "hooke")
       << (wall ? " wall" : " pair") << " v=" << v << " e=" << e << " measured " << r.e
       << " rel err " << rel_err(r.e, e));
  // Tolerance of the issue: 1 %.
  CHECK(rel_err(r.e, e) < 0.01);
}

// The LIGGGHTS viscoelastic damping, beta = ln e / sqrt(ln^2 e + pi^2), is the exact damping
// ratio of a linear spring-dashpot whose force may turn attractive (e = exp(-beta pi /
// sqrt(1 - beta^2))). For the Hertz law with the dashpot 2 sqrt(5/6) beta sqrt(Sn m*) (~ delta^1/4)
// the unclipped contact has exactly the same e(beta) (Antypov & Elliott, EPL 94 (2011) 50004,
// analytic solution; an independent RK4 integration of x'' = -x^1.5 - sqrt(5) b x^1/4 x' gives
// 0.2000002, 0.5000003, 0.8000002 for e = 0.2, 0.5, 0.8). So `viscoelastic`, which does not clip
// (as LIGGGHTS 3.8), is NOT off for Hertz: it recovers e as well as for hooke. It is off only if
// the force is clipped at zero (the reason for the calibrated `restitution` damping), which the
// next test documents.
TEST_CASE("viscoelastic damping (unclipped) recovers e for hooke and hertz", "[dem][restitution]") {
  ThreadScope one_thread(1);
  const double e = GENERATE(0.2, 0.5, 0.8);
  const Rebound hooke = impact(NormalModel::Hooke, DampingModel::Viscoelastic, e, true, 1.0);
  const Rebound hertz = impact(NormalModel::Hertz, DampingModel::Viscoelastic, e, true, 1.0);
  REQUIRE(hooke.separated);
  REQUIRE(hertz.separated);
  INFO("e=" << e << " hooke measured " << hooke.e << " hertz measured " << hertz.e);
  // 1 %: the tolerance of the issue; the O(dt/t_c) discretisation (see impact()) is below it.
  CHECK(rel_err(hooke.e, e) < 0.01);
  CHECK(rel_err(hertz.e, e) < 0.01);
}

// Schwager & Poeschel, Phys. Rev. E 75 (2007) 051304: a linear spring-dashpot whose force is
// clipped at zero separates when x + 2 b x' = 0, before the overlap closes; with
// x(t) = exp(-b t) sin(w t)/w, w = sqrt(1 - b^2): tan(w t*) = -2 b w / (1 - 2 b^2) (t* in
// (pi/2w, pi/w)), e = -x'(t*). restitution_of_damping(hooke) must match this closed form.
TEST_CASE("clipped hooke restitution matches Schwager-Poeschel", "[dem][restitution]") {
  ThreadScope one_thread(1);
  for (double b : {0.05, 0.2, 0.4, 0.6, 0.69}) {
    const double w = std::sqrt(1 - b * b);
    double phase = std::atan2(-2 * b * w, 1 - 2 * b * b);  // in (-pi, 0]
    if (phase < 0) phase += M_PI;                          // the root in (0, pi)
    const double t = phase / w;
    const double xd = std::exp(-b * t) * (w * std::cos(w * t) - b * std::sin(w * t)) / w;
    INFO("b=" << b << " analytic " << -xd << " code "
              << restitution_of_damping(NormalModel::Hooke, b));
    // RK4 with h = 2e-4 of a smooth ODE: 1e-5 absolute leaves room for the step straddling
    // the separation instant (an O(h^2) ~ 4e-8 kink error).
    CHECK(std::abs(restitution_of_damping(NormalModel::Hooke, b) - (-xd)) < 1e-5);
  }
}

// With the force clipped at zero, LIGGGHTS' beta gives a rebound e far from the input for Hertz
// (documented numbers: e = 0.2 -> 0.325, 0.5 -> 0.550, 0.8 -> 0.808 by the independent RK4
// above); the `restitution` damping corrects exactly this.
TEST_CASE("viscoelastic beta with clipping is off for hertz", "[dem][restitution]") {
  ThreadScope one_thread(1);
  const double e = GENERATE(0.2, 0.5, 0.8);
  const double le = std::log(e);
  const double beta = -le / std::sqrt(le * le + M_PI * M_PI);
  const double e_clipped = restitution_of_damping(NormalModel::Hertz, beta);
  WARN("hertz, LIGGGHTS beta, clipped: input e = " << e << " -> rebound e = " << e_clipped);
  const double expected = e == 0.2 ? 0.32486 : e == 0.5 ? 0.55028 : 0.80810;
  CHECK(std::abs(e_clipped - expected) < 1e-4);  // independent RK4, h = 1e-4 (see above)
  CHECK(e_clipped - e > 0.005);                  // i.e. not exact: clipping raises e
  // and the calibrated ratio brings it back (to the 1e-6 of the bisection)
  CHECK(std::abs(restitution_of_damping(NormalModel::Hertz,
                                        damping_for_restitution(NormalModel::Hertz, e)) -
                 e) < 1e-5);
}
