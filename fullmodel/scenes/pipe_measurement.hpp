#pragma once
// What the filled pipe takes after every coupled step and records over its window: every roll's
// forces (coupled_window.hpp), the rolls' summed reaction, the "coupled" time series of the
// middle panel's six rolls; then the panel's results and the roll reactions against belt + bulk
// weight.
#include <vector>

#include "coupled_window.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/io/run_record.hpp"
#include "pipe_rig.hpp"

namespace beltlab::fullmodel {

class PipeCoupledMeasurement {
 public:
  /// The window from coupled step window_start_step on; a series row every series_every steps.
  /// Adds the series and binds the step-to-step state. References must outlive it.
  PipeCoupledMeasurement(const PipeRig& rig, const dem::DemSystem& bulk, CoupledBelt& belt,
                         long long window_start_step, long long series_every,
                         Checkpointer& checkpoints, io::RunRecord& record);
  /// After every coupled step.
  CoupledWindow::Step after_step();
  const CoupledWindow& window() const { return window_; }
  /// roll_forces, the middle panel (record_pipe_panel), roll_reaction_sum_z_N, _y_N and
  /// roll_reaction_error against carried_N (belt + bulk weight).
  void record(const io::SceneConfig::View& root, double carried_N, io::RunRecord& record) const;

 private:
  const PipeRig& rig_;
  const dem::DemSystem& bulk_;
  CoupledBelt& cb_;
  io::TimeSeries& series_;
  CoupledWindow window_;
  RunningStats roll_sum_z_, roll_sum_y_;  // the rolls' summed reaction, N
};

}  // namespace beltlab::fullmodel
