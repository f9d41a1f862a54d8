// Angle of repose: the fit against cones of known angle, and the lifting-cylinder test's trend
// with friction.
#include <catch2/catch.hpp>
#include <cmath>

#include "fullmodel/fullmodel.hpp"
#include "fullmodel/scenes/repose_fit.hpp"

using namespace beltlab;

TEST_CASE("repose fit recovers the angle of an ideal cone", "[repose]") {
  const double alpha = GENERATE(15.0, 25.0, 35.0);
  const double d = 0.002, H = 0.06, R = H / std::tan(alpha * M_PI / 180);
  std::vector<Vec3> x;
  std::vector<double> r;
  // The top sphere of every column of a square lattice under the cone surface
  // h(rho) = H - rho tan(alpha), plus a monolayer beyond the toe.
  for (double px = -R - 5 * d; px <= R + 5 * d; px += d)
    for (double py = -R - 5 * d; py <= R + 5 * d; py += d) {
      const double rho = std::hypot(px, py);
      const double h = std::max(d, H - rho * std::tan(alpha * M_PI / 180));
      x.emplace_back(px, py, h - 0.5 * d);
      r.push_back(0.5 * d);
    }
  const auto f = fullmodel::fit_repose_angle(x, r, {});
  // The surface is sampled by the lattice (spacing d) and binned by d: the residual tilt is a
  // fraction of d over the flank length (~0.6 R >= 50 d), below 0.5 deg.
  CHECK(f.angle_deg == Approx(alpha).margin(0.5));
  CHECK(f.heap_height_m == Approx(H).margin(2 * d));
  CHECK(f.sectors_used == 8);
}

TEST_CASE("too small a heap is refused with a reason", "[repose]") {
  std::vector<Vec3> x(10, Vec3::Zero());
  std::vector<double> r(10, 0.001);
  CHECK_THROWS_WITH(fullmodel::fit_repose_angle(x, r, {}), Catch::Contains("at least 50"));
}

namespace {
// A smaller heap than data/scenes/repose.toml (1500 beads of 4 mm from a 40 mm tube lifted at
// 0.1 m/s) so that each run takes seconds, with `more` overrides; the same seed and thread count
// for every run. The beads at 5 MPa, at which the grids below were measured (the shipped file's
// 10 MPa, chosen for the margin of its taller column's pour to the overlap guard, takes 1.4x the
// steps).
io::RunRecord small_heap(const std::vector<io::Override>& more) {
  std::vector<io::Override> o = {{"repose.particles", "1500"},
                                 {"materials.grit.youngs_modulus", "5.0e6"},
                                 {"repose.cylinder_radius", "0.02"},
                                 {"repose.lift_speed", "0.1"},
                                 {"repose.heap_settle_time", "0.5"}};
  o.insert(o.end(), more.begin(), more.end());
  const auto scene =
      fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/repose.toml", o);
  return fullmodel::run_scene(scene, {.threads = 2, .seed = 7});
}

double repose_angle(double mu_s, double mu_r) {
  return small_heap({{"pairs.0.friction", std::to_string(mu_s)},
                     {"pairs.0.rolling_friction", std::to_string(mu_r)}})
      .real("angle_of_repose_deg");
}
}  // namespace

TEST_CASE("angle of repose grows with sliding and with rolling friction",
          "[repose][dem][two_cores]") {
  // Grids where each step changes the angle by 2.5-5 deg (measured: mu_s 0.05/0.1/0.3 gave
  // 10.2/12.9/17.5 deg, mu_r 0/0.1/0.3 gave 14.8/17.5/20.5 deg), several times the small heap's
  // standard error (0.2-0.6 deg). Above mu_s ~ 0.3 the angle of spheres saturates (0.7: 17.1 deg),
  // so the sliding grid stays below it.
  const double a_s1 = repose_angle(0.05, 0.1), a_s2 = repose_angle(0.1, 0.1),
               a_mid = repose_angle(0.3, 0.1);
  const double a_r0 = repose_angle(0.3, 0.0), a_r3 = repose_angle(0.3, 0.3);
  INFO("mu_s 0.05/0.1/0.3: " << a_s1 << " " << a_s2 << " " << a_mid);
  INFO("mu_r 0/0.1/0.3: " << a_r0 << " " << a_mid << " " << a_r3);
  CHECK(a_s1 < a_s2);
  CHECK(a_s2 < a_mid);
  CHECK(a_r0 < a_mid);
  CHECK(a_mid < a_r3);
}

TEST_CASE("the lift that stops once the tube has cleared the heap gives the full lift's heap",
          "[repose][dem][two_cores]") {
  // The test's small heap (1500 beads of 4 mm from a 40 mm tube lifted at 0.1 m/s), once with
  // the lift stopped when the tube's bottom is a diameter above every grain under it, once
  // lifted by the tube's whole height. The runs are the same up to the stop (the same seed and
  // threads; past it the tube touches nothing), so the angles differ only by what the heap did
  // in the full lift's remaining 0.64 s beyond what the rest test let it do: measured 0.001 deg
  // against a fit error of 1.2 deg. Within the fit's standard error is the requirement.
  auto run = [](const char* lift) { return small_heap({{"repose.lift", lift}}); };
  const io::RunRecord cleared = run("cleared"), full = run("full");
  INFO("cleared: " << cleared.real("angle_of_repose_deg") << " +- "
                   << cleared.real("angle_of_repose_std_error_deg") << " deg after a lift of "
                   << cleared.real("lift_time_s")
                   << " s; full: " << full.real("angle_of_repose_deg") << " +- "
                   << full.real("angle_of_repose_std_error_deg") << " deg");
  CHECK(std::abs(cleared.real("angle_of_repose_deg") - full.real("angle_of_repose_deg")) <=
        full.real("angle_of_repose_std_error_deg"));
  // The stop came before the full lift's end (1 s), with the tube's bottom above the heap.
  CHECK(cleared.real("lift_time_s") < 0.9 * full.real("lift_time_s"));
  CHECK(cleared.real("lift_height_m") > cleared.real("heap_height_m"));
  CHECK(cleared.stats.steps < full.stats.steps);
}
