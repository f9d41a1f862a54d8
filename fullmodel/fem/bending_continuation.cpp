#include "bending_continuation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace beltlab::fem {

namespace {
std::string scale_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", s);
  return b;
}
}  // namespace

int finish_ramp_by_bending_continuation(BeltProblem& problem, BeltModel& model,
                                        NewtonSolver& newton, Eigen::VectorXd& x, LoadRamp& ramp,
                                        const std::string& label, const BendingContinuation& opt) {
  if (&problem.model() != &model)
    throw std::logic_error("finish_ramp_by_bending_continuation: the model is not the problem's");
  if (!(opt.first_scale > 0 && opt.first_scale < 1 && opt.min_scale > 0 && opt.steps > 0))
    throw std::invalid_argument(
        "finish_ramp_by_bending_continuation: first_scale in (0, 1), min_scale > 0 and steps > 0 "
        "required");
  // Whatever happens below, the model leaves with its own bending law.
  struct Restore {
    BeltModel& m;
    ~Restore() { m.set_bending_scale(1.0); }
  } restore{model};
  int iterations = 0;

  // The rest of the ramp, less stiff. A failing ramp keeps its converged increments (x and
  // the contributions' history are an equilibrium at its load factor) and goes on softer.
  double s = opt.first_scale;
  for (;;) {
    model.set_bending_scale(s);
    // As many increments as the ramp's own size (LoadRamp::start: 64 of its smallest) leaves.
    const int steps = std::max(
        1, static_cast<int>(std::lround((1.0 - ramp.load_factor) / (64 * ramp.min_increment))));
    LoadRamp rest = LoadRamp::start(ramp.load_factor, steps);
    try {
      iterations += problem.solve_static(newton, x, rest,
                                         label + " (bending x " + scale_text(s) + ")", nullptr);
      ramp.load_factor = rest.load_factor;
      break;
    } catch (const NewtonFailure&) {
      ramp.load_factor = rest.load_factor;
      if (s * 0.25 < opt.min_scale) throw;
      s *= 0.25;
    }
  }

  // The bending law back to the belt's own at the full load, in equal steps of log(scale).
  double step = -std::log(s) / opt.steps;
  int halvings = 0;
  while (s < 1.0) {
    double next = s * std::exp(step);
    if (next > 1.0 - 1e-9) next = 1.0;
    model.set_bending_scale(next);
    Eigen::VectorXd trial = x;
    try {
      iterations += newton
                        .solve(problem.static_system(1.0), trial,
                               label + " (bending x " + scale_text(next) + ", load factor 1)")
                        .iterations;
    } catch (const NewtonFailure&) {
      if (++halvings > opt.max_halvings) throw;
      step *= 0.5;
      continue;
    }
    x = trial;
    problem.commit(x);
    s = next;
  }
  ramp.load_factor = 1.0;
  ramp.recovered = true;
  // As solve_static does after a recovered ramp: the failed attempts' saved state is no longer
  // the run's diagnosis (NewtonOptions::failure_state_path).
  if (!newton.options().failure_state_path.empty())
    std::remove(newton.options().failure_state_path.c_str());
  return iterations;
}

}  // namespace beltlab::fem
