// Insertion by mass fractions, packing without overlap, density scaling.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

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
