#pragma once
// A phase of a scene (fill, settle, lift, shear, ...): a stretch of time integration with its own
// stopping rule and per-step action. A scene that can resume expresses its run as a sequence of
// phases; the driver runs them in order and, resuming, skips the phases the restart file's cursor
// says are done and continues the current one at its step (docs/restart.md).
#include <functional>
#include <string>
#include <utility>

namespace beltlab::fullmodel {

struct Phase {
  Phase(std::string phase_name, double duration, std::function<bool()> stop_rule = nullptr)
      : name(std::move(phase_name)), duration_s(duration), stop(std::move(stop_rule)) {}
  std::string name;
  double duration_s = 0;  // longest simulated time; steps = round(duration_s / dt)
  /// Ends the phase early (checked every 100 steps).
  std::function<bool()> stop;
  /// Before the first step; also when a run resumes inside the phase (resumed = true), so that
  /// what it sets up once (say, which particles form a lid) is set up only once. The driver
  /// reads duration_s after it: a start that finds nothing to do may set it to 0 (no steps).
  std::function<void(bool resumed)> start;
  /// After every step (a servo, sampling): it must keep its state in bound variables.
  std::function<void()> each_step;
  /// After the last step, with the simulated time the phase took.
  std::function<void(double elapsed_s)> end;
};

}  // namespace beltlab::fullmodel
