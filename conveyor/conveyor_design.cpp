#include "conveyor_design.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/options_validity.hpp"
#include "design_keys.hpp"

namespace beltlab::conveyor {

namespace {

/// A baselines/ message names its own parameters (free_belt_edge_m); the design's user knows the
/// design keys (bulk.free_edge): both are named.
std::string with_design_key_names(std::string message) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"free_belt_edge_m", "bulk.free_edge"},
      {"belt_width_m", "belt.width"},
      {"centre_roll_length_m", "trough.roll.length"},
      {"side_roll_length_m", "trough.roll.length"},
      {"roll_gap_m", "trough.roll_gap"},
      {"troughing_angle_deg", "trough.troughing_angle"},
      {"surcharge_angle_deg", "bulk.surcharge_angle"}};
  for (const auto& [baseline, key] : kNames) {
    const std::string from = baseline, to = std::string(key) + " (" + baseline + ")";
    for (size_t at = message.find(from); at != std::string::npos;
         at = message.find(from, at + to.size())) {
      if (at > 0 && message[at - 1] == '(') continue;  // already named
      message.replace(at, from.size(), to);
    }
  }
  return message;
}

// IsValid, and the bulk cross section it computes to check the trough (to_baseline_inputs
// keeps it rather than computing it again). `changed` null: every key's range; else only those
// keys' (the others are a valid design's).
bool valid_design(const ConveyorDesign& design, std::string* why,
                  baselines::TroughCrossSection* section,
                  const std::vector<const DesignKey*>* changed = nullptr) {
  const Belt& belt = design.belt;
  const IdlerStation& station = design.station;
  const Operation& operation = design.operation;
  const Bulk& bulk = design.bulk;
  // Each key within its range (the same ranges the scenes and design files enforce), read off
  // one copy (the keys reach the members through a mutable reference).
  ConveyorDesign values = design;
  const auto in_range = [&](const DesignKey& k) {
    const double v = k.value(values);
    const auto& s = k.spec;
    const bool above = s.min_inclusive ? v >= s.min : v > s.min;
    const bool below = s.max_inclusive ? v <= s.max : v < s.max;
    return std::isfinite(v) && above && below;
  };
  const auto out_of_range = [&](const DesignKey& k) {
    const auto& s = k.spec;
    return invalid(why, s.path + " = " + number_text(k.value(values)) + " " + s.unit +
                            ": allowed " + s.range_text());
  };
  if (changed) {
    for (const DesignKey* k : *changed)
      if (!in_range(*k)) return out_of_range(*k);
  } else {
    for (const DesignKey& k : design_keys())
      if (!in_range(k)) return out_of_range(k);
  }
  if (!(operation.gravity_m_s2 > 0) || !std::isfinite(operation.gravity_m_s2))
    return invalid(why, "gravity = " + number_text(operation.gravity_m_s2) + " m/s2: allowed > 0");
  // The belt must lie on all three rolls (trough_rig.cpp makes the same checks for the FEM).
  const double reach = 3 * station.roll_length_m + 2 * station.roll_gap_m;
  if (belt.width_m > reach)
    return invalid(why, "belt.width = " + number_text(belt.width_m) +
                            " m is wider than the station's "
                            "three rolls (" +
                            number_text(reach) +
                            " m); allowed at most 3 trough.roll.length + 2 trough.roll_gap");
  if (0.5 * belt.width_m <= 0.5 * station.roll_length_m + station.roll_gap_m)
    return invalid(why, "belt.width = " + number_text(belt.width_m) +
                            " m: the belt does not reach the side rolls; allowed belt.width > "
                            "trough.roll.length + 2 trough.roll_gap");
  if (belt.vxy * belt.vxy >= belt.Ex_Pa / belt.Ey_Pa)
    return invalid(why, "belt.vxy = " + number_text(belt.vxy) +
                            ": an orthotropic membrane needs vxy^2 < belt.Ex / belt.Ey = " +
                            number_text(belt.Ex_Pa / belt.Ey_Pa));
  if (bulk.wall_friction_angle_deg > bulk.internal_friction_angle_deg)
    return invalid(why, "bulk.wall_friction_angle = " + number_text(bulk.wall_friction_angle_deg) +
                            " deg: allowed at most bulk.internal_friction_angle = " +
                            number_text(bulk.internal_friction_angle_deg) + " deg");
  if (belt.bottom_cover_m + belt.top_cover_m >= belt.thickness_m)
    return invalid(why, "belt.top_cover + belt.bottom_cover = " +
                            number_text(belt.top_cover_m + belt.bottom_cover_m) +
                            " m: allowed below belt.thickness = " + number_text(belt.thickness_m) +
                            " m (the carcass lies between them)");
  // The Eulerian belt is tensioned by T - m'_B v^2 (docs/fem.md); it must stay taut.
  const double centrifugal =
      belt.mass_per_length_kg_m() * operation.belt_speed_m_s * operation.belt_speed_m_s;
  if (!(operation.pretension_N > centrifugal))
    return invalid(why, "trough.pretension = " + number_text(operation.pretension_N) +
                            " N is not above m'_B v^2 = " + number_text(centrifugal) +
                            " N; allowed T > m'_B v^2 at belt.speed");
  try {
    const baselines::TroughCrossSection c =
        baselines::trough_cross_section(design.trough_geometry());
    if (section) *section = c;
  } catch (const InputError& e) {
    return invalid(why, "the bulk cross section: " + with_design_key_names(e.what()));
  }
  return true;
}

}  // namespace

bool ConveyorDesign::IsValid(std::string* why) const {
  return valid_design(*this, why, nullptr);
}

baselines::TroughGeometry ConveyorDesign::trough_geometry() const {
  baselines::TroughGeometry g;
  g.belt_width_m = belt.width_m;
  g.centre_roll_length_m = g.side_roll_length_m = station.roll_length_m;
  g.roll_gap_m = station.roll_gap_m;
  g.troughing_angle_deg = station.troughing_angle_deg;
  g.free_belt_edge_m =
      bulk.free_edge_m > 0 ? bulk.free_edge_m : baselines::din_free_belt_edge_m(belt.width_m);
  g.surcharge_angle_deg = bulk.surcharge_angle_deg;
  return g;
}

BaselineInputs ConveyorDesign::to_baseline_inputs() const {
  return to_baseline_inputs_checked(nullptr);
}

BaselineInputs ConveyorDesign::to_baseline_inputs(
    const std::vector<const DesignKey*>& changed) const {
  return to_baseline_inputs_checked(&changed);
}

BaselineInputs ConveyorDesign::to_baseline_inputs_checked(
    const std::vector<const DesignKey*>* changed) const {
  BaselineInputs b;
  if (std::string why; !valid_design(*this, &why, &b.cross_section, changed))
    throw InputError("the design: " + why);
  baselines::KrauseHettlerInput& kh = b.krause_hettler;
  kh.trough = trough_geometry();
  kh.bulk.bulk_density_kg_m3 = bulk.bulk_density_kg_m3;
  kh.bulk.internal_friction_angle_deg = bulk.internal_friction_angle_deg;
  kh.bulk.wall_friction_angle_deg = bulk.wall_friction_angle_deg;
  kh.idler_spacing_m = station.idler_spacing_m;
  kh.include_belt_weight = true;
  kh.belt_mass_per_area_kg_m2 = belt.mass_per_area_kg_m2();
  kh.gravity_m_s2 = operation.gravity_m_s2;
  b.belt_weight_N_per_m = belt.mass_per_length_kg_m() * operation.gravity_m_s2;
  b.bulk_weight_N_per_m =
      bulk.bulk_density_kg_m3 * (bulk.fill * b.cross_section.area_m2) * operation.gravity_m_s2;
  b.idler_spacing_m = station.idler_spacing_m;
  b.pretension_N = operation.pretension_N;
  b.belt_speed_m_s = operation.belt_speed_m_s;
  return b;
}

baselines::DinSag din_sag(const BaselineInputs& b) {
  return baselines::din_sag(b.belt_weight_N_per_m, b.bulk_weight_N_per_m, b.idler_spacing_m,
                            b.pretension_N);
}

double hettler_flexure_resistance_N(const BaselineInputs& b) {
  const double u3 = baselines::hettler_flexure_resistance_n(
      b.belt_weight_per_span_N(), b.bulk_weight_per_span_N(), b.pretension_N);
  return baselines::hettler_flexure_resistance_at_speed_n(u3, b.belt_speed_m_s);
}

HettlerFlexure hettler_flexure(const BaselineInputs& b) {
  HettlerFlexure h;
  h.total_N = hettler_flexure_resistance_N(b);
  h.bulk_N = baselines::din_bulk_flexure_resistance_n(h.total_N);
  return h;
}

HettlerFlexure hettler_flexure(const ConveyorDesign& design) {
  return hettler_flexure(design.to_baseline_inputs());
}

}  // namespace beltlab::conveyor
