#include "trough_measurement.hpp"

#include <cmath>

namespace beltlab::fullmodel {

TroughMeasurement::TroughMeasurement(const io::SceneConfig::View& root, const TroughRig& rig,
                                     TroughBed& bed, CoupledBelt& cb, const TroughSteps& steps,
                                     RunContext& ctx, io::RunRecord& rec)
    : rig_(rig),
      bed_(bed),
      cb_(cb),
      steps_(steps),
      series_(rec.add_series("coupled",
                             {"time", "phase", "bulk_force_x", "bulk_force_z", "drive_power",
                              "middle_normal", "side_normal", "roll_force_sum_z", "sag_max",
                              "bulk_kinetic_energy", "newton_iterations"},
                             {"s", "-", "N", "N", "W", "N", "N", "N", "m", "J", "-"})),
      window_(cb, *rig.contact, rig.rolls.size(), steps.window_start,
              root.sub("run").integer("series_every"), ctx.checkpoints()),
      x_window_(Eigen::VectorXd::Zero(rig.x.size())),
      z_fallen_m_(bed.z_fallen_m()),
      surcharge_(root, 0.0, bed.period_m, bed.bulk->particles().radius, 0.5 * rig.width_m + 0.1,
                 z_fallen_m_, ctx.checkpoints()) {
  // What the steps carry to the next outside the solver goes into every restart file.
  auto& checkpoints = ctx.checkpoints();
  checkpoints.bind("window", stats_);
  checkpoints.bind("x_window", x_window_);
  checkpoints.bind("n_window", n_window_);
  checkpoints.bind("impact_speed", impacts_.speed_m_s);
}

CoupledWindow::Step TroughMeasurement::after_step() {
  dem::DemSystem& bulk = *bed_.bulk;
  coupling::BeltBulkCoupling& coupled = cb_.coupling();
  const fem::BeltModel& model = *rig_.model;
  const int mid = rig_.measured;
  park_fallen_particles(bulk.particles(), z_fallen_m_);
  const CoupledWindow::Step step = window_.begin_step();
  impacts_.sample(bulk, loading(step));
  const Eigen::VectorXd& x = cb_.belt().position();
  if (step.measuring) {
    x_window_ += x;
    ++n_window_;
    surcharge_.step(bulk.particles().position, bulk.particles().radius);
  }
  if (step.needs_forces()) {
    const auto f = window_.roll_forces(step);
    const auto s = measure_sag(model, x, rig_.station_x, 0.5 * rig_.width_m);
    const double side = 0.5 * (f[3 * mid].normal_N + f[3 * mid + 2].normal_N);
    const Vec3 total = total_roll_force(f);
    if (step.measuring) {
      // The two dissipations alone: the whole balance() would add a pass over the belt's
      // elements at every step of the window.
      stats_.add(f, mid, load_ratio(rig_, f), s.sag_max_m, s.position_over_span, -total.z(),
                 coupled.drive_power(), coupled.bulk_force().x(), coupled.bulk_dissipated_J(),
                 coupled.belt_damping_J(), cb_.options().fem_dt_s);
    }
    if (step.series_row)
      series_.append({cb_.belt().time(), loading(step) ? 0.0 : 1.0, coupled.bulk_force().x(),
                      coupled.bulk_force().z(), coupled.drive_power(), f[3 * mid + 1].normal_N,
                      side, -total.z(), s.sag_max_m, bulk.kinetic_energy(),
                      static_cast<double>(step.newton_iterations)});
  }
  return step;
}

bool TroughMeasurement::window_done(double target) const {
  const double e = stats_.flexure_relative_error();
  return n_window_ >= steps_.measure && e <= target;
}

void TroughMeasurement::record(const TroughSchedule& schedule, double v, io::RunRecord& rec) {
  const fem::BeltModel& model = *rig_.model;
  const coupling::BeltBulkCoupling& coupled = cb_.coupling();
  const double lT = rig_.idler_spacing_m, fem_dt_s = cb_.options().fem_dt_s;
  const int spans = rig_.stations - 1;
  record_roll_force_windows(rig_.rolls, window_.rolls(), rec);
  rec.set("load_ratio", stats_.load_ratio.mean(), "-");
  rec.set("load_ratio_std", stats_.load_ratio.std(), "-");
  rec.set("sag_max_m", stats_.sag_max_m.mean(), "m");
  rec.set("sag_ratio", stats_.sag_max_m.mean() / lT, "-");
  rec.set("sag_position_x_over_lT", stats_.sag_position.mean(), "-");
  rec.set("roll_reaction_sum_N", stats_.roll_sum_N.mean(), "N");
  // Flexure resistance per idler spacing: the drive's power on the bulk over v (the force the
  // belt's surface motion must overcome), per span of the period; and the bulk's dissipated
  // power over v. In a stationary state they agree; their difference is the departure from it.
  const auto& bal = coupled.balance();
  const double window_s = n_window_ * fem_dt_s;
  if (v > 0) {
    rec.set("bulk_flexure_resistance_N", stats_.drive_power_W.mean() / v / spans, "N");
    rec.set("bulk_flexure_resistance_energy_N", bal.bulk_dissipated_J / window_s / v / spans, "N");
  } else {
    rec.warn("belt.speed = 0: no flexure resistance (it is a force against the belt's motion)");
  }
  rec.set("bulk_force_x_mean_N", stats_.bulk_force_x_N.mean(), "N");
  record_trough_window(stats_, lT, v, spans, rec);
  rec.set("measure_time_reached_s", window_s, "s");
  if (schedule.automatic_window()) {
    const double e = stats_.flexure_relative_error();
    const bool met = e <= schedule.flexure_error_target;
    rec.set("window_met_error_target", static_cast<long long>(met ? 1 : 0));
    if (std::isfinite(e)) rec.set("flexure_relative_std_error", e, "-");
    if (!met)
      rec.warn(
          "the window reached run.measure_time_max = " + std::to_string(schedule.measure_max_s) +
          " s with the flexure resistance's standard error at " +
          (std::isfinite(e) ? std::to_string(100 * e) + " %" : std::string("(none)")) +
          " of its value, above run.flexure_std_error_target = " +
          std::to_string(100 * schedule.flexure_error_target) + " %");
  }
  surcharge_.record(rec);
  record_coupling_balances(coupled, fem_dt_s, window_.newton_iterations(), rec);
  // The stationary deflection (control points and period), for the slice scene.
  if (n_window_ > 0) {
    x_window_ /= static_cast<double>(n_window_);
    const int ncp = model.mesh().control_points();
    rec.fields.push_back({"stationary/belt/control_points", static_cast<size_t>(ncp), 3,
                          std::vector<double>(x_window_.data(), x_window_.data() + 3 * ncp), "m"});
    if (model.mesh().periodic_x())
      rec.set("stationary_period_m", model.mesh().period(x_window_), "m");
  }
}

}  // namespace beltlab::fullmodel
