#pragma once
// The outputs of the reduced model and the physics baseline each is the correction of
// (docs/rom.md): the analytic estimate that carries the output's scaling with the design, so
// that what the Gaussian process learns is a slowly varying factor (log(value / baseline)).
//
//   sag_max_m                     DIN 22101 sag (q_belt + q_bulk) lT^2 / (8 Fpre) (seed 001 eq. 1)
//   sag_position_x_over_lT        0.5, the symmetric cable's
//   middle_normal_N, side_normal_N, side_inner_bearing_N, side_outer_bearing_N, load_ratio
//                                 Krause-Hettler with the belt's weight, passive state, at the
//                                 design's load (the DIN section's bulk density times the fill:
//                                 its pressures scale with rho g at a fixed section)
//   bulk_flexure_resistance_energy_N
//                                 Hettler's eq. (4), bulk share by DIN 22101 (18 of 23). Of the
//                                 trough's two estimators the one from the bulk's dissipated power:
//                                 its window error is a tenth of the drive power's
//                                 (trough_window.hpp)
//   belt_flexure_resistance_N     Hettler's eq. (4), belt share by DIN 22101 (5 of 23)
//
// sag_ratio is sag_max_m / lT exactly and is derived from sag_max_m, not modelled apart.
#include <array>
#include <string>
#include <vector>

#include "conveyor/conveyor_design.hpp"

namespace beltlab::rom {

enum class Baseline {
  kDinSag,
  kHalfSpan,
  kKrauseHettlerMiddle,
  kKrauseHettlerSide,
  kKrauseHettlerSideInnerBearing,
  kKrauseHettlerSideOuterBearing,
  kKrauseHettlerLoadRatio,
  kHettlerBulkFlexure,
  kHettlerBeltFlexure,
};
inline constexpr int kBaselineCount = static_cast<int>(Baseline::kHettlerBeltFlexure) + 1;
using BaselineValues = std::array<double, kBaselineCount>;
std::string baseline_name(Baseline baseline);
Baseline baseline_from_name(const std::string& name, const std::string& what);

struct ModelledOutput {
  std::string name;  // the trough scene's result
  std::string unit;
  Baseline baseline;
};

/// The outputs the reduced model fits, each with its baseline, in the order of a prediction.
const std::vector<ModelledOutput>& modelled_outputs();

/// Every baseline of a design at once (the Krause-Hettler loads are computed once), indexed by
/// Baseline. InputError for an invalid design.
std::vector<double> baseline_values(const conveyor::ConveyorDesign& design);
/// The same without allocating (the batch prediction's per-design path).
void baseline_values(const conveyor::ConveyorDesign& design, BaselineValues& values);
/// The same for a design that differs from a valid one only in the keys `changed`
/// (ConveyorDesign::to_baseline_inputs(changed): only their ranges are checked again).
void baseline_values(const conveyor::ConveyorDesign& design,
                     const std::vector<const conveyor::DesignKey*>& changed,
                     BaselineValues& values);

}  // namespace beltlab::rom
