#pragma once
// The coupled run of the loaded trough in time (seed 001 fig. 2 e-f): the loading (e), the bulk
// falling and settling on the belt at rest for run.settle_time; the transport (f) at belt.speed
// for run.transport_time, whose last run.measure_time is the stationary window. The automatic
// window (run.measure_time_max > 0) goes on past run.measure_time until the standard error of the
// flexure resistance is below run.flexure_std_error_target of its value, or up to
// run.measure_time_max (the run then ends later than run.transport_time).
#include <functional>
#include <vector>

#include "fullmodel/io/scene_config.hpp"
#include "phase.hpp"

namespace beltlab::fullmodel {

class CoupledBelt;
struct TroughBed;

struct TroughSchedule {
  double settle_s = 0, transport_s = 0, measure_s = 0;
  double measure_max_s = 0;         // > 0: the automatic window
  double flexure_error_target = 0;  // relative standard error at which it ends
  bool automatic_window() const { return measure_max_s > 0; }
};

/// run.* (InputError naming the keys for a window outside the transport or an automatic window
/// shorter than run.measure_time).
TroughSchedule read_trough_schedule(const io::SceneConfig::View& root);

/// The schedule in coupled steps of fem_dt_s, counted from the coupling's start.
struct TroughSteps {
  long long settle = 0, transport = 0, measure = 0;
  long long measure_max = 0;   // the automatic window's longest; else measure
  long long window_start = 0;  // the window's first step
  long long total = 0;         // the last step of the longest run
};
TroughSteps trough_steps(const TroughSchedule& schedule, double fem_dt_s);

/// The phases loading, transport (up to the window) and measure. The transport starts the belt
/// at belt_speed_m_s (the bed is given it once: a resumed run has it in the restored bulk) and
/// both it and the window run at transport_subcycles. window_done: the automatic window's stop
/// rule (null for a fixed window). The per-step action and the window's reset of the balances
/// are attach_window's (coupled_window.hpp).
std::vector<Phase> trough_phases(const TroughSchedule& schedule, const TroughSteps& steps,
                                 double fem_dt_s, TroughBed& bed, CoupledBelt& belt,
                                 double belt_speed_m_s, int transport_subcycles,
                                 std::function<bool()> window_done);

}  // namespace beltlab::fullmodel
