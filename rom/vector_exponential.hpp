#pragma once
// e^x of many values at once, without a division: the batch predictions' kernel matrix and
// output bounds take one exponential per entry, and Eigen's vectorised exp (a Pade form) divides
// once per value, which costs as much as the rest of the Matern kernel together.
//
// Cody and Waite's range reduction (Muller, "Elementary Functions", 3rd ed., section 11.3):
// x = n ln 2 + r with n = round(x / ln 2), |r| <= ln(2) / 2, ln 2 split in a high part of 32
// significant bits (n ln2_hi exact for |n| < 2^21) and the rest; e^r by its Taylor polynomial of
// degree 13 (remainder r^14 / 14! < 2^-57 relative), by Horner; 2^n from exponent bits, in two
// factors 2^floor(n/2) 2^ceil(n/2) so that the results near the ends of the range (2^1024 e^r,
// and the subnormal ones down to 2^-1074) need no special case.
//
// Accuracy (tests/rom/test_vector_exponential.cpp): within 1 ulp of std::exp where e^x is a
// normal number (-708.39 <= x <= 709.78), within one subnormal step below it; 0 below
// -745.14, +inf above 709.79, NaN for NaN, as std::exp.
#include "rom/lanes.hpp"

namespace beltlab::rom {

// In the header, so that the kernel's loops inline it: its constants stay in registers.

namespace vector_exponential_detail {

using lanes::LaneBits;
using lanes::Lanes;

constexpr double kLog2e = 1.4426950408889634074;
// ln 2 = kLn2High + kLn2Low: kLn2High has 32 significant bits, so n kLn2High is exact.
constexpr double kLn2High = 0.693147180369123816490;
constexpr double kLn2Low = 1.90821492927058770002e-10;
// 1.5 2^52: adding and subtracting it rounds to the nearest integer (|value| < 2^51).
constexpr double kRoundingShift = 6755399441055744.0;
// e^x rounds to zero below -745.13 (half the smallest subnormal, 2^-1075) and overflows above
// 709.78: arguments beyond are clamped to a value beyond, which gives the same 0 or inf.
constexpr double kLowestArgument = -746.0;
constexpr double kHighestArgument = 710.0;

// 2^k for integer k in [-1022, 1023] from the exponent bits.
inline Lanes power_of_two(LaneBits k) {
  const LaneBits bits = (k + 1023) << 52;
  Lanes p;
  std::memcpy(&p, &bits, sizeof p);
  return p;
}

}  // namespace vector_exponential_detail

/// e^x in every lane.
inline lanes::Lanes exp_lanes(lanes::Lanes x) {
  using namespace vector_exponential_detail;
  // Clamped to where the scaling below still holds: e^-746 rounds to 0 and e^710 overflows to
  // inf by themselves, so no case is needed (NaN stays NaN: both comparisons are false).
  x = x < kLowestArgument ? kLowestArgument : x;
  x = x > kHighestArgument ? kHighestArgument : x;
  const Lanes n = (x * kLog2e + kRoundingShift) - kRoundingShift;
  const Lanes r = (x - n * kLn2High) - n * kLn2Low;
  // Taylor coefficients 1/k!, k = 13 ... 0.
  Lanes p = r * (1.0 / 6227020800.0) + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // n in [-1076, 1024]: each half-power is a normal number, and the product rounds once (to a
  // subnormal, to 0 or to inf at the ends).
  const LaneBits k = __builtin_convertvector(n, LaneBits);
  const LaneBits half = k >> 1;
  return (p * power_of_two(half)) * power_of_two(k - half);
}

/// values[i] = e^values[i] for i < count.
inline void exp_in_place(double* values, std::ptrdiff_t count) {
  using lanes::kWidth;
  std::ptrdiff_t i = 0;
  for (; i + kWidth <= count; i += kWidth)
    lanes::store(values + i, exp_lanes(lanes::load(values + i)));
  if (i == count) return;
  // The last, partial group of lanes padded with zeros: every value takes the same arithmetic.
  lanes::Lanes x{};
  const std::size_t bytes = static_cast<std::size_t>(count - i) * sizeof(double);
  std::memcpy(&x, values + i, bytes);
  x = exp_lanes(x);
  std::memcpy(values + i, &x, bytes);
}

}  // namespace beltlab::rom
