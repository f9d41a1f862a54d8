#include "trough_window.hpp"

#include <cmath>
#include <string>

namespace beltlab::fullmodel {

void TroughWindow::add(const std::vector<fem::RollForces>& f, int mid, double ratio, double sag,
                       double sag_pos, double roll_sum, double drive, double bulk_fx,
                       double bulk_dissipated_J, double belt_damping_J, double fem_dt_s) {
  const fem::RollForces &left = f[3 * mid], &centre = f[3 * mid + 1], &right = f[3 * mid + 2];
  load_ratio.add(ratio);
  sag_max_m.add(sag);
  sag_position.add(sag_pos);
  middle_normal_N.add(centre.normal_N);
  side_normal_N.add(0.5 * (left.normal_N + right.normal_N));
  side_inner_bearing_N.add(0.5 * (left.bearing_inner_N + right.bearing_inner_N));
  side_outer_bearing_N.add(0.5 * (left.bearing_outer_N + right.bearing_outer_N));
  roll_sum_N.add(roll_sum);
  drive_power_W.add(drive);
  bulk_force_x_N.add(bulk_fx);
  bulk_dissipation_W.add((bulk_dissipated_J - last_bulk_dissipated_J) / fem_dt_s);
  belt_damping_W.add((belt_damping_J - last_belt_damping_J) / fem_dt_s);
  last_bulk_dissipated_J = bulk_dissipated_J;
  last_belt_damping_J = belt_damping_J;
}

double TroughWindow::flexure_relative_error() const {
  const double se = bulk_dissipation_W.std_error();
  if (std::isnan(se)) return NAN;
  return bulk_dissipation_W.mean() != 0 ? se / std::abs(bulk_dissipation_W.mean()) : INFINITY;
}

void declare_trough_window_results(io::ResultSchema& r) {
  r.add_with_error("middle_normal_N", "N", "the measured station's centre roll normal force");
  r.add_with_error("side_normal_N", "N", "its side rolls' normal force (mean of the two)");
  r.add_with_error("side_inner_bearing_N", "N",
                   "its side rolls' inner bearing force (next to the centre roll, mean of two)");
  r.add_with_error("side_outer_bearing_N", "N", "its side rolls' outer bearing force");
  r.add_with_error("belt_flexure_resistance_N", "N",
                   "belt flexure resistance per idler spacing from the belt's damping power over "
                   "v (the model's Kelvin-Voigt damping, belt.kelvin_voigt_time)",
                   true);
  r.add("window_batches", "-", "full batches of the batch-means errors (8 at least for an error)");
  r.add(
      "window_batch_correlation", "-",
      "lag-1 correlation of the bulk dissipation's batch means: above 0.3 the batches are shorter "
      "than the signal's correlation time and the errors are too small",
      true);
}

namespace {

/// Lag-1 correlation of batch means above which the batches are too short for their error
/// (Flyvbjerg & Petersen 1989: uncorrelated blocks are the condition of the estimate; 0.3 is
/// about twice the sampling scatter of a lag-1 estimate over 16-32 batches, 1/sqrt(n)).
constexpr double kMaxBatchCorrelation = 0.3;

/// A standard error where the window gave one (no NaN ever leaves a run).
void set_error(io::RunRecord& rec, const std::string& key, double value, const std::string& unit) {
  if (std::isfinite(value)) rec.set(key, value, unit);
}

}  // namespace

void record_trough_window(const TroughWindow& w, double lT, double v, int spans,
                          io::RunRecord& rec) {
  rec.set("middle_normal_N", w.middle_normal_N.mean(), "N");
  set_error(rec, "middle_normal_std_error_N", w.middle_normal_N.std_error(), "N");
  rec.set("side_normal_N", w.side_normal_N.mean(), "N");
  set_error(rec, "side_normal_std_error_N", w.side_normal_N.std_error(), "N");
  rec.set("side_inner_bearing_N", w.side_inner_bearing_N.mean(), "N");
  set_error(rec, "side_inner_bearing_std_error_N", w.side_inner_bearing_N.std_error(), "N");
  rec.set("side_outer_bearing_N", w.side_outer_bearing_N.mean(), "N");
  set_error(rec, "side_outer_bearing_std_error_N", w.side_outer_bearing_N.std_error(), "N");
  set_error(rec, "load_ratio_std_error", w.load_ratio.std_error(), "-");
  set_error(rec, "sag_max_std_error_m", w.sag_max_m.std_error(), "m");
  set_error(rec, "sag_ratio_std_error", w.sag_max_m.std_error() / lT, "-");
  set_error(rec, "sag_position_x_over_lT_std_error", w.sag_position.std_error(), "-");
  rec.set("window_batches", static_cast<long long>(w.bulk_dissipation_W.batches()));
  const double rho = w.bulk_dissipation_W.batch_lag1_correlation();
  if (std::isfinite(rho)) {
    rec.set("window_batch_correlation", rho, "-");
    if (rho > kMaxBatchCorrelation)
      rec.warn("the window's batch means are correlated (lag-1 " + std::to_string(rho) + " > " +
               std::to_string(kMaxBatchCorrelation) +
               "): its batches are shorter than the signal's correlation time, so the standard "
               "errors are too small; lengthen run.measure_time");
  } else {
    rec.warn("the window had too few steps for batch-means standard errors (fewer than " +
             std::to_string(WindowStatistic::kMinBatches) + " batches)");
  }
  if (v > 0) {
    const double per_span = 1.0 / (v * spans);
    set_error(rec, "bulk_flexure_resistance_std_error_N", w.drive_power_W.std_error() * per_span,
              "N");
    set_error(rec, "bulk_flexure_resistance_energy_std_error_N",
              w.bulk_dissipation_W.std_error() * per_span, "N");
    rec.set("belt_flexure_resistance_N", w.belt_damping_W.mean() * per_span, "N");
    set_error(rec, "belt_flexure_resistance_std_error_N", w.belt_damping_W.std_error() * per_span,
              "N");
  }
}

}  // namespace beltlab::fullmodel
