// Insertion by mass fractions, packing without overlap, density scaling, the packing scene's time
// series and its thread speed-up measurement.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>

#include "fullmodel/dem/insertion.hpp"
#include "fullmodel/fullmodel.hpp"

using namespace beltlab;

TEST_CASE("size classes are inserted in the requested mass fractions", "[insertion]") {
  const dem::SizeDistribution psd({{0.020, 0.5}, {0.0175, 0.3}, {0.015, 0.2}});
  const long long n = 5000;
  const auto d = psd.diameters_for_count(n);
  REQUIRE(static_cast<long long>(d.size()) == n);
  double total = 0, big = 0, small = 0;
  for (double x : d) {
    total += x * x * x;
    if (x == 0.020) big += x * x * x;
    if (x == 0.015) small += x * x * x;
  }
  // Whole particles: a class's mass fraction is off by at most one particle's share,
  // d^3 / sum(d^3) < 1/n * (d_max/d_min)^3 = 4.7e-4 here.
  CHECK(big / total == Approx(0.5).margin(5e-4));
  CHECK(small / total == Approx(0.2).margin(5e-4));
  CHECK(d.front() == 0.020);  // largest first
  // Fines below 15 mm lumped into the smallest kept class (seed 001).
  const dem::SizeDistribution real({{0.020, 0.4}, {0.015, 0.3}, {0.008, 0.2}, {0.002, 0.1}});
  const auto lumped = real.lump_fines_below(0.015);
  REQUIRE(lumped.classes().size() == 2);
  CHECK(lumped.classes().back().mass_fraction == Approx(0.6));
  CHECK_THROWS_WITH(dem::SizeDistribution({{0.01, 0.5}, {0.02, 0.4}}), Catch::Contains("sum to"));
}

TEST_CASE("random sequential packing places spheres without overlap inside the region",
          "[insertion]") {
  std::mt19937_64 rng(3);
  dem::InsertionRegion box;
  box.lo = Vec3(0, 0, 0);
  box.hi = Vec3(0.05, 0.05, 0.05);
  const dem::SizeDistribution psd({{0.004, 0.5}, {0.002, 0.5}});
  const auto res = dem::pack_spheres(box, psd.diameters_for_volume(0.2 * box.volume()), rng);
  CHECK(res.failed == 0);
  long long outside = 0, overlapping = 0;
  for (size_t i = 0; i < res.positions.size(); ++i) {
    for (int a = 0; a < 3; ++a)
      outside += res.positions[i][a] - res.radii[i] < box.lo[a] - 1e-15 ||
                 res.positions[i][a] + res.radii[i] > box.hi[a] + 1e-15;
    for (size_t j = 0; j < i; ++j)
      overlapping +=
          (res.positions[i] - res.positions[j]).norm() < res.radii[i] + res.radii[j] - 1e-15;
  }
  CHECK(res.positions.size() > 500);
  CHECK(outside == 0);
  CHECK(overlapping == 0);
}

TEST_CASE("density scaling gives the target bulk density of the settled bed",
          "[packing][two_cores]") {
  auto scene = fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/packing.toml",
                                     {{"packing.particles", "400"},
                                      {"packing.box_size", "[0.04, 0.04, 0.1]"},
                                      {"packing.fill_top", "0.06"},
                                      {"packing.settle_time", "0.25"},
                                      {"packing.measure_time", "0.01"},
                                      {"packing.target_bulk_density", "1400"}});
  const auto r = fullmodel::run_scene(scene, {.threads = 2});
  CHECK(r.real("particles_inserted") == 400);
  // The bed's mass is scaled by target/measured: exact up to round-off.
  CHECK(r.real("scaled_bulk_density_kg_m3") == Approx(1400).epsilon(1e-12));
  CHECK(r.real("density_scale_factor") ==
        Approx(1400 / r.real("bulk_density_kg_m3")).epsilon(1e-12));
  // A settled frictional bed of spheres is far from both a dilute gas and the densest packing:
  // its packing fraction (with the wall and top-surface layers counted) is 0.4-0.64.
  CHECK(r.real("packing_fraction") > 0.4);
  CHECK(r.real("packing_fraction") < 0.64);
}

TEST_CASE("the time series' elastic energy is the Hertz energy of the bed's overlaps",
          "[packing][energy][two_cores]") {
  // Every step a sample: the series' elastic energy is the one the force evaluation of the
  // sample's step summed (DemDriver asks the step for it), here checked against the Hertz
  // springs' energy recomputed from the final positions, pair by pair and wall by wall.
  auto scene = fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/packing.toml",
                                     {{"packing.particles", "300"},
                                      {"packing.box_size", "[0.04, 0.04, 0.1]"},
                                      {"packing.fill_top", "0.06"},
                                      {"packing.settle_time", "0.05"},
                                      {"packing.measure_time", "0.005"},
                                      {"output.series_every", "1"}});
  const auto r = fullmodel::run_scene(scene, {.threads = 2});
  const io::Field* position = r.find_field("final/particles/position");
  const io::Field* radius = r.find_field("final/particles/radius");
  REQUIRE(position != nullptr);
  REQUIRE(radius != nullptr);
  const auto& x = position->data;
  const auto& rad = radius->data;
  const size_t n = rad.size();
  REQUIRE(n == 300);
  // packing.toml: glass on glass and glass on steel, both E = 1e7 Pa, nu = 0.3: one effective
  // modulus E* = E / (2 (1 - nu^2)) for every contact. Hertz: U = 8/15 E* sqrt(R*) delta^2.5.
  const double e_star = 1e7 / (2 * (1 - 0.3 * 0.3));
  auto hertz = [&](double overlap, double r_eff) {
    return overlap > 0 ? 8.0 / 15.0 * e_star * std::sqrt(r_eff) * std::pow(overlap, 2.5) : 0.0;
  };
  double expected = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    for (size_t j = i + 1; j < n; ++j) {
      const double d = (xi - Vec3(x[3 * j], x[3 * j + 1], x[3 * j + 2])).norm();
      expected += hertz(rad[i] + rad[j] - d, rad[i] * rad[j] / (rad[i] + rad[j]));
    }
    // Floor z = 0 and the side walls x, y = +-0.02 m.
    expected += hertz(rad[i] - xi.z(), rad[i]);
    for (int a = 0; a < 2; ++a) expected += hertz(rad[i] - (0.02 - std::abs(xi[a])), rad[i]);
  }
  const auto elastic = r.series_named("dem").column("elastic_energy");
  REQUIRE(!elastic.empty());
  INFO("series " << elastic.back() << " J, recomputed " << expected << " J");
  REQUIRE(expected > 0);  // a bed under gravity has contacts
  // The same terms summed in another order (threads, batches, walls): a few hundred positive
  // terms, 1e-12 relative with margin for the positions' round trip through the field.
  CHECK(std::abs(elastic.back() - expected) <= 1e-12 * expected);
}

TEST_CASE("the settled bed's thread speed-up is measured in alternating blocks of steps",
          "[packing][two_cores]") {
  auto scene = fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/packing.toml",
                                     {{"packing.particles", "300"},
                                      {"packing.box_size", "[0.04, 0.04, 0.1]"},
                                      {"packing.fill_top", "0.06"},
                                      {"packing.settle_time", "0.02"},
                                      {"packing.measure_time", "0.01"},
                                      {"packing.speedup_block_steps", "7"}});
  const auto r = fullmodel::run_scene(scene, {.threads = 2});
  const long long steps = static_cast<long long>(r.real("measure_steps"));
  const long long one = static_cast<long long>(r.real("measure_one_thread_steps"));
  const long long two = static_cast<long long>(r.real("measure_threads_steps"));
  CHECK(r.real("measure_speedup_threads") == 2);
  // Whole blocks of 7 steps, in turn, the run's count first; a partial last block counts for
  // neither.
  CHECK(one + two == steps / 7 * 7);
  CHECK(two - one == ((steps / 7) % 2 == 1 ? 7 : 0));
  CHECK(r.real("measure_one_thread_wall_time_s") > 0);
  CHECK(r.real("measure_threads_wall_time_s") > 0);
  CHECK(r.real("measure_thread_speedup") ==
        Approx((r.real("measure_one_thread_wall_time_s") / one) /
               (r.real("measure_threads_wall_time_s") / two))
            .epsilon(1e-12));
}

TEST_CASE("the thread speed-up's block length is checked", "[packing]") {
  CHECK_THROWS_WITH(
      fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/packing.toml",
                            {{"packing.speedup_block_steps", "-1"}}),
      Catch::Contains("packing.speedup_block_steps"));
}
