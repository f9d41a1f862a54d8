#include "static_stages.hpp"

#include <sstream>
#include <stdexcept>

#include "checkpointer.hpp"
#include "core/error.hpp"
#include "fullmodel/io/binary_io.hpp"

namespace beltlab::fullmodel {

namespace {
constexpr char kStaticMagic[8] = {'B', 'E', 'L', 'T', 'S', 'T', 'A', '2'};
}  // namespace

StaticStages::StaticStages(fem::BeltProblem& problem, fem::NewtonSolver& newton, Eigen::VectorXd& x,
                           RunContext& context, io::RunRecord* record)
    : problem_(problem), newton_(newton), x_(x), ctx_(context), record_(record) {}

void StaticStages::add_ramp(std::string label, int steps, std::function<void()> set_up,
                            std::function<void(double)> after_increment, RampFallback fallback) {
  Stage s;
  s.label = std::move(label);
  s.ramp_steps = std::max(steps, 1);
  s.set_up = std::move(set_up);
  s.after_increment = std::move(after_increment);
  s.fallback = std::move(fallback);
  stages_.push_back(std::move(s));
}

void StaticStages::add_solves(std::string label, int solves, std::function<void()> set_up,
                              std::function<void(int)> prepare,
                              std::function<void(int)> after_increment) {
  Stage s;
  s.label = std::move(label);
  s.solves = solves;
  s.set_up = std::move(set_up);
  s.prepare = std::move(prepare);
  if (after_increment)
    s.after_increment = [after = std::move(after_increment)](double k) {
      after(static_cast<int>(k));
    };
  stages_.push_back(std::move(s));
}

void StaticStages::run() {
  const int n = static_cast<int>(stages_.size());
  if (!record_) {
    for (int i = 0; i < n; ++i) {
      if (stages_[i].set_up) stages_[i].set_up();
      advance(i, 0);
    }
    return;
  }
  std::vector<Phase> phases;
  for (int i = 0; i < n; ++i) {
    Phase ph(stages_[i].label, 0.0);
    ph.start = [this, i](bool resumed) {
      // Resumed inside stage i: the lasting set-up of the stages before it (supports, moments).
      for (int j = 0; resumed && j < i; ++j) {
        if (stages_[j].set_up) stages_[j].set_up();
        if (stages_[j].prepare) stages_[j].prepare(stages_[j].solves);
      }
      if (stages_[i].set_up) stages_[i].set_up();
    };
    phases.push_back(std::move(ph));
  }
  PhaseSolver solver;
  solver.load = [this](const std::string& bytes) { load(bytes); };
  solver.advance = [this](const Phase&, int i, long long first, double) { advance(i, first); };
  solver.time = [] { return 0.0; };  // static: no simulated time
  run_phase_sequence(phases, solver, ctx_.checkpoints(), ctx_.rng(), *record_);
  record_->stats.steps = increments_;
}

void StaticStages::advance(int i, long long done) {
  const Stage& st = stages_[i];
  done_in_stage_ = done;
  if (st.ramp_steps > 0) {
    // Entered fresh, a new ramp; resumed inside the stage, the ramp load() restored.
    if (done == 0) ramp_ = fem::LoadRamp::start(0.0, st.ramp_steps);
    const auto after = [&](const fem::LoadRamp& r) {
      if (st.after_increment) st.after_increment(r.load_factor);
      increment_done(i);
    };
    try {
      problem_.solve_static(newton_, x_, ramp_, st.label, after);
    } catch (const fem::NewtonFailure& failure) {
      if (!st.fallback) throw;
      // One increment to the ramp's end: its intermediate states are no equilibria of the
      // stage's problem, so no restart file holds them.
      st.fallback(newton_, x_, ramp_, failure);
      if (!ramp_.done())
        throw std::logic_error("StaticStages: the fallback of '" + st.label +
                               "' returned before the ramp's end");
      after(ramp_);
    }
    return;
  }
  for (int k = static_cast<int>(done) + 1; k <= st.solves; ++k) {
    if (st.prepare) st.prepare(k);
    newton_.solve(problem_.static_system(0.0), x_,
                  st.solves > 1 ? st.label + " " + std::to_string(k) : st.label);
    problem_.commit(x_);
    if (st.after_increment) st.after_increment(k);
    increment_done(i);
  }
}

void StaticStages::increment_done(int stage) {
  ++increments_;
  ++done_in_stage_;
  if (!record_) {
    ctx_.checkpoints().stop_point(increments_, 0.0);
    return;
  }
  // After the increment's commit and the scene's action on it: the state the next one reads.
  auto& checkpoints = ctx_.checkpoints();
  if (checkpoints.due(increments_))
    checkpoints.write({stage, done_in_stage_, 0.0}, *record_, ctx_.rng(), save(), increments_, 0.0);
}

std::string StaticStages::save() const {
  std::ostringstream o;
  io::BinaryWriter w(o);
  w.magic(kStaticMagic);
  w(increments_);
  w(x_);
  w(ramp_);
  for (auto* c : contacts_) RollFrictionHistory{*c}.fields(w);
  for (const auto* m : moments_) w(m->committed_rotations());
  CarriedSolverCounts{newton_, earlier_}.fields(w);
  if (!o) throw OutputError("static belt checkpoint: write failed");
  return o.str();
}

void StaticStages::load(const std::string& bytes) {
  std::istringstream i(bytes);
  io::BinaryReader r(i, "restart file: solver state");
  r.expect_magic(kStaticMagic, "a static belt's");
  r(increments_);
  Eigen::VectorXd x;
  r(x);
  if (x.size() != x_.size())
    r.fail("a belt of " + std::to_string(x.size()) + " dofs, the scene's has " +
           std::to_string(x_.size()));
  x_ = x;
  r(ramp_);
  for (auto* c : contacts_) RollFrictionHistory{*c}.fields(r);
  for (auto* m : moments_) {
    const auto theta = r.get<std::vector<double>>();
    if (theta.size() != m->committed_rotations().size())
      r.fail("an end moment's rotations do not fit the scene's belt edge");
    m->restore_committed_rotations(theta);
  }
  // What the file counted minus what this process counted before (nothing, so far: the
  // building solves nothing), the counts of the earlier parts.
  CarriedSolverCounts counts{newton_, {}};
  counts.fields(r);
  earlier_ = counts.earlier;
}

}  // namespace beltlab::fullmodel
