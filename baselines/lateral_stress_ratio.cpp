#include "lateral_stress_ratio.hpp"

#include <cmath>

#include "core/enum_names.hpp"
#include "core/known_names.hpp"
#include "input_checks.hpp"

namespace beltlab::baselines {

// In the order of StressState (Active, Passive, AtRest, Hydrostatic, Custom).
constexpr const char* kStressStates[] = {"active", "passive", "at_rest", "hydrostatic", "custom"};

StressState stress_state_from_name(const std::string& name) {
  if (const auto s = value_named<StressState>(name, kStressStates)) return *s;
  throw InputError("stress_state = \"" + name + "\" is not one of: " + known_names(kStressStates));
}

const char* stress_state_name(StressState s) {
  return name_of(s, kStressStates, "?");
}

double lateral_stress_ratio(StressState s, double internal_friction_angle_deg) {
  require_in_range("internal_friction_angle_deg", internal_friction_angle_deg, 0.0, 90.0, "deg",
                   true, true);
  const double sin_phi = std::sin(radians(internal_friction_angle_deg));
  switch (s) {
    case StressState::Active:
      return (1 - sin_phi) / (1 + sin_phi);
    case StressState::Passive:
      return (1 + sin_phi) / (1 - sin_phi);
    case StressState::AtRest:
      return 1 - sin_phi;
    case StressState::Hydrostatic:
      return 1.0;
    case StressState::Custom:
      break;
  }
  throw InputError("stress_state = \"custom\" needs the lateral stress ratio K itself");
}

}  // namespace beltlab::baselines
