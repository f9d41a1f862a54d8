// The peak of a binned profile and its runner-up (fullmodel/scenes/profile_peak.hpp), on
// profiles whose answers are known by construction.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fullmodel/scenes/profile_peak.hpp"

using beltlab::fullmodel::scenes::find_profile_peak;

namespace {
// 100 bins over t_norm 0 ... 1 (the slice's default), centres (k + 0.5) / 100, and 5 run-in bins
// before 0, as the slice records them.
std::vector<double> bin_centres() {
  std::vector<double> t;
  for (int k = -5; k < 100; ++k) t.push_back((k + 0.5) / 100);
  return t;
}
}  // namespace

TEST_CASE("profile peak: one clear peak, as seed 001's Fx", "[slice][peak]") {
  // Seed 001 figs. 5-8 in shape: a small level before mid-span and a Gaussian peak at 0.885
  // lT, 0.08 lT wide. Peak at the bin centre 0.885, value 1 + 0.1; the runner-up a quarter span
  // away at the latest at 0.635, where the Gaussian has fallen to exp(-(0.25 / 0.08)^2) = 5.8e-5.
  const auto t = bin_centres();
  std::vector<double> fx;
  for (double x : t) fx.push_back(0.1 + std::exp(-std::pow((x - 0.885) / 0.08, 2)));
  const auto p = find_profile_peak(t, fx, 0.0, 1.0, 0.25);
  REQUIRE(p.found);
  CHECK(p.position == Approx(0.885));
  CHECK(p.value == Approx(1.1));
  // The runner-up: the bin at 0.885 - 0.25 = 0.635 is 0.25 away to round-off, so the first bin
  // that is certainly far enough is 0.625 or 0.635; either carries 0.1 plus at most 1e-4.
  REQUIRE(p.second_index >= 0);
  CHECK(p.second_position <= 0.635 + 1e-12);
  CHECK(p.second_value == Approx(0.1).margin(1e-4));
  // Margin 1 - 0.1 / 1.1 = 0.909 to the Gaussian's 1e-4.
  CHECK(p.margin == Approx(1 - 0.1 / 1.1).margin(1e-4));
}

TEST_CASE("profile peak: two near-equal humps make the position undefined", "[slice][peak]") {
  // Two humps, as an empty belt's shallow sag can give (bench/RESULTS.md): at 0.145 and 0.955,
  // heights 1.00 and 0.98. The peak is the first; its runner-up the second, margin 1 - 0.98 = 0.02.
  const auto t = bin_centres();
  std::vector<double> fx;
  for (double x : t)
    fx.push_back(0.5 + 0.5 * std::exp(-std::pow((x - 0.145) / 0.05, 2)) +
                 0.48 * std::exp(-std::pow((x - 0.955) / 0.05, 2)));
  const auto p = find_profile_peak(t, fx, 0.0, 1.0, 0.25);
  REQUIRE(p.found);
  CHECK(p.position == Approx(0.145));
  // Each hump's tail adds exp(-(0.81 / 0.05)^2) ~ 1e-114 at the other: nothing.
  CHECK(p.value == Approx(1.0));
  CHECK(p.second_position == Approx(0.955));
  CHECK(p.second_value == Approx(0.98));
  CHECK(p.margin == Approx(0.02).margin(1e-12));
  // Raised by 0.03, the second hump becomes the peak, 0.81 lT away: what noise does to a
  // two-humped profile.
  for (size_t k = 0; k < t.size(); ++k)
    fx[k] += 0.03 * std::exp(-std::pow((t[k] - 0.955) / 0.05, 2));
  const auto q = find_profile_peak(t, fx, 0.0, 1.0, 0.25);
  CHECK(q.position == Approx(0.955));
  CHECK(q.second_position == Approx(0.145));
  CHECK(q.margin == Approx(1 - 1.0 / 1.01));
}

TEST_CASE("profile peak: range, run-in bins, ties and degenerate profiles", "[slice][peak]") {
  const auto t = bin_centres();
  // A profile largest in the run-in (t < 0): the run-in is outside the range and ignored; in
  // the range it falls linearly, so the peak is the first bin in it (0.005) and the runner-up
  // the first bin at least 0.25 from it (0.255 or 0.265).
  std::vector<double> fx;
  for (double x : t) fx.push_back(1 - x);
  auto p = find_profile_peak(t, fx, 0.0, 1.0, 0.25);
  CHECK(p.position == Approx(0.005));
  CHECK(p.second_position >= 0.255 - 1e-12);
  CHECK(p.second_position <= 0.265 + 1e-12);
  // A constant profile: ties go to the first bin; the runner-up equals it, margin 0.
  std::vector<double> flat(t.size(), 2.0);
  p = find_profile_peak(t, flat, 0.0, 1.0, 0.25);
  CHECK(p.position == Approx(0.005));
  CHECK(p.margin == 0);
  // No bin far enough from the peak (a separation longer than the range): no runner-up,
  // margin 1.
  p = find_profile_peak(t, fx, 0.0, 1.0, 2.0);
  CHECK(p.second_index == -1);
  CHECK(p.margin == 1);
  // A peak at or below zero: margin 0 (no scale to compare with).
  std::vector<double> negative(t.size(), -1.0);
  negative[50] = -0.5;
  p = find_profile_peak(t, negative, 0.0, 1.0, 0.25);
  CHECK(p.value == -0.5);
  CHECK(p.margin == 0);
  // No bin in the range.
  p = find_profile_peak(t, fx, 2.0, 3.0, 0.25);
  CHECK_FALSE(p.found);
  // Sizes that do not match.
  CHECK_THROWS_AS(find_profile_peak(t, std::vector<double>(3, 0.0), 0.0, 1.0, 0.25),
                  std::invalid_argument);
}
