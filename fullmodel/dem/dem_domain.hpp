#pragma once
// The DEM domain: its box and periodic axes, with the minimum-image displacement and the wrap
// into the box that the neighbour search, the force kernel, the integrator and the diagnostics
// share.
#include <array>
#include <cmath>

#include "core/vec3.hpp"

namespace beltlab::dem {

/// |d|^2 from d's components in registers. Eigen's squaredNorm reads a Vec3's first two
/// components as one pair from memory; after a minimum image (three scalar results) the compiler
/// stores them one by one and that read waits for the stores to retire (no store-to-load
/// forwarding), in the force kernel's and the integrator's innermost loops.
inline double squared_length(const Vec3& d) {
  return d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
}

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

  // The two below build their result from three scalars, in registers (see squared_length).
  /// Minimum-image displacement a - b, m.
  Vec3 displacement(const Vec3& a, const Vec3& b) const {
    const Vec3 d = a - b;
    if (!any_periodic_) return d;
    return Vec3(d.x() - box_.x() * std::nearbyint(d.x() * inv_box_.x()),
                d.y() - box_.y() * std::nearbyint(d.y() * inv_box_.y()),
                d.z() - box_.z() * std::nearbyint(d.z() * inv_box_.z()));
  }
  /// x mapped into the box on the periodic axes.
  Vec3 wrapped(const Vec3& x) const {
    return Vec3(wrapped(x.x(), 0), wrapped(x.y(), 1), wrapped(x.z(), 2));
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

  double wrapped(double x, int axis) const {
    if (!periodic_[axis]) return x;
    const double lo = min_[axis];
    return lo + (x - lo) - box_[axis] * std::floor((x - lo) * inv_box_[axis]);
  }
};

}  // namespace beltlab::dem
