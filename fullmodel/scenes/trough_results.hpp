#pragma once
// The loaded trough's results against the weight it carries: the roll loads against
// Krause-Hettler's (seed 001's comparison), for the design's full DIN 22101 cross section and at
// the bed's own load, and the run's balances against their tolerances.
#include <vector>

#include "conveyor/conveyor_design.hpp"
#include "coupled_scene_support.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"

namespace beltlab::fullmodel {

/// Krause-Hettler's roll loads (baselines/krause_hettler.hpp), with the belt weight, for the
/// design's full DIN cross section (compare at bulk.fill = 1), and the measured station's window
/// means over them (middle_normal_over_krause_hettler, side_inner_bearing_over_krause_hettler).
/// Again at the bed's own load (suffix _at_bed_load, and
/// krause_hettler_bulk_density_at_bed_load_kg_m3): the bed on the belt weighs less than the DIN
/// section it was inserted into (particles not placed, fallen off, the packing), and
/// Krause-Hettler's pressures scale with rho g at a fixed section, so the section at the density
/// that gives the bed's weight per length compares the roll forces without that deficit.
/// rolls: every roll's window, the measured station's at 3 station + 0, 1, 2 (left, centre,
/// right).
void record_krause_hettler_comparison(const conveyor::ConveyorDesign& design,
                                      const std::vector<RollForceWindow>& rolls,
                                      int measured_station, double bulk_density_kg_m3,
                                      double bed_weight_N_per_m, io::RunRecord& record);

/// balances_within_tolerance: 1 when |roll_reaction_error| <= run.support_tolerance and the
/// recorded |energy_balance_error| <= run.energy_tolerance, with a warning for each that is not.
/// A run whose bed is not carried by the rolls (still settling, particles lost) or whose energy
/// does not balance is so flagged, so that training sets keep it out of a fit (rom/).
void record_balance_check(const io::SceneConfig::View& root, double roll_reaction_error,
                          io::RunRecord& record);

}  // namespace beltlab::fullmodel
