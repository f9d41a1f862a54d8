#pragma once
// Eight doubles at once in GCC's vector extension: one AVX-512 register, two AVX ones or four
// SSE ones, whatever the target has; the arithmetic is the same in every lane. The batch
// predictions' hand-written loops (vector_exponential.hpp, posterior_rows.cpp) are written in
// it, so that they keep their intermediate values in registers across steps that Eigen's
// expressions would store between.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace beltlab::rom::lanes {

constexpr std::ptrdiff_t kWidth = 8;
typedef double Lanes __attribute__((vector_size(kWidth * sizeof(double))));
typedef std::int64_t LaneBits __attribute__((vector_size(kWidth * sizeof(double))));

/// kWidth consecutive doubles from p (no alignment needed).
inline Lanes load(const double* p) {
  Lanes x;
  std::memcpy(&x, p, sizeof x);
  return x;
}

/// x into kWidth consecutive doubles at p.
inline void store(double* p, Lanes x) {
  std::memcpy(p, &x, sizeof x);
}

}  // namespace beltlab::rom::lanes
