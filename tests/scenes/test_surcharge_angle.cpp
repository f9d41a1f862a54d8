// The surcharge angle fit (fullmodel/scenes/surcharge_angle.hpp) against a synthetic bed of known
// roof angle: DIN 22101's cross section, a symmetric roof of slope beta over the trough.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "fullmodel/scenes/surcharge_angle.hpp"

using namespace beltlab;

namespace {
// The top grains of a bed 1 m long whose surface is the roof z = h0 - |y| tan(beta) over a
// trough (the side belts rise at 36 deg beyond a = 0.16 m), out to where the roof meets the
// side belt (the loaded edge; beyond it the belt is bare): spheres of 16-24 mm at random (x, y),
// each with its top on the surface, 5 per bin of 0.02 m and 0.1 m of slice on average.
// beta < 0: a valley, the surface rising outwards.
void roof_bed(double beta_deg, std::vector<Vec3>& x, std::vector<double>& r) {
  const double h0 = 0.12, a = 0.16;
  const double tb = std::tan(beta_deg * M_PI / 180), tl = std::tan(36 * M_PI / 180);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uy(-0.3, 0.3), ur(0.008, 0.012);
  for (int k = 0; k < 15000; ++k) {
    const double px = ux(rng), py = uy(rng), radius = ur(rng);
    const double belt = std::max(0.0, (std::abs(py) - a) * tl);
    const double top = h0 - std::abs(py) * tb;
    if (top < belt + 2 * radius) continue;
    x.emplace_back(px, py, top - radius);
    r.push_back(radius);
  }
}

fullmodel::SurchargeProfileOptions options() {
  fullmodel::SurchargeProfileOptions o;
  o.x_min_m = 0;
  o.x_max_m = 1;
  o.slice_length_m = 0.1;
  o.half_range_m = 0.5;
  o.bin_width_m = 0.02;
  o.min_z_m = -0.05;
  return o;
}
}  // namespace

TEST_CASE("the surcharge fit recovers the roof angle of a synthetic bed, and a valley's sign",
          "[surcharge]") {
  const double beta = GENERATE(15.0, 25.0, -5.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  roof_bed(beta, x, r);
  // Grains fallen off the belt's edges (below min_z) must not widen the flanks.
  for (double y : {-0.45, 0.45}) x.emplace_back(0.3, y, -0.2), r.push_back(0.01);
  fullmodel::SurchargeProfile profile(options());
  profile.sample(x, r);
  profile.sample(x, r);  // a stationary bed: the mean of two samples is the surface
  const auto f = profile.fit();
  INFO("beta " << beta << ": fitted " << f.angle_deg << " +- " << f.angle_std_error_deg);
  // 10 slices x 2 flanks. A bin's surface is its highest grain's top, which lies on the roof
  // at the grain's |y|: the bin's inner edge at best, half a bin inside its centre on average,
  // the same shift on every bin of a flank, which moves the line but not its slope. What tilts
  // it is the scatter of the highest top within a bin (the surface drops a bin's width x
  // tan(beta) across it, 5 grains per bin and slice sample that), about 2 mm on a fitted range
  // of 5-7 bins (0.1 m): 0.5 deg bounds it with a margin (measured: 15.00 and 24.98 deg), and
  // the flanks' scatter of this amount is the reported error (measured 0.014 and 0.026 deg).
  CHECK(f.flanks_used == 20);
  CHECK(f.angle_deg == Approx(beta).margin(0.5));
  CHECK(f.angle_std_error_deg < 0.25);
  // The mean profile of a roof peaks on the centre line, a valley's at its edges.
  double hmax = 0, ymax = 0;
  for (size_t k = 0; k < f.profile_y_m.size(); ++k)
    if (f.profile_h_m[k] > hmax) hmax = f.profile_h_m[k], ymax = f.profile_y_m[k];
  if (beta > 0)
    CHECK(std::abs(ymax) <= 0.02);
  else
    CHECK(std::abs(ymax) >= 0.28);
}

TEST_CASE("the surcharge fit refuses what it cannot fit", "[surcharge]") {
  fullmodel::SurchargeProfile empty(options());
  CHECK_THROWS_AS(empty.fit(), InputError);  // no samples
  auto o = options();
  o.slice_length_m = 2.0;  // longer than the bed
  CHECK_THROWS_WITH(fullmodel::SurchargeProfile(o), Catch::Contains("surcharge_fit.slice_length"));
  o = options();
  o.inner = 0.9;
  o.outer = 0.5;
  CHECK_THROWS_WITH(fullmodel::SurchargeProfile(o), Catch::Contains("surcharge_fit.inner"));
}
