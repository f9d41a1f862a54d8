// The division-free exponential of the batch predictions against the C library's std::exp
// (glibc's exp is correctly rounded in practice: its documented error is below 1 ulp).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "rom/vector_exponential.hpp"

using namespace beltlab;

namespace {
// Distance in units in the last place of b (the spacing of doubles at b).
double ulps(double a, double b) {
  return std::abs(a - b) / (std::nextafter(b, std::numeric_limits<double>::infinity()) - b);
}
}  // namespace

TEST_CASE("vector exponential: within 1 ulp of std::exp over the normal range", "[rom]") {
  // 2e6 arguments over the whole range where e^x is normal, plus the ends and zero; a count that
  // is not a multiple of the lane width, so that the padded last group is tested too.
  std::vector<double> x;
  const double lo = -708.39, hi = 709.78;
  const int n = 2000003;
  for (int i = 0; i < n; ++i) x.push_back(lo + (hi - lo) * i / (n - 1));
  x.push_back(0.0);
  x.push_back(-0.0);
  x.push_back(1e-300);
  x.push_back(-1e-17);
  std::vector<double> e = x;
  rom::exp_in_place(e.data(), static_cast<std::ptrdiff_t>(e.size()));
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, ulps(e[i], std::exp(x[i])));
  // 1 ulp: the Taylor remainder is below 2^-57 and the reduction exact to 2^-60; what remains
  // is Horner's rounding, about half an ulp. A wrong coefficient or reduction gives thousands.
  CHECK(worst <= 1.0);
  CHECK(e[static_cast<size_t>(n)] == 1.0);  // e^0 exactly
}

TEST_CASE("vector exponential: subnormal, overflow, infinities and NaN as std::exp", "[rom]") {
  std::vector<double> x = {-708.5,
                           -720.0,
                           -740.0,
                           -745.0,
                           -745.2,
                           -800.0,
                           -std::numeric_limits<double>::infinity(),
                           709.79,
                           710.0,
                           1e10,
                           std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> e = x;
  rom::exp_in_place(e.data(), static_cast<std::ptrdiff_t>(e.size()));
  const double subnormal_step = std::numeric_limits<double>::denorm_min();
  for (size_t i = 0; i < 6; ++i) {
    INFO("x = " << x[i]);
    // Subnormal results have fewer bits: one rounding of the product, within one step of 2^-1074.
    CHECK(std::abs(e[i] - std::exp(x[i])) <= subnormal_step);
  }
  CHECK(e[4] == 0.0);
  CHECK(e[5] == 0.0);
  CHECK(e[6] == 0.0);
  for (size_t i = 7; i < 11; ++i) CHECK(e[i] == std::numeric_limits<double>::infinity());
  CHECK(std::isnan(e[11]));
}
