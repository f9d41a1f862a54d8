#pragma once
// The DEM domain: its box and periodic axes, with the minimum-image displacement and the wrap
// into the box that the neighbour search, the force kernel, the integrator and the diagnostics
// share.
#include <array>
#include <cmath>

#include "core/vec3.hpp"

namespace beltlab::dem {

class DemDomain {
 public:
  DemDomain() = default;
  /// Throws InputError unless max > min on every axis.
  DemDomain(const Vec3& min, const Vec3& max, const std::array<bool, 3>& periodic);

  const Vec3& min() const { return min_; }
  const Vec3& max() const { return max_; }
  const std::array<bool, 3>& periodic() const { return periodic_; }
  bool any_periodic() const { return any_periodic_; }
  /// The box length on a periodic axis, 0 on the others, m.
  double periodic_length(int axis) const { return box_[axis]; }

  /// Minimum-image displacement a - b, m.
  Vec3 displacement(const Vec3& a, const Vec3& b) const {
    Vec3 d = a - b;
    if (any_periodic_)
      for (int k = 0; k < 3; ++k) d[k] -= box_[k] * std::nearbyint(d[k] * inv_box_[k]);
    return d;
  }
  /// Maps x into the box on the periodic axes.
  void wrap(Vec3& x) const {
    for (int k = 0; k < 3; ++k)
      if (periodic_[k]) {
        const double lo = min_[k];
        x[k] = lo + (x[k] - lo) - box_[k] * std::floor((x[k] - lo) * inv_box_[k]);
      }
  }
  /// True when x lies outside the box on a non-periodic axis.
  bool outside(const Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (!periodic_[a] && (x[a] < min_[a] || x[a] > max_[a])) return true;
    return false;
  }

 private:
  Vec3 min_ = Vec3(-1, -1, -1), max_ = Vec3(1, 1, 1);
  std::array<bool, 3> periodic_ = {false, false, false};
  Vec3 box_ = Vec3::Zero(), inv_box_ = Vec3::Zero();  // periodic lengths (0 on other axes)
  bool any_periodic_ = false;
};

}  // namespace beltlab::dem
