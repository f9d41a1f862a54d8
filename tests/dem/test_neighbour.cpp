// Verification 7: the neighbour list is an optimisation only. Results must not depend on the
// skin, on spatial reordering (contact histories carried across rebuilds and reorders) or on
// the thread count beyond round-off.
#include <catch2/catch.hpp>

#include <map>
#include <random>

#include "core/enum_names.hpp"
#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

// Confined: a compressed crystal in a box of planes drifting with it. Gas: the same lattice
// bursting in a wider box. Drifting gas: the gas without walls, all of it carried at 2 m/s
// along x (a bulk carried by a belt, as far as the pair list is concerned). On a floor: the
// drifting gas sliding over a fixed floor of 1 mm triangles, touching it (the bulk carried
// past the fixed mesh of an Eulerian belt), or at rest on it.
enum class Scene { Confined, Gas, DriftingGas, DriftingGasOnFloor, GasOnFloor };

// In the order of Scene (Confined, Gas, DriftingGas, DriftingGasOnFloor, GasOnFloor).
constexpr const char* kScenes[] = {"confined", "gas", "drifting gas", "drifting gas on a floor",
                                   "gas on a floor"};

const char* name(Scene s) {
  return name_of(s, kScenes, "");
}

// A fixed floor z = z0 over [-10, 60] x [-10, 50] mm of 1 mm right triangles.
std::unique_ptr<MeshWall> floor_mesh(double z0) {
  const int nx = 70, ny = 60;
  std::vector<Vec3> nodes;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) nodes.emplace_back(-0.01 + 1e-3 * i, -0.01 + 1e-3 * j, z0);
  std::vector<std::array<int, 3>> tris;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      tris.push_back({a, b, d});
      tris.push_back({a, d, c});
    }
  return std::make_unique<MeshWall>(std::move(nodes), std::move(tris));
}

struct State {
  std::map<int64_t, std::array<Vec3, 3>> by_id;  // x, v, omega
  long long rebuilds = 0, contacts = 0;          // contacts: pair contacts summed over the steps
  long long wall_rebuilds = 0;                   // of the wall lists alone
};

// 343 grit spheres on a 7^3 lattice, spacing 1.99 r (every neighbour pair touching, so that
// sticking contacts with tangential and rolling history persist), random velocities and spins,
// friction, damping, rolling resistance, in a closed box of planes, with gravity.
State run(Scene scene, double skin, int reorder_every, int threads, int steps) {
  const bool confined = scene == Scene::Confined;
  const bool on_floor = scene == Scene::DriftingGasOnFloor || scene == Scene::GasOnFloor;
  const bool drifting = scene == Scene::DriftingGas || scene == Scene::DriftingGasOnFloor;
  ThreadScope scope(threads);
  const double r = 2e-3;
  MaterialTable t;
  const int ia = add_material(t, kGrit);
  t.set_pair(ia, ia, pair_properties(0.5, 0.5, 0.1));
  DemOptions o;
  o.dt = 2e-6;
  o.skin = skin;
  o.reorder_every = reorder_every;
  o.domain_min = Vec3(0, 0, 0);
  o.domain_max = Vec3(0.04, 0.04, 0.04);
  o.law.rolling = RollingModel::Epsd2;
  o.min_parallel_particles = 0;  // 343 particles: force the thread team on, it is what is tested
  if (scene != Scene::Confined && scene != Scene::Gas) o.gravity = Vec3::Zero();  // no box
  DemSystem sys(o, t);
  // The lattice is confined by six planes that overlap the outer spheres as much as the spheres
  // overlap each other (0.01 r): a compressed crystal whose contacts persist, and jiggle.
  const double a = 1.99 * r, x0 = 0.01;
  // Not confined: the box is 2.5 mm wider on every side, the compressed lattice bursts into a
  // dense colliding gas (contacts form and break, particles change cells, many rebuilds).
  const double gap = confined ? 0.0 : 2.5e-3;
  // The confined crystal translates with its box at 0.5 m/s along y: particles cross cell
  // boundaries while their contacts persist, and since the rows are jittered in y (+-0.05 r)
  // the cell order of touching neighbours flips now and then, so that a reorder turns a pair
  // (i, j) of the half list into (j, i) with a loaded tangential and rolling spring.
  const Vec3 drift = confined ? Vec3(0, 0.5, 0) : drifting ? Vec3(2.0, 0, 0) : Vec3::Zero();
  const Vec3 lo = Vec3::Constant(x0 - 0.995 * r - gap),
             hi = Vec3::Constant(x0 + 6 * a + 0.995 * r + gap);
  const Vec3 normals[6] = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                           Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  for (const Vec3& nrm : normals) {
    if (scene != Scene::Confined && scene != Scene::Gas) break;
    auto w = std::make_unique<PlaneWall>(nrm.sum() > 0 ? lo : hi, nrm, drift);
    w->set_material(ia);
    sys.add_wall(std::move(w));
  }
  if (on_floor) {
    // Under the lowest layer, overlapping it by 0.005 r: the gas bursts, and its lowest
    // particles slide on and bounce off the floor's faces, edges and vertices.
    auto f = floor_mesh(x0 - 0.995 * r);
    f->set_material(ia);
    sys.add_wall(std::move(f));
  }
  std::mt19937_64 rng(11);
  const double vscale = confined ? 0.05 : 0.3, wscale = confined ? 20 : 100;
  std::uniform_real_distribution<double> u(-1, 1);
  // Added in a scrambled order, so that reordering by cell really permutes.
  std::vector<Vec3> xs;
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 7; ++i) xs.emplace_back(x0 + a * i, x0 + a * j, x0 + a * k);
  std::shuffle(xs.begin(), xs.end(), rng);
  for (Vec3 x : xs) {
    if (confined) x.y() += 0.05 * r * u(rng);
    sys.particles().add(x, drift + vscale * Vec3(u(rng), u(rng), u(rng)),
                        wscale * Vec3(u(rng), u(rng), u(rng)), r, kGrit.density, ia);
  }
  State st;
  for (int s = 0; s < steps; ++s) {
    sys.step();
    st.contacts += sys.neighbour_stats().contacts;
  }
  const auto& p = sys.particles();
  for (size_t i = 0; i < p.size(); ++i)
    st.by_id[p.id[i]] = {p.position[i], p.velocity[i], p.omega[i]};
  st.rebuilds = sys.neighbour_stats().rebuilds;
  st.wall_rebuilds = sys.neighbour_stats().wall_rebuilds;
  return st;
}

// Largest difference of x (relative to r), v (to 0.05 m/s) and omega (to 20 rad/s), the
// scales of the confined scene (the gas one moves faster: this is stricter for it).
double difference(const State& a, const State& b) {
  double d = 0;
  for (const auto& [id, s] : a.by_id) {
    const auto& q = b.by_id.at(id);
    d = std::max(
        {d, (s[0] - q[0]).norm() / 2e-3, (s[1] - q[1]).norm() / 0.05, (s[2] - q[2]).norm() / 20});
  }
  return d;
}

constexpr int kSteps = 400;  // 0.8 ms: several rebuilds at the small skin

}  // namespace

TEST_CASE("neighbour list: skin and reordering do not change results", "[dem][neighbour]") {
  const Scene scene =
      GENERATE(Scene::Confined, Scene::Gas, Scene::DriftingGas, Scene::DriftingGasOnFloor);
  const State a = run(scene, 1e-5, 0, 1, kSteps);
  const State b = run(scene, 1e-3, 0, 1, kSteps);
  const State c = run(scene, 1e-5, 1, 1, kSteps);
  const State d = run(scene, 1e-5, 10, 1, kSteps);
  INFO(name(scene) << ": rebuilds skin 1e-5 " << a.rebuilds << ", skin 1e-3 " << b.rebuilds
                   << " (wall lists alone " << b.wall_rebuilds << ")"
                   << "; contact-steps " << a.contacts << "; diff skin " << difference(a, b)
                   << ", reorder every rebuild " << difference(a, c) << ", every 10 "
                   << difference(a, d));
  REQUIRE(a.rebuilds >= 3);            // the history really crosses rebuilds (and reorders)
  REQUIRE(a.contacts > 100 * kSteps);  // with many contacts throughout
  // Without reordering the force sums run in the same order whatever the skin (pairs out of
  // reach contribute nothing, the list is sorted by j): bitwise identical.
  CHECK(difference(a, b) == 0.0);
  // Reordering changes the order of the force sums: round-off only. Measured 7.8e-13 (confined)
  // and 5e-15 (gas) over 400 steps. 1e-11 relative (~5e4 double epsilon) leaves room for the
  // growth of round-off in a dense packing and for other compilers' contractions; a lost or
  // mis-oriented history is an O(1e-3 ... 1) difference (0.10 before the fix of rebuild()).
  CHECK(difference(a, c) < 1e-11);
  CHECK(difference(a, d) < 1e-11);
}

TEST_CASE("neighbour list: 1 and 2 threads agree to round-off", "[dem][neighbour][threads]") {
  const Scene scene = GENERATE(Scene::Confined, Scene::Gas);
  const State one = run(scene, 1e-5, 10, 1, kSteps);
  const State two = run(scene, 1e-5, 10, 2, kSteps);
  INFO(name(scene) << ": 1 vs 2 threads: " << difference(one, two));
  // Two threads sum pair forces into two buffers: again round-off only (measured 7.8e-13
  // confined, 4e-15 gas), same 1e-11 as above.
  CHECK(difference(one, two) < 1e-11);
}

TEST_CASE("neighbour list: a bulk carried as a whole keeps its pair list", "[dem][neighbour]") {
  // The bursting gas, once at rest and once carried at 2 m/s along x (1.6 mm over the run, 3.2
  // half-skins of 0.5 mm): the pair list is rebuilt on the particles' motion relative to each
  // other (DemSystem::needs_rebuild), so the drift adds no rebuild, and the results are those
  // of a 1e-5 m skin (rebuilt every few steps) to the bit (see the test above for why).
  const State still = run(Scene::Gas, 1e-3, 0, 1, kSteps);
  const State carried = run(Scene::DriftingGas, 1e-3, 0, 1, kSteps);
  const State fine = run(Scene::DriftingGas, 1e-5, 0, 1, kSteps);
  INFO("rebuilds: at rest " << still.rebuilds << ", carried " << carried.rebuilds
                            << ", carried with a 1e-5 m skin " << fine.rebuilds);
  REQUIRE(fine.rebuilds >= 10);
  // Measured: 1 at rest, 2 carried (the bound on the relative motion, half the diagonal of the
  // displacements' bounding box, is up to sqrt(3) looser than the largest displacement of the
  // gas at rest: one more is allowed). Rebuilding on the absolute displacement, the drift
  // alone would add 3 (1.6 mm / 0.5 mm).
  CHECK(carried.rebuilds <= still.rebuilds + 1);
  CHECK(difference(carried, fine) == 0.0);
}

TEST_CASE("neighbour list: a bulk carried past a fixed wall renews only its wall lists",
          "[dem][neighbour]") {
  // The gas on a fixed floor, at rest and carried at 2 m/s along x, 1.6 mm over the run, with a
  // 0.4 mm skin. The wall candidates of a carried particle change every skin of travel; its
  // pairs do not. So the drift adds wall list rebuilds (1.6 / 0.4: about 4) but no pair list
  // rebuild, and the results are still those of a 1e-5 m skin to the bit.
  const State still = run(Scene::GasOnFloor, 4e-4, 0, 1, kSteps);
  const State carried = run(Scene::DriftingGasOnFloor, 4e-4, 0, 1, kSteps);
  const State fine = run(Scene::DriftingGasOnFloor, 1e-5, 0, 1, kSteps);
  INFO("pair list rebuilds: at rest " << still.rebuilds << ", carried " << carried.rebuilds
                                      << "; wall lists alone: at rest " << still.wall_rebuilds
                                      << ", carried " << carried.wall_rebuilds);
  // As in the test above, the bounding-box bound of the relative motion allows one more.
  CHECK(carried.rebuilds <= still.rebuilds + 1);
  // 1.6 mm of travel over a 0.4 mm skin less the pair rebuilds, which renew the wall lists too.
  CHECK(carried.wall_rebuilds >= 3);
  CHECK(carried.wall_rebuilds > still.wall_rebuilds);
  CHECK(difference(carried, fine) == 0.0);
}
