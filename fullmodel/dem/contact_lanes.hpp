#pragma once
// Vector lanes for the contact law: the slots of contact_models.hpp are written once, over a
// real type that is either one contact's `double` or `Lanes`, a SIMD register of contacts
// (std::experimental::simd, as wide as the machine's vectors). The force kernel evaluates the
// pair contacts of a bed Lanes::size() at a time; the wall contacts, the observers and the
// time-step estimates use the same functions on double.
//
// Branches of the law become masks: lane::select(mask, a, b) takes a where mask holds and b
// elsewhere, lane::any(mask) says whether any lane needs a branch's work at all. On double
// they are the plain conditional and the bool itself, so that one contact takes the same
// operations, and the same bits, as written with if-statements.
#include <algorithm>
#include <cmath>
#include <experimental/simd>

#include "core/vec3.hpp"

// g++ 12 reports its own AVX-512 square root (_mm512_sqrt_pd's undefined merge operand) as
// maybe uninitialised wherever it is inlined; the operand is never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace beltlab::dem {

namespace stdx = std::experimental;

using Lanes = stdx::native_simd<double>;
using LaneMask = Lanes::mask_type;

/// A 3-vector of lanes: the Vec3 operations the contact law uses, lane by lane.
struct LaneVec3 {
  Lanes x = 0.0, y = 0.0, z = 0.0;

  static LaneVec3 Zero() { return {}; }
  void setZero() { x = y = z = 0.0; }
  Lanes dot(const LaneVec3& b) const { return x * b.x + y * b.y + z * b.z; }
  Lanes squaredNorm() const { return dot(*this); }
  Lanes norm() const { return stdx::sqrt(squaredNorm()); }
  LaneVec3 cross(const LaneVec3& b) const {
    return {y * b.z - z * b.y, z * b.x - x * b.z, x * b.y - y * b.x};
  }
  LaneVec3 operator-() const { return {-x, -y, -z}; }
  LaneVec3& operator+=(const LaneVec3& b) {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
  LaneVec3& operator-=(const LaneVec3& b) {
    x -= b.x;
    y -= b.y;
    z -= b.z;
    return *this;
  }
  LaneVec3& operator*=(const Lanes& s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

inline LaneVec3 operator+(LaneVec3 a, const LaneVec3& b) {
  return a += b;
}
inline LaneVec3 operator-(LaneVec3 a, const LaneVec3& b) {
  return a -= b;
}
inline LaneVec3 operator*(const Lanes& s, const LaneVec3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline LaneVec3 operator*(const LaneVec3& a, const Lanes& s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline LaneVec3 operator/(const LaneVec3& a, const Lanes& s) {
  return {a.x / s, a.y / s, a.z / s};
}

namespace lane {

inline double sqrt(double a) {
  return std::sqrt(a);
}
inline Lanes sqrt(const Lanes& a) {
  return stdx::sqrt(a);
}
inline double abs(double a) {
  return std::abs(a);
}
inline Lanes abs(const Lanes& a) {
  return stdx::abs(a);
}
inline double min(double a, double b) {
  return std::min(a, b);
}
inline Lanes min(const Lanes& a, const Lanes& b) {
  return stdx::min(a, b);
}
inline double max(double a, double b) {
  return std::max(a, b);
}
inline Lanes max(const Lanes& a, const Lanes& b) {
  return stdx::max(a, b);
}

inline bool any(bool m) {
  return m;
}
inline bool any(const LaneMask& m) {
  return stdx::any_of(m);
}

inline double select(bool m, double a, double b) {
  return m ? a : b;
}
inline Vec3 select(bool m, const Vec3& a, const Vec3& b) {
  return m ? a : b;
}
inline Lanes select(const LaneMask& m, const Lanes& a, const Lanes& b) {
  Lanes r = b;
  stdx::where(m, r) = a;
  return r;
}
inline LaneVec3 select(const LaneMask& m, const LaneVec3& a, const LaneVec3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace lane

}  // namespace beltlab::dem

#pragma GCC diagnostic pop
