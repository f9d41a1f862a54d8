#include "coupled_window.hpp"

#include <sstream>
#include <utility>

#include "scene.hpp"

namespace beltlab::fullmodel {

CoupledWindow::CoupledWindow(CoupledBelt& belt, const fem::RollContact& contact, size_t rolls,
                             long long window_start_step, long long series_every,
                             Checkpointer& checkpoints)
    : belt_(belt),
      contact_(contact),
      window_start_(window_start_step),
      series_every_(series_every),
      rolls_(rolls) {
  checkpoints.bind("roll_window", rolls_);
  checkpoints.bind("newton_total", newton_total_);
}

CoupledWindow::Step CoupledWindow::begin_step() {
  Step s;
  s.index = belt_.steps() - 1;
  s.measuring = s.index >= window_start_;
  s.series_row = (s.index + 1) % series_every_ == 0;
  s.newton_iterations = belt_.last_step().newton_iterations;
  newton_total_ += s.newton_iterations;
  return s;
}

std::vector<fem::RollForces> CoupledWindow::roll_forces(const Step& step) {
  auto f = contact_.roll_forces(belt_.belt().position());
  if (step.measuring)
    for (size_t r = 0; r < rolls_.size(); ++r) rolls_[r].add(f[r]);
  return f;
}

void CoupledWindow::report_progress(RunContext& ctx, const Step& step, const std::string& phase,
                                    double from, double span, long long total_steps) const {
  std::ostringstream os;
  os.precision(3);
  os << phase << " t=" << belt_.belt().time() << " s";
  ctx.progress().update(from + span * static_cast<double>(step.index + 1) / total_steps, os.str());
}

void attach_window(std::vector<Phase>& phases, long long window_steps,
                   coupling::BeltBulkCoupling& coupling, const std::function<void()>& after_step) {
  for (auto& ph : phases) ph.each_step = after_step;
  Phase& window = phases.back();
  window.start = [&coupling, window_steps, then = std::move(window.start)](bool resumed) {
    if (!resumed && window_steps > 0) coupling.reset_balance();
    if (then) then(resumed);
  };
}

}  // namespace beltlab::fullmodel
