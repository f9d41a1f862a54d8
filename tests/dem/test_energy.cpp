// Verification 5: energy conservation of elastic frictionless spheres in
// a closed box, and momentum conservation across periodic boundaries.
#include <catch2/catch.hpp>

#include <random>

#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

// n spheres of radius r on a jittered cubic lattice filling [lo, hi] without overlaps, random
// velocities of magnitude ~ v (plus `drift`) and spins ~ w.
void fill_lattice(DemSystem& sys, int n, double r, double density, int mat, const Vec3& lo,
                  const Vec3& hi, double v, const Vec3& drift, double w, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 2.4 * r;  // lattice spacing: gaps of 0.4 r, jitter of 0.15 r
  const int nx = static_cast<int>((hi.x() - lo.x() - 2 * r) / a) + 1;
  const int ny = static_cast<int>((hi.y() - lo.y() - 2 * r) / a) + 1;
  int placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int j = 0; j < ny && placed < n; ++j)
      for (int i = 0; i < nx && placed < n; ++i, ++placed) {
        const Vec3 x = lo + Vec3(r + a * i, r + a * j, r + a * k) +
                       0.15 * r * Vec3(u(rng), u(rng), u(rng)) + Vec3::Constant(0.1 * r);
        REQUIRE(x.z() + r < hi.z());
        sys.particles().add(x, drift + v * Vec3(u(rng), u(rng), u(rng)),
                            w * Vec3(u(rng), u(rng), u(rng)), r * (1 + 0.1 * u(rng)), density, mat);
      }
}

}  // namespace

TEST_CASE("energy: elastic frictionless spheres in a closed box", "[dem][energy]") {
  ThreadScope one_thread(1);
  const bool gravity = GENERATE(false, true);
  const double r = 2e-3;
  MaterialTable t;
  const int ia = add_material(t, kGrit);
  t.set_pair(ia, ia, pair_properties(1.0, 0.0));
  const Vec3 lo(0, 0, 0), hi(0.03, 0.03, 0.03);
  DemOptions o;
  o.gravity = gravity ? Vec3(0, 0, -9.81) : Vec3::Zero();
  // Hertz contact time at the largest relative speed (~2 m/s) for r = 2 mm grit spheres:
  // 1.8e-4 s (overlaps up to ~8 % of R*); dt = t_c / 100 resolves every collision; Verlet is
  // symplectic, so the energy error of an elastic collision returns to O((dt/t_c)^2 E_contact)
  // ~ 1e-4 E_contact after it, and at any instant only a few of the 200 particles touch.
  o.dt = 1.8e-6;
  o.domain_min = lo;
  o.domain_max = hi;
  o.law.damping = DampingModel::None;
  o.law.tangential = TangentialModel::History;  // with mu = 0: no tangential force
  DemSystem sys(o, t);
  const Vec3 normals[6] = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                           Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  for (const Vec3& nrm : normals) {
    auto w = std::make_unique<PlaneWall>(nrm.sum() > 0 ? lo : hi, nrm);
    w->set_material(ia);
    sys.add_wall(std::move(w));
  }
  fill_lattice(sys, 200, r, kGrit.density, ia, lo, hi, 0.6, Vec3::Zero(), 0.0, 42);
  sys.step();
  const double e0 = sys.energy().total();
  double worst = 0;
  long long contacts_seen = 0;
  for (int s = 1; s < 100000; ++s) {
    sys.step();
    if (s % 100 == 0) {
      worst = std::max(worst, std::abs(sys.energy().total() - e0) / e0);
      contacts_seen += sys.neighbour_stats().contacts;
    }
  }
  const EnergyReport er = sys.energy();
  INFO("gravity " << gravity << ": max |dE|/E over 1e5 steps " << worst << " (kinetic "
                  << er.kinetic << ", rotational " << er.rotational << ", potential "
                  << er.potential << ", elastic " << er.elastic << " J), pair contacts sampled "
                  << contacts_seen);
  CHECK(contacts_seen > 1000);  // the gas collides (not a trivially free flight)
  CHECK(sys.particles_outside_domain() == 0);
  // Tolerance of the issue: 1e-4 relative.
  CHECK(worst < 1e-4);
}

TEST_CASE("periodic boundaries conserve linear momentum", "[dem][energy][periodic]") {
  ThreadScope one_thread(1);
  const double r = 2e-3;
  MaterialTable t;
  const int ia = add_material(t, kSoft);
  t.set_pair(ia, ia, pair_properties(0.5, 0.5, 0.1));
  const Vec3 lo(0, 0, 0), hi(0.03, 0.03, 0.03);
  DemOptions o;
  o.gravity = Vec3::Zero();
  o.dt = 3.2e-6;
  o.domain_min = lo;
  o.domain_max = hi;
  o.periodic = {true, true, true};
  o.law.rolling = RollingModel::Epsd2;
  DemSystem sys(o, t);
  // a dense gas (~25 % solid) with a mean drift, so particles cross the boundaries
  fill_lattice(sys, 200, r, kSoft.density, ia, lo, hi, 0.8, Vec3(1.0, -0.5, 0.3), 200.0, 7);
  auto momentum = [&] {
    Vec3 p = Vec3::Zero();
    double scale = 0;
    for (size_t i = 0; i < sys.particles().size(); ++i) {
      p += sys.particles().mass[i] * sys.particles().velocity[i];
      scale += sys.particles().mass[i] * sys.particles().velocity[i].norm();
    }
    return std::make_pair(p, scale);
  };
  struct Wrapped : ContactObserver {
    const DemSystem* s;
    long long across = 0;
    void pair_contact(int i, int j, const ContactInput&, const ContactOutput&) override {
      const Vec3 d = s->particles().position[i] - s->particles().position[j];
      if (d.cwiseAbs().maxCoeff() > 0.015) ++across;  // touching through a periodic face
    }
  } obs;
  obs.s = &sys;
  sys.set_observer(&obs);
  const auto [p0, scale0] = momentum();
  double worst = 0;
  for (int s = 0; s < 20000; ++s) {
    sys.step();
    if (s % 50 == 0) worst = std::max(worst, (momentum().first - p0).norm() / scale0);
  }
  const auto [p1, scale1] = momentum();
  INFO("max |P - P0| / sum m|v0| = " << worst << ", kinetic energy dissipated to "
                                     << scale1 / scale0 << " of sum m|v|, contacts across "
                                     << obs.across);
  CHECK(obs.across > 100);       // the periodic images really interact
  CHECK(scale1 < 0.9 * scale0);  // damping and friction acted
  // Round-off: each step adds O(eps) relative per force sum; 1e-12 is ~1e4 eps, far below any
  // real violation (a missing image force would be O(1) per contact).
  CHECK(worst < 1e-12);
}

TEST_CASE("the elastic energy summed by a step's force evaluation is the contact pass's",
          "[dem][energy]") {
  const NormalModel nm = GENERATE(NormalModel::Hertz, NormalModel::Hooke);
  const int threads = GENERATE(1, 2);
  ThreadScope scope(threads);
  const double r = 2e-3;
  MaterialTable t;
  const int ia = add_material(t, kGrit);
  const int iw = add_material(t, kSteel);
  PairProperties pp = pair_properties(0.5, 0.5);
  pp.normal_stiffness_N_m = 2e4;  // hooke only
  t.set_pair(ia, ia, pp);
  t.set_pair(ia, iw, pp);
  const Vec3 lo(0, 0, 0), hi(0.03, 0.03, 0.03);
  DemOptions o;
  o.gravity = Vec3(0, 0, -9.81);
  o.dt = 1.8e-6;
  o.domain_min = lo;
  o.domain_max = hi;
  o.law.normal = nm;
  o.min_parallel_particles = 100;  // the two-thread kernel and pass on this small bed
  DemSystem sys(o, t);
  auto floor = std::make_unique<PlaneWall>(lo, Vec3(0, 0, 1));
  floor->set_material(iw);
  sys.add_wall(std::move(floor));
  for (const Vec3& nrm : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)}) {
    auto w = std::make_unique<PlaneWall>(nrm.sum() > 0 ? lo : hi, nrm);
    w->set_material(iw);
    sys.add_wall(std::move(w));
  }
  fill_lattice(sys, 200, r, kGrit.density, ia, lo, hi, 0.3, Vec3::Zero(), 0.0, 7);
  // Not asked for: nothing summed.
  sys.step();
  CHECK_FALSE(sys.elastic_energy_of_last_step().has_value());
  int compared = 0;
  for (int s = 1; s <= 20000; ++s) {
    const bool ask = s % 2000 == 0;
    if (ask) sys.request_elastic_energy();
    sys.step();
    if (!ask) {
      // One request serves one step.
      if (s % 2000 == 1) CHECK_FALSE(sys.elastic_energy_of_last_step().has_value());
      continue;
    }
    const std::optional<double> summed = sys.elastic_energy_of_last_step();
    REQUIRE(summed.has_value());
    const double pass = sys.elastic_energy();
    INFO("step " << s << ": summed " << *summed << " J, pass " << pass << " J, contacts "
                 << sys.neighbour_stats().contacts);
    REQUIRE(pass > 0);  // the falling bed has contacts, pairs and walls, at every sample
    // The same contacts and the same terms, summed in another order (threads, batches): equal
    // to the round-off of a sum of a few hundred positive terms, 1e-13 relative with margin.
    CHECK(std::abs(*summed - pass) <= 1e-13 * pass);
    ++compared;
  }
  CHECK(compared == 10);
}

TEST_CASE("the summed elastic energy of two overlapping spheres is the Hertz spring's",
          "[dem][energy]") {
  ThreadScope one_thread(1);
  MaterialTable t;
  const int ia = add_material(t, kGrit);
  t.set_pair(ia, ia, pair_properties(1.0, 0.0));
  DemOptions o;
  o.gravity = Vec3::Zero();
  o.dt = 1e-9;  // the spheres barely move in the one step: delta from the positions after it
  o.domain_min = Vec3(-0.02, -0.02, -0.02);
  o.domain_max = Vec3(0.02, 0.02, 0.02);
  o.law.damping = DampingModel::None;
  DemSystem sys(o, t);
  const double r1 = 5e-3, r2 = 3e-3, delta = 1e-5;
  sys.particles().add(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), r1, kGrit.density, ia);
  sys.particles().add(Vec3(r1 + r2 - delta, 0, 0), Vec3::Zero(), Vec3::Zero(), r2, kGrit.density,
                      ia);
  sys.request_elastic_energy();
  sys.step();
  const auto& p = sys.particles();
  const double d = (p.position[0] - p.position[1]).norm();
  const double overlap = r1 + r2 - d, r_eff = r1 * r2 / (r1 + r2);
  // Hertz: integral of 4/3 E* sqrt(R*) delta^1.5 d(delta) = 8/15 E* sqrt(R*) delta^2.5.
  const double hertz = 8.0 / 15.0 * E_eff(kGrit, kGrit) * std::sqrt(r_eff) * std::pow(overlap, 2.5);
  REQUIRE(sys.elastic_energy_of_last_step().has_value());
  // Exact formula against exact formula: only the round-off of a few operations, 1e-12.
  CHECK(rel_err(*sys.elastic_energy_of_last_step(), hertz) < 1e-12);
  CHECK(rel_err(sys.elastic_energy(), hertz) < 1e-12);
}
