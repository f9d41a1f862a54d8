// Verification 6: a flat triangle mesh must act exactly like a plane (one contact, never two,
// whether the sphere sits over a face, a shared edge or a vertex shared by 6 triangles), and a
// concave corner must give one contact per face.
#include <catch2/catch.hpp>

#include <random>

#include "dem_test_util.hpp"

using namespace beltlab;
using namespace beltlab::dem;
using namespace beltlab::dem::testing;

namespace {

// Square [-L, L]^2 in the plane z = 0, n x n cells (n even: the origin is a node), each cell
// split along the same diagonal: every interior node is shared by 6 triangles.
std::unique_ptr<MeshWall> flat_mesh(double L, int n) {
  std::vector<Vec3> nodes;
  std::vector<std::array<int, 3>> tris;
  const double h = 2 * L / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) nodes.emplace_back(-L + i * h, -L + j * h, 0.0);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return std::make_unique<MeshWall>(nodes, tris);
}

struct Sum : ContactObserver {
  int contacts = 0;
  Vec3 force = Vec3::Zero();
  std::vector<Vec3> forces;  // every wall contact evaluated, in order
  void wall_contact(int, int, const ContactInput&, const ContactOutput& out) override {
    forces.push_back(out.force);
  }
};

struct Scene {
  MaterialTable table;
  int ia = 0, iw = 0;
  DemOptions o;
  Scene(double e, const Vec3& gravity, double dt) {
    ia = add_material(table, kGrit);
    iw = add_material(table, kSteel);
    const PairProperties pp = pair_properties(e, 0.5);
    table.set_pair(ia, ia, pp);
    table.set_pair(ia, iw, pp);
    o.gravity = gravity;
    o.dt = dt;
    o.domain_min = Vec3(-0.05, -0.05, -0.05);
    o.domain_max = Vec3(0.05, 0.05, 0.05);
  }
};

// Contacts and total wall force on a sphere at centre c (at rest), from one force evaluation.
Sum evaluate(std::unique_ptr<Wall> wall, const Vec3& c, double r) {
  Scene sc(0.5, Vec3::Zero(), 1e-9);
  DemSystem sys(sc.o, sc.table);
  wall->set_material(sc.iw);
  sys.add_wall(std::move(wall));
  sys.particles().add(c, Vec3::Zero(), Vec3::Zero(), r, kGrit.density, sc.ia);
  Sum s;
  sys.set_observer(&s);
  // The first step evaluates the forces at the initial state, then again after the drift
  // (identical contact set: dt = 1e-9 s); keep the first evaluation, the first half of the list.
  sys.step();
  sys.set_observer(nullptr);
  s.contacts = static_cast<int>(s.forces.size() / 2);
  for (int k = 0; k < s.contacts; ++k) s.force += s.forces[k];
  return s;
}

}  // namespace

TEST_CASE("mesh wall: flat mesh = plane at vertex, edge, face", "[dem][mesh]") {
  ThreadScope one_thread(1);
  const double r = 5e-3, L = 0.02;
  const int n = 8;  // h = 5 mm = r: the contact disc (radius ~ sqrt(2 r delta)) stays local
  const double h = 2 * L / n;
  struct Where {
    const char* name;
    double x, y;
  };
  const Where where[] = {{"vertex shared by 6", 0.0, 0.0},
                         {"shared edge (axis)", 0.5 * h, 0.0},
                         {"shared edge (diagonal)", 0.5 * h, 0.5 * h},
                         {"face interior", 2.0 / 3.0 * h, 1.0 / 3.0 * h}};
  for (const auto& w : where)
    for (double delta : {1e-6, 1e-5, 1e-4}) {
      const Vec3 c(w.x, w.y, r - delta);
      const Sum mesh = evaluate(flat_mesh(L, n), c, r);
      const Sum plane = evaluate(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1)), c, r);
      INFO(w.name << " delta=" << delta << ": mesh contacts " << mesh.contacts << " force "
                  << mesh.force.transpose() << ", plane " << plane.force.transpose());
      CHECK(mesh.contacts == 1);
      // 1e-9 relative (the brief's static tolerance): the same overlap and normal up to the
      // round-off of the closest-point arithmetic.
      CHECK((mesh.force - plane.force).norm() <= 1e-9 * plane.force.norm());
    }
}

// A sphere larger than the triangles: its overlap disc covers several triangles, so features
// other than the closest one are within reach. Still one contact, equal to the plane's.
TEST_CASE("mesh wall: fine flat mesh under a large sphere = plane", "[dem][mesh]") {
  ThreadScope one_thread(1);
  const double r = 5e-3, L = 0.02;
  const int n = 40;  // h = 1 mm, r = 5 h; at delta = 2e-4 the disc radius is 1.4 mm
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2e-3, 2e-3);
  int bad = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 c(u(rng), u(rng), r - 2e-4);
    const Sum mesh = evaluate(flat_mesh(L, n), c, r);
    const Sum plane = evaluate(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1)), c, r);
    const bool ok =
        mesh.contacts == 1 && (mesh.force - plane.force).norm() <= 1e-9 * plane.force.norm();
    if (!ok && bad++ < 3)
      WARN("at (" << c.x() << ", " << c.y() << "): mesh contacts " << mesh.contacts << " force "
                  << mesh.force.transpose() << " plane " << plane.force.transpose());
  }
  CHECK(bad == 0);
}

TEST_CASE("mesh wall: impact rebound equals the plane's", "[dem][mesh]") {
  ThreadScope one_thread(1);
  const double r = 5e-3, L = 0.02, h = 2 * L / 8;
  for (const Vec3& xy :
       {Vec3(0, 0, 0), Vec3(0.5 * h, 0, 0), Vec3(2.0 / 3.0 * h, 1.0 / 3.0 * h, 0)}) {
    Vec3 v_after[2];
    for (int k = 0; k < 2; ++k) {
      const double m = sphere_mass(r, kGrit.density);
      const HertzTheory th(m, r, E_eff(kGrit, kSteel), 1.0);
      Scene sc(0.5, Vec3::Zero(), th.duration / 200);
      DemSystem sys(sc.o, sc.table);
      std::unique_ptr<Wall> w;
      if (k == 0)
        w = flat_mesh(L, 8);
      else
        w = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1));
      w->set_material(sc.iw);
      sys.add_wall(std::move(w));
      sys.particles().add(xy + Vec3(0, 0, r + 1e-6), Vec3(0, 0, -1.0), Vec3::Zero(), r,
                          kGrit.density, sc.ia);
      const ImpactResult res = run_impact(sys, 2000);
      REQUIRE(res.separated);
      v_after[k] = sys.particles().velocity[0];
    }
    INFO("at " << xy.transpose() << ": mesh rebound " << v_after[0].transpose() << ", plane "
               << v_after[1].transpose());
    // the same force history step by step: equal to round-off accumulated over ~200 steps
    CHECK((v_after[0] - v_after[1]).norm() <= 1e-9 * v_after[1].norm());
  }
}

TEST_CASE("mesh wall: 90-degree concave corner touches both faces", "[dem][mesh]") {
  ThreadScope one_thread(1);
  // floor z = 0 (x in [0, L]) and wall x = 0 (z in [0, L]), y in [-L, L], two triangles each
  const double L = 0.02, r = 5e-3, delta = 1e-5;
  std::vector<Vec3> nodes = {{0, -L, 0}, {L, -L, 0}, {L, L, 0}, {0, L, 0}, {0, -L, L}, {0, L, L}};
  std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  const Vec3 c(r - delta, 0.001, r - delta);
  const Sum corner = evaluate(std::make_unique<MeshWall>(nodes, tris), c, r);
  const Sum floor = evaluate(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1)), c, r);
  const Sum side = evaluate(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(1, 0, 0)), c, r);
  INFO("corner contacts " << corner.contacts << " force " << corner.force.transpose()
                          << "; floor + side " << (floor.force + side.force).transpose());
  CHECK(corner.contacts == 2);
  CHECK((corner.force - floor.force - side.force).norm() <= 1e-9 * floor.force.norm());
}

// The reduction must not lose real edge and vertex contacts: a convex ridge, a convex apex and
// the free boundary edge of the flat square, against the analytic overlap r - distance.
TEST_CASE("mesh wall: convex edge, convex vertex and boundary edge keep one contact",
          "[dem][mesh]") {
  ThreadScope one_thread(1);
  const double r = 5e-3, L = 0.02, delta = 1e-5;
  const double hertz_k = 4.0 / 3.0 * E_eff(kGrit, kSteel) * std::sqrt(r);
  const double f_expected = hertz_k * std::pow(delta, 1.5);  // at rest: no damping force
  {  // ridge along y at height 0 with faces sloping down by 30 degrees on both sides
    const double s = std::tan(M_PI / 6) * L;
    std::vector<Vec3> nodes = {{-L, -L, -s}, {0, -L, 0}, {L, -L, -s},
                               {-L, L, -s},  {0, L, 0},  {L, L, -s}};
    std::vector<std::array<int, 3>> tris = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
    // centre above the ridge, tilted 10 degrees (inside the ridge's 60-degree normal cone)
    const Vec3 dir(std::sin(M_PI / 18), 0, std::cos(M_PI / 18));
    const Sum m =
        evaluate(std::make_unique<MeshWall>(nodes, tris), Vec3(0, 0.001, 0) + (r - delta) * dir, r);
    INFO("ridge: contacts " << m.contacts << " force " << m.force.transpose());
    CHECK(m.contacts == 1);
    CHECK((m.force - f_expected * dir).norm() <= 1e-9 * f_expected);
  }
  {  // apex of a square pyramid, sphere straight above
    std::vector<Vec3> nodes = {{0, 0, 0}, {-L, -L, -L}, {L, -L, -L}, {L, L, -L}, {-L, L, -L}};
    std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
    const Sum m = evaluate(std::make_unique<MeshWall>(nodes, tris), Vec3(0, 0, r - delta), r);
    INFO("apex: contacts " << m.contacts << " force " << m.force.transpose());
    CHECK(m.contacts == 1);
    CHECK((m.force - f_expected * Vec3::UnitZ()).norm() <= 1e-9 * f_expected);
  }
  {  // the free edge x = L of the flat square, touched from the side and above
    const Vec3 dir = Vec3(1, 0, 1).normalized();
    const Sum m = evaluate(flat_mesh(L, 8), Vec3(L, 0.001, 0) + (r - delta) * dir, r);
    INFO("boundary edge: contacts " << m.contacts << " force " << m.force.transpose());
    CHECK(m.contacts == 1);
    CHECK((m.force - f_expected * dir).norm() <= 1e-9 * f_expected);
  }
}

// A sphere sliding, then rolling, across the fine mesh (its contact hops from triangle to
// triangle every few steps, the history must follow) moves exactly as on the plane.
TEST_CASE("mesh wall: sliding and rolling across a fine mesh = plane", "[dem][mesh]") {
  ThreadScope one_thread(1);
  // skin 4 mm: some 200 candidate triangles per step (more than any fixed-size buffer of 64)
  const double skin = GENERATE(1e-3, 4e-3);
  const double r = 5e-3, L = 0.03;
  Vec3 v_end[2], w_end[2], x_end[2];
  for (int k = 0; k < 2; ++k) {
    Scene sc(0.5, Vec3(0, 0, -9.81), 1e-5);
    sc.table.set_pair(sc.ia, sc.iw, pair_properties(0.5, 0.3, 0.05));
    sc.o.law.rolling = RollingModel::Epsd2;
    sc.o.skin = skin;
    DemSystem sys(sc.o, sc.table);
    std::unique_ptr<Wall> w;
    if (k == 0)
      w = flat_mesh(L, 60);  // h = 1 mm
    else
      w = std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1));
    w->set_material(sc.iw);
    sys.add_wall(std::move(w));
    const double m = sphere_mass(r, kGrit.density);
    const double delta =
        std::pow(m * 9.81 / (4.0 / 3.0 * E_eff(kGrit, kSteel) * std::sqrt(r)), 2.0 / 3.0);
    sys.particles().add(Vec3(-0.01, -0.003, r - delta), Vec3(0.4, 0.1, 0), Vec3::Zero(), r,
                        kGrit.density, sc.ia);
    for (int s = 0; s < 5000; ++s) sys.step();  // 50 ms: slides ~ 15 ms, then rolls ~ 20 mm
    v_end[k] = sys.particles().velocity[0];
    w_end[k] = sys.particles().omega[0];
    x_end[k] = sys.particles().position[0];
  }
  INFO("skin " << skin << ": mesh v " << v_end[0].transpose() << " w " << w_end[0].transpose()
               << "; plane v " << v_end[1].transpose() << " w " << w_end[1].transpose());
  // Round-off only: the mesh contact point and normal differ from the plane's in the last bits
  // (1e-16 relative), and 5000 steps of a non-chaotic single-sphere motion amplify that little.
  CHECK((v_end[0] - v_end[1]).norm() <= 1e-9 * v_end[1].norm());
  CHECK((w_end[0] - w_end[1]).norm() <= 1e-9 * w_end[1].norm());
  CHECK((x_end[0] - x_end[1]).norm() <= 1e-12);
}

// Just beside a shared edge or a shared vertex (nanometres to micrometres off it, on either
// side, where face, edge and vertex candidates nearly coincide and round-off decides the
// closest-point regions): still exactly one contact, equal to the plane's.
TEST_CASE("mesh wall: near an edge or vertex, within round-off, one contact", "[dem][mesh]") {
  ThreadScope one_thread(1);
  const double r = 5e-3, L = 0.02, h = 2 * L / 8, delta = 1e-5;
  int bad = 0, cases = 0;
  for (double eps : {1e-13, 1e-11, 1e-10, 1e-9, 3e-9, 1e-8, 1e-7, 1e-6})
    for (int side : {-1, 1})
      for (const Vec3& base : {Vec3(0.5 * h, 0, 0), Vec3(0.3 * h, 0.3 * h, 0), Vec3(0, 0, 0)}) {
        const Vec3 off = base.norm() == 0 ? Vec3(1, 0.37, 0).normalized()
                         : base.y() == 0  ? Vec3(0, 1, 0)
                                          : Vec3(1, -1, 0).normalized();
        const Vec3 c = base + side * eps * off + Vec3(0, 0, r - delta);
        const Sum mesh = evaluate(flat_mesh(L, 8), c, r);
        const Sum plane = evaluate(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1)), c, r);
        ++cases;
        if (mesh.contacts != 1 || (mesh.force - plane.force).norm() > 1e-9 * plane.force.norm()) {
          if (bad++ < 4)
            WARN("eps " << eps << " side " << side << " at " << base.transpose() << ": contacts "
                        << mesh.contacts << " force " << mesh.force.transpose());
        }
      }
  INFO(bad << " of " << cases << " positions wrong");
  CHECK(bad == 0);
}

TEST_CASE("placement check: a sphere overlaps a wall exactly when it touches it", "[dem][mesh]") {
  // DemSystem::sphere_overlaps_wall (the insertion's check, trough_bulk.cpp): a sphere of
  // r = 5 mm above the flat mesh and a plane at z = 0.04 m, at gaps of -1e-6 and +1e-6 m to
  // each, over a vertex, an edge and a face: the answer follows the sign of the gap (1e-6 m is
  // 1e3 times the closest-point round-off at these sizes).
  Scene sc(0.5, Vec3::Zero(), 1e-9);
  DemSystem sys(sc.o, sc.table);
  auto mesh = flat_mesh(0.02, 8);
  mesh->set_material(sc.iw);
  sys.add_wall(std::move(mesh));
  auto lid = std::make_unique<PlaneWall>(Vec3(0, 0, 0.04), Vec3(0, 0, -1));
  lid->set_material(sc.iw);
  sys.add_wall(std::move(lid));
  sys.prepare_wall_queries();
  const double r = 5e-3, h = 0.04 / 8;
  for (const Vec3& at : {Vec3(0, 0, 0), Vec3(0.5 * h, 0, 0), Vec3(2.0 / 3.0 * h, h / 3.0, 0)})
    for (double gap : {-1e-6, 1e-6}) {
      INFO("over (" << at.transpose() << "), gap " << gap);
      CHECK(sys.sphere_overlaps_wall(at + Vec3(0, 0, r + gap), r) == (gap < 0));
      CHECK(sys.sphere_overlaps_wall(at + Vec3(0, 0, 0.04 - r - gap), r) == (gap < 0));
    }
  // Between the two, touching neither.
  CHECK_FALSE(sys.sphere_overlaps_wall(Vec3(0, 0, 0.02), r));
}

TEST_CASE("mesh wall: the candidate search returns every triangle within reach, and only those",
          "[dem][mesh]") {
  // MeshWall::near_features looks up a grid of the triangles' boxes; its answer must be the
  // triangles whose closest point lies within r + range of the centre, ascending, whatever the
  // grid: checked against every triangle of the mesh, with the same closest-point function, so
  // the two must agree exactly. Two meshes: a troughed strip (a flat middle and two wings at 35
  // degrees, randomly perturbed nodes, moved again before a second build) and two small flat
  // patches 500 m apart, whose bounding box would need ~1e13 cells of the mean triangle size:
  // the grid coarsens its cells instead, which must not change the answer.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto troughed = [&]() {
    std::vector<Vec3> nodes;
    std::vector<std::array<int, 3>> tris;
    const int nx = 24, ny = 18;
    const double h = 0.02, wing = 35 * M_PI / 180;
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const double s = (j - ny / 2) * h;  // arc length across the belt
        const double mid = 0.06;
        Vec3 p(i * h, s, 0);
        if (std::abs(s) > mid) {
          const double out = std::abs(s) - mid;
          p.y() = std::copysign(mid + out * std::cos(wing), s);
          p.z() = out * std::sin(wing);
        }
        nodes.push_back(p + 0.002 * Vec3(u(rng), u(rng), u(rng)));
      }
    auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    return std::make_pair(nodes, tris);
  };
  auto check_against_every_triangle = [&](const MeshWall& w, const Vec3& lo, const Vec3& hi) {
    std::uniform_real_distribution<double> t01(0, 1);
    int found = 0;
    for (int s = 0; s < 3000; ++s) {
      Vec3 c;
      for (int a = 0; a < 3; ++a) c[a] = lo[a] + t01(rng) * (hi[a] - lo[a]);
      const double r = 0.004 + 0.01 * t01(rng), range = 1e-3;
      std::vector<int> got;
      w.near_features(c, r, range, got);
      std::vector<int> want;
      for (int t = 0; t < static_cast<int>(w.triangles().size()); ++t) {
        const auto& tri = w.triangles()[t];
        int region;
        double bw[3];
        const Vec3 cp = closest_point_on_triangle(c, w.nodes()[tri[0]], w.nodes()[tri[1]],
                                                  w.nodes()[tri[2]], region, bw);
        if ((c - cp).squaredNorm() < (r + range) * (r + range)) want.push_back(t);
      }
      found += !want.empty();
      INFO("centre " << c.transpose() << ", r " << r);
      REQUIRE(got == want);
    }
    return found;
  };
  SECTION("troughed strip, built, then moved and built again") {
    auto [nodes, tris] = troughed();
    MeshWall w(nodes, tris);
    w.prepare_build();
    // Centres over the whole strip and 3 cm around it: on, under, beside and far from the mesh.
    const Vec3 lo(-0.03, -0.22, -0.03), hi(0.51, 0.22, 0.12);
    CHECK(check_against_every_triangle(w, lo, hi) > 300);  // a tenth at least near the mesh
    for (auto& p : nodes) p += Vec3(0.003, 0, 0.001) + 0.003 * Vec3(u(rng), u(rng), u(rng));
    w.set_nodes(nodes, std::vector<Vec3>(nodes.size(), Vec3::Zero()));
    w.prepare_build();
    CHECK(check_against_every_triangle(w, lo, hi) > 300);
  }
  SECTION("two patches 500 m apart: coarser cells, the same answer") {
    std::vector<Vec3> nodes;
    std::vector<std::array<int, 3>> tris;
    for (double x0 : {0.0, 500.0}) {
      const int base = static_cast<int>(nodes.size());
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) nodes.emplace_back(x0 + 0.01 * i, 0.01 * j, 0.0);
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const int a = base + j * 5 + i;
          tris.push_back({a, a + 1, a + 6});
          tris.push_back({a, a + 6, a + 5});
        }
    }
    MeshWall w(nodes, tris);
    w.prepare_build();
    for (double x0 : {0.0, 500.0})
      CHECK(check_against_every_triangle(w, Vec3(x0 - 0.02, -0.02, -0.02),
                                         Vec3(x0 + 0.06, 0.06, 0.03)) > 300);
  }
}
