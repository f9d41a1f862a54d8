#pragma once
// What the loaded trough takes after every coupled step and records over its stationary window:
// the fallen particles parked, each phase's fastest impact, every roll's forces, the measured
// station's load ratio and sag, the drive's power and the bulk's and belt's dissipation
// (trough_window.hpp), the bed's surcharge angle, the "coupled" time series, and the belt's
// configuration averaged over the window (its stationary deflection, for the slice scene). What
// carries from step to step goes into every restart file.
#include <string>

#include "coupled_window.hpp"
#include "fullmodel/io/run_record.hpp"
#include "surcharge_angle.hpp"
#include "trough_bed.hpp"
#include "trough_impacts.hpp"
#include "trough_phases.hpp"
#include "trough_rig.hpp"
#include "trough_window.hpp"

namespace beltlab::fullmodel {

class TroughMeasurement {
 public:
  /// Adds the "coupled" series and binds the step-to-step state. References must outlive it.
  TroughMeasurement(const io::SceneConfig::View& root, const TroughRig& rig, TroughBed& bed,
                    CoupledBelt& belt, const TroughSteps& steps, RunContext& context,
                    io::RunRecord& record);

  /// After every coupled step.
  CoupledWindow::Step after_step();
  /// The loading's steps, then the transport's: the phase a step k lies in.
  bool loading(const CoupledWindow::Step& step) const { return step.index < steps_.settle; }
  /// The automatic window's stop rule: at least run.measure_time long and the flexure
  /// resistance's relative standard error at or below `target`.
  bool window_done(double target) const;

  /// The progress line of a step, "loading" or "transport", at from + span (k + 1) / total_steps.
  void report_progress(RunContext& context, const CoupledWindow::Step& step, double from,
                       double span, long long total_steps) const {
    window_.report_progress(context, step, loading(step) ? "loading" : "transport", from, span,
                            total_steps);
  }

  const std::vector<RollForceWindow>& rolls() const { return window_.rolls(); }
  /// The window mean of the rolls' vertical reaction, N.
  double roll_sum_N() const { return stats_.roll_sum_N.mean(); }
  const PhaseImpacts& impacts() const { return impacts_; }

  /// The window's results: roll_forces, load ratio, sag, roll reactions, the bulk flexure
  /// resistance per idler spacing from the drive's power and from the dissipated power
  /// (belt_speed_m_s > 0, else a warning), the trough window's standard errors, the automatic
  /// window's outcome, the surcharge angle, the coupling's balances, and the stationary
  /// deflection (field stationary/belt/control_points, stationary_period_m).
  void record(const TroughSchedule& schedule, double belt_speed_m_s, io::RunRecord& record);

 private:
  const TroughRig& rig_;
  TroughBed& bed_;
  CoupledBelt& cb_;
  TroughSteps steps_;
  io::TimeSeries& series_;
  CoupledWindow window_;
  TroughWindow stats_;
  Eigen::VectorXd x_window_;  // sum of the belt's configurations over the window
  long long n_window_ = 0;
  PhaseImpacts impacts_;
  double z_fallen_m_;
  SurchargeAngleWindow surcharge_;
};

}  // namespace beltlab::fullmodel
