#include "output_baselines.hpp"

#include "baselines/krause_hettler.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"

namespace beltlab::rom {

namespace {

struct BaselineName {
  Baseline baseline;
  const char* name;
};
constexpr BaselineName kNames[] = {
    {Baseline::kDinSag, "din_sag"},
    {Baseline::kHalfSpan, "half_span"},
    {Baseline::kKrauseHettlerMiddle, "krause_hettler_middle"},
    {Baseline::kKrauseHettlerSide, "krause_hettler_side"},
    {Baseline::kKrauseHettlerSideInnerBearing, "krause_hettler_side_inner_bearing"},
    {Baseline::kKrauseHettlerSideOuterBearing, "krause_hettler_side_outer_bearing"},
    {Baseline::kKrauseHettlerLoadRatio, "krause_hettler_load_ratio"},
    {Baseline::kHettlerBulkFlexure, "hettler_bulk_flexure"},
    {Baseline::kHettlerBeltFlexure, "hettler_belt_flexure"},
};
static_assert(sizeof(kNames) / sizeof(kNames[0]) == kBaselineCount, "a baseline without a name");

}  // namespace

std::string baseline_name(Baseline baseline) {
  for (const auto& n : kNames)
    if (n.baseline == baseline) return n.name;
  return "unknown";
}

Baseline baseline_from_name(const std::string& name, const std::string& what) {
  for (const auto& n : kNames)
    if (name == n.name) return n.baseline;
  throw InputError(what + ": unknown baseline '" + name +
                   "'; known: " + known_names(kNames, &BaselineName::name));
}

const std::vector<ModelledOutput>& modelled_outputs() {
  static const std::vector<ModelledOutput> outputs = {
      {"sag_max_m", "m", Baseline::kDinSag},
      {"sag_position_x_over_lT", "-", Baseline::kHalfSpan},
      {"middle_normal_N", "N", Baseline::kKrauseHettlerMiddle},
      {"side_normal_N", "N", Baseline::kKrauseHettlerSide},
      {"side_inner_bearing_N", "N", Baseline::kKrauseHettlerSideInnerBearing},
      {"side_outer_bearing_N", "N", Baseline::kKrauseHettlerSideOuterBearing},
      {"load_ratio", "-", Baseline::kKrauseHettlerLoadRatio},
      {"bulk_flexure_resistance_energy_N", "N", Baseline::kHettlerBulkFlexure},
      {"belt_flexure_resistance_N", "N", Baseline::kHettlerBeltFlexure},
  };
  return outputs;
}

std::vector<double> baseline_values(const conveyor::ConveyorDesign& design) {
  BaselineValues v;
  baseline_values(design, v);
  return {v.begin(), v.end()};
}

namespace {
// Every baseline from the design and its baselines' inputs.
void baselines_of(const conveyor::ConveyorDesign& design, const conveyor::BaselineInputs& b,
                  BaselineValues& v) {
  v[static_cast<int>(Baseline::kDinSag)] = conveyor::din_sag(b).max_sag_m;
  v[static_cast<int>(Baseline::kHalfSpan)] = 0.5;
  // Krause-Hettler at the design's load: the full section's pressures scale with rho g, so the
  // fill enters as a density factor (the trough scene compares so, "at the bed's load").
  baselines::KrauseHettlerInput kh = b.krause_hettler;
  kh.bulk.bulk_density_kg_m3 *= design.bulk.fill;
  const baselines::KrauseHettlerLoads k = baselines::krause_hettler_loads(kh, b.cross_section);
  v[static_cast<int>(Baseline::kKrauseHettlerMiddle)] = k.middle_roll_normal_n;
  v[static_cast<int>(Baseline::kKrauseHettlerSide)] = k.side_roll_normal_n;
  v[static_cast<int>(Baseline::kKrauseHettlerSideInnerBearing)] = k.side_inner_bearing_n;
  v[static_cast<int>(Baseline::kKrauseHettlerSideOuterBearing)] = k.side_outer_bearing_n;
  v[static_cast<int>(Baseline::kKrauseHettlerLoadRatio)] = k.load_ratio;
  const conveyor::HettlerFlexure h = conveyor::hettler_flexure(b);
  v[static_cast<int>(Baseline::kHettlerBulkFlexure)] = h.bulk_N;
  v[static_cast<int>(Baseline::kHettlerBeltFlexure)] = h.belt_N();
}
}  // namespace

void baseline_values(const conveyor::ConveyorDesign& design, BaselineValues& v) {
  baselines_of(design, design.to_baseline_inputs(), v);
}

void baseline_values(const conveyor::ConveyorDesign& design,
                     const std::vector<const conveyor::DesignKey*>& changed, BaselineValues& v) {
  baselines_of(design, design.to_baseline_inputs(changed), v);
}

}  // namespace beltlab::rom
