#pragma once
// Range checks for the analytic baselines: a bad input throws beltlab::InputError naming the
// parameter, its value, its unit and the allowed range, so that a quick estimate never returns a
// number computed from nonsense (a negative width, a troughing angle of 100 deg, zero tension).
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace beltlab::baselines {

/// Degrees to radians (inputs are given in degrees, as engineers quote angles).
inline double radians(double deg) {
  return deg * std::numbers::pi / 180.0;
}

/// Throws InputError unless lo <= value <= hi (the bound is excluded where *_open is true).
/// The message reads e.g. "belt_width_m = -0.8 is outside (0, 5] m". Names and units are views:
/// a check that passes allocates nothing (the baselines run inside the ROM's every prediction).
inline void require_in_range(std::string_view name, double value, double lo, double hi,
                             std::string_view unit, bool lo_open = false, bool hi_open = false) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (ok) return;
  std::ostringstream os;
  os << name << " = " << value << " is outside " << (lo_open ? "(" : "[") << lo << ", " << hi
     << (hi_open ? ")" : "]");
  if (!unit.empty() && unit != "-") os << ' ' << unit;
  throw InputError(os.str());
}

/// Throws InputError unless value > 0 and finite.
inline void require_positive(std::string_view name, double value, std::string_view unit) {
  require_in_range(name, value, 0.0, INFINITY, unit, true, true);
}

/// Throws InputError unless value >= 0 and finite.
inline void require_non_negative(std::string_view name, double value, std::string_view unit) {
  require_in_range(name, value, 0.0, INFINITY, unit, false, true);
}

}  // namespace beltlab::baselines
