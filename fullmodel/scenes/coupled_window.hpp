#pragma once
// What the coupled scenes (trough, pipe) take after every coupled step of their phases. Step k,
// counted from the coupling's start, measures from the window's first step on; a time-series row
// is due after every series_every-th step. Either needs every roll's forces, which the window's
// per-roll statistics take while it measures; the Newton iterations of all coupled steps are
// summed. Both sums carry from step to step and go into every restart file.
#include <functional>
#include <string>
#include <vector>

#include "coupled_scene_support.hpp"
#include "fullmodel/fem/roll_contact.hpp"
#include "phase.hpp"

namespace beltlab::fullmodel {

class Checkpointer;
class RunContext;

class CoupledWindow {
 public:
  struct Step {
    long long index = 0;  // k: 0 at the coupling's first step
    bool measuring = false;
    bool series_row = false;
    int newton_iterations = 0;
    bool needs_forces() const { return measuring || series_row; }
  };

  /// Binds the per-roll windows ("roll_window") and the Newton total ("newton_total") into
  /// `checkpoints`. References must outlive it.
  CoupledWindow(CoupledBelt& belt, const fem::RollContact& contact, size_t rolls,
                long long window_start_step, long long series_every, Checkpointer& checkpoints);

  /// After every coupled step, first: where the step lies; its Newton iterations are counted.
  Step begin_step();
  /// Every roll's forces at the belt's position, taken into the per-roll windows if the step
  /// measures.
  std::vector<fem::RollForces> roll_forces(const Step& step);
  /// The progress line "PHASE t=TIME s" at from + span (k + 1) / total_steps.
  void report_progress(RunContext& context, const Step& step, const std::string& phase, double from,
                       double span, long long total_steps) const;

  const std::vector<RollForceWindow>& rolls() const { return rolls_; }
  long long newton_iterations() const { return newton_total_; }

 private:
  CoupledBelt& belt_;
  const fem::RollContact& contact_;
  long long window_start_, series_every_;
  std::vector<RollForceWindow> rolls_;
  long long newton_total_ = 0;
};

/// What the coupled phases of a scene ending in its window (the last of `phases`) do alike:
/// after_step after every coupled step of every phase, and the coupling's balances reset as the
/// window begins, so that those recorded are the window's. A run resumed inside the window keeps
/// its restored balances; a window of no steps (window_steps = 0) resets nothing. A start the
/// window already has runs after the reset.
void attach_window(std::vector<Phase>& phases, long long window_steps,
                   coupling::BeltBulkCoupling& coupling, const std::function<void()>& after_step);

}  // namespace beltlab::fullmodel
