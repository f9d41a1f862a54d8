// Verification 3: oblique impact of a solid sphere (no initial spin) on a
// plane with Coulomb friction mu, against rigid-body impact theory (Brach 1991; Wu, Thornton &
// Li, Powder Technol. 2009, "A semi-analytical model for oblique impacts of elastoplastic
// spheres", section 2; Maw, Barber & Fawcett, Wear 1976).
//
// Normal impulse Jn = m (1+e) vn. If the contact point slides throughout the impact ("gross
// sliding"), Jt = mu Jn, so
//   vt' = vt - mu (1+e) vn,   omega' = R Jt / I = 5 mu (1+e) vn / (2 R)            (I = 2/5 m R^2)
// and the slip at the end, vt' - R omega' = vt - 7/2 mu (1+e) vn, stays >= 0 iff
//   tan(theta) = vt/vn >= 3.5 mu (1+e).
// Below that incidence the slip stops during the impact; a rigid sphere then leaves rolling,
// vt' = R omega' = 5/7 vt, so the sliding formulas over-predict omega' by the factor 1/q with
// q = tan(theta) / (3.5 mu (1+e)) < 1. With the Mindlin tangential compliance the sphere does
// not simply lock into rolling (Maw et al.: the stored tangential strain energy is returned,
// which can even reverse the slip), so below the transition we compare loosely.
#include <catch2/catch.hpp>

#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

struct Oblique {
  double vt, omega, vn;  // after the impact: tangential (x) and normal (z) velocity, omega_y
};

Oblique oblique(double e, double mu, double vn, double vt, double R) {
  MaterialTable t;
  const int ia = add_material(t, kGrit);
  const int iw = add_material(t, kSteel);
  const PairProperties pp = pair_properties(e, mu);
  t.set_pair(ia, ia, pp);
  t.set_pair(ia, iw, pp);
  const double m = sphere_mass(R, kGrit.density);
  const HertzTheory th(m, R, E_eff(kGrit, kSteel), vn);
  DemOptions o;
  o.gravity = Vec3::Zero();
  o.dt = th.duration / 500;  // as in the normal tests: discretisation well below 0.5 %
  o.domain_min = Vec3(-0.05, -0.05, -0.05);
  o.domain_max = Vec3(0.05, 0.05, 0.05);
  o.law.damping = e < 1 ? DampingModel::Restitution : DampingModel::None;
  o.law.tangential = TangentialModel::History;
  DemSystem sys(o, t);
  auto plane = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1));
  plane->set_material(iw);
  sys.add_wall(std::move(plane));
  sys.particles().add(Vec3(0, 0, R + 1e-7), Vec3(vt, 0, -vn), Vec3::Zero(), R, kGrit.density, ia);
  const ImpactResult r = run_impact(sys, 5000);
  REQUIRE(r.separated);
  const auto& p = sys.particles();
  return {p.velocity[0].x(), p.omega[0].y(), p.velocity[0].z()};
}

}  // namespace

TEST_CASE("oblique impact, gross sliding: rigid-body theory", "[dem][oblique]") {
  ThreadScope one_thread(1);
  const double e = GENERATE(0.5, 1.0);
  const double mu = GENERATE(0.2, 0.5);
  const double q = GENERATE(1.1, 1.5, 3.0, 8.0);  // tan(theta) / (3.5 mu (1+e))
  const double R = 5e-3, vn = 1.0;
  const double vt = q * 3.5 * mu * (1 + e) * vn;
  const Oblique r = oblique(e, mu, vn, vt, R);
  const double en = r.vn / vn;  // measured normal restitution (recovered to 0.3 %, test 2)
  const double omega_th = 5 * mu * (1 + en) * vn / (2 * R);
  const double vt_th = vt - mu * (1 + en) * vn;
  INFO("e=" << e << " mu=" << mu << " q=" << q << " omega' " << r.omega << " theory " << omega_th
            << " (err " << rel_err(r.omega, omega_th) << "), vt' " << r.vt << " theory " << vt_th
            << " (err " << rel_err(r.vt, vt_th) << ")");
  // 2 %: the tolerance of the issue. The Coulomb cap holds exactly while sliding, so the
  // impulse ratio is mu up to the few steps at first touch where the spring is below the cap.
  CHECK(rel_err(r.omega, omega_th) < 0.02);
  CHECK(rel_err(r.vt, vt_th) < 0.02);
}

// The transition. Measured omega'/omega_slide (e = 0.5, mu = 0.3), rigid-body theory min(q, 1):
//   q     0.3    0.5    0.7    0.8    0.9    0.95   1.0 ... 1.2
//   DEM   0.299  0.558  0.795  0.896  0.977  0.990  1.000 (to 1e-14)
// and vt'/vt = 0.68 ... 0.72 for q <= 1 (rigid: 5/7 = 0.714). Above q = 1 the sliding formulas
// hold exactly; below, the slip stops and they fail, progressively, since the Mindlin spring
// lets the contact creep (Maw, Barber & Fawcett 1976: the micro-slip annulus shrinks gradually
// with the incidence), so the departure is 2.3 % at q = 0.9 and 10 % at q = 0.8.
TEST_CASE("oblique impact: sticking/sliding transition", "[dem][oblique]") {
  ThreadScope one_thread(1);
  const double e = 0.5, mu = 0.3, R = 5e-3, vn = 1.0;
  for (double q : {0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.2}) {
    const double vt = q * 3.5 * mu * (1 + e) * vn;
    const Oblique r = oblique(e, mu, vn, vt, R);
    const double en = r.vn / vn;
    const double omega_slide = 5 * mu * (1 + en) * vn / (2 * R);
    const double ratio = r.omega / omega_slide;
    INFO("q=" << q << " omega'/omega_slide " << ratio << " vt'/vt " << r.vt / vt << " R omega'/vt "
              << R * r.omega / vt);
    if (q >= 1.0) {
      // gross sliding up to the critical angle itself: 2 % as above
      CHECK(std::abs(ratio - 1) < 0.02);
    } else {
      // below it the sliding formula over-predicts the spin: by more than its 2 % tolerance
      // from q = 0.9 on (the transition is in (0.9, 1] x the critical tan(theta)), and by more
      // than 10 % from q = 0.8 on.
      if (q <= 0.9) CHECK(ratio < 0.98);
      if (q <= 0.8) CHECK(ratio < 0.90);
      // rigid-body rolling end state, vt' = 5/7 vt: within 7 % (the compliance effect above,
      // measured at most 5.5 %); R omega' = 5/7 vt within 15 % (measured at most 13.6 %, q = 0.7).
      CHECK(std::abs(r.vt / vt - 5.0 / 7.0) < 0.07 * 5.0 / 7.0);
      CHECK(std::abs(R * r.omega / vt - 5.0 / 7.0) < 0.15 * 5.0 / 7.0);
    }
  }
}
