#include "profile_peak.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace beltlab::fullmodel::scenes {

ProfilePeak find_profile_peak(const std::vector<double>& position,
                              const std::vector<double>& values, double from, double to,
                              double separation) {
  if (position.size() != values.size())
    throw std::invalid_argument("find_profile_peak: " + std::to_string(position.size()) +
                                " positions for " + std::to_string(values.size()) + " values");
  ProfilePeak p;
  const int n = static_cast<int>(values.size());
  auto in_range = [&](int k) { return position[k] >= from && position[k] <= to; };
  for (int k = 0; k < n; ++k)
    if (in_range(k) && (!p.found || values[k] > p.value)) {
      p.found = true;
      p.index = k;
      p.value = values[k];
      p.position = position[k];
    }
  if (!p.found) return p;
  for (int k = 0; k < n; ++k) {
    if (!in_range(k) || std::abs(position[k] - p.position) < separation) continue;
    if (p.second_index < 0 || values[k] > p.second_value) {
      p.second_index = k;
      p.second_value = values[k];
      p.second_position = position[k];
    }
  }
  // A peak at or below zero has no scale to compare the runner-up with: call it undefined (0).
  if (p.second_index >= 0) p.margin = p.value > 0 ? 1 - p.second_value / p.value : 0.0;
  return p;
}

}  // namespace beltlab::fullmodel::scenes
