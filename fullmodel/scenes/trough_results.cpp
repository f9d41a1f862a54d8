#include "trough_results.hpp"

#include <cmath>
#include <string>

#include "baselines/krause_hettler.hpp"

namespace beltlab::fullmodel {

void record_krause_hettler_comparison(const conveyor::ConveyorDesign& design,
                                      const std::vector<RollForceWindow>& roll_window, int mid,
                                      double rho_bulk, double bed_weight_N_per_m,
                                      io::RunRecord& rec) {
  baselines::KrauseHettlerInput kh = design.to_baseline_inputs().krause_hettler;
  const size_t centre = 3 * mid + 1, left = 3 * mid, right = 3 * mid + 2;
  // Records Krause-Hettler's loads for kh and the middle roll and side inner bearings over them.
  const auto record_krause_hettler = [&](const std::string& suffix) {
    const baselines::KrauseHettlerLoads k = baselines::krause_hettler_loads(kh);
    rec.set("krause_hettler_middle_normal_N" + suffix, k.middle_roll_normal_n, "N");
    rec.set("krause_hettler_side_normal_N" + suffix, k.side_roll_normal_n, "N");
    rec.set("krause_hettler_side_inner_bearing_N" + suffix, k.side_inner_bearing_n, "N");
    rec.set("krause_hettler_load_ratio" + suffix, k.load_ratio, "-");
    rec.set("middle_normal_over_krause_hettler" + suffix,
            roll_window[centre].normal.mean / k.middle_roll_normal_n, "-");
    rec.set("side_inner_bearing_over_krause_hettler" + suffix,
            0.5 * (roll_window[left].inner.mean + roll_window[right].inner.mean) /
                k.side_inner_bearing_n,
            "-");
    return k;
  };
  const double section_weight_N_per_m = record_krause_hettler("").bulk_weight_per_length_n_m;
  // Measured on the seed001 study: the bed 11 % under the section (bench/RESULTS.md).
  if (section_weight_N_per_m > 0 && bed_weight_N_per_m > 0) {
    kh.bulk.bulk_density_kg_m3 = rho_bulk * bed_weight_N_per_m / section_weight_N_per_m;
    rec.set("krause_hettler_bulk_density_at_bed_load_kg_m3", kh.bulk.bulk_density_kg_m3, "kg/m3");
    record_krause_hettler("_at_bed_load");
  }
}

void record_balance_check(const io::SceneConfig::View& root, double roll_reaction_error,
                          io::RunRecord& rec) {
  const auto run_keys = root.sub("run");
  const double support_tolerance = run_keys.real("support_tolerance");
  const double energy_tolerance = run_keys.real("energy_tolerance");
  const double energy_error = rec.real("energy_balance_error");
  const bool balanced = std::abs(roll_reaction_error) <= support_tolerance &&
                        std::abs(energy_error) <= energy_tolerance;
  rec.set("balances_within_tolerance", static_cast<long long>(balanced ? 1 : 0));
  if (std::abs(roll_reaction_error) > support_tolerance)
    rec.warn("the rolls carry " + std::to_string(100 * roll_reaction_error) +
             " % of belt and bed weight off (run.support_tolerance = " +
             std::to_string(100 * support_tolerance) +
             " %): the bed is not yet stationary on the belt; lengthen run.settle_time or "
             "run.transport_time");
  if (std::abs(energy_error) > energy_tolerance)
    rec.warn("the coupled energy balance is off by " + std::to_string(energy_error) +
             " (run.energy_tolerance = " + std::to_string(energy_tolerance) + ")");
}

}  // namespace beltlab::fullmodel
