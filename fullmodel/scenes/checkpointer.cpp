#include "checkpointer.hpp"

#include <cstdio>
#include <sstream>

#include "core/error.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

Checkpointer::Checkpointer(const RunOptions& options)
    : every_(options.checkpoint_every),
      file_(options.checkpoint_file),
      notes_(options.checkpoint_notes),
      resume_(options.resume) {}

void Checkpointer::add_binding(const std::string& name, std::function<std::string()> save,
                               const std::function<bool(const std::string&)>& load) {
  for (const auto& b : bindings_)
    if (b.name == name) throw std::logic_error("checkpoint variable '" + name + "' bound twice");
  if (resume_) {
    const auto it = resume_->variables.find(name);
    if (it == resume_->variables.end() || !load(it->second))
      throw InputError("restart file: variable '" + name + "' of scene '" + resume_->scene_name +
                       "' is missing or of the wrong size (written by another beltlab version?)");
  }
  bindings_.push_back({name, std::move(save)});
}

void Checkpointer::bind(const std::string& name, Eigen::VectorXd& v) {
  add_binding(
      name,
      [&v] {
        return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
      },
      [&v](const std::string& b) {
        if (b.size() % sizeof(double) != 0) return false;
        v.resize(static_cast<Eigen::Index>(b.size() / sizeof(double)));
        if (!b.empty()) std::memcpy(v.data(), b.data(), b.size());
        return true;
      });
}

void Checkpointer::write(const io::PhaseCursor& cursor, const io::RunRecord& record,
                         const std::mt19937_64& rng, std::string solver_state, long long step_count,
                         double time_s) {
  const bool stopping = stop_requested();
  if (every_ <= 0) {
    // Due only for the stop: nothing to write.
    if (stopping)
      throw RunStopped(stop_message(step_count, time_s) +
                           "; the run has no restart file (no --checkpoint): nothing is written, "
                           "run it again to redo it",
                       false);
    return;
  }
  io::RestartFile r;
  r.scene_name = record.scene;
  if (record.config) {
    r.scene_source = record.config->source();
    r.scene_toml = record.config->to_toml();
  }
  r.seed = record.stats.seed;
  r.threads = record.stats.threads;
  r.checkpoint_every = every_;
  r.checkpoint_file = file_;
  r.notes = notes_;
  r.cursor = cursor;
  r.step_count = step_count;
  r.time_s = time_s;
  r.wall_time_s =
      earlier_wall_time_s() +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  std::ostringstream os;
  os << rng;
  r.rng_state = os.str();
  for (const auto& b : bindings_) r.variables[b.name] = b.save();
  r.record.scene = record.scene;
  r.record.results = record.results;
  r.record.result_units = record.result_units;
  r.record.warnings = record.warnings;
  r.record.series = record.series;
  r.solver_state = std::move(solver_state);
  std::string failure;
  try {
    io::write_restart_file(r, file_);
  } catch (const OutputError& e) {
    failure = e.what();
  }
  if (failure.empty()) {
    written_step_ = step_count;
  } else {
    // A long run is worth more than one restart file: the last good one stays, and the next
    // due step tries again.
    std::fprintf(stderr, "beltlab: warning: restart file not written at solver step %lld: %s; %s\n",
                 step_count, failure.c_str(), earlier_file_note().c_str());
  }
  if (!stopping) return;
  if (failure.empty())
    throw RunStopped(stop_message(step_count, time_s) + ": restart file '" + file_ +
                         "' written; continue the run with: beltlab run --resume " + file_,
                     true);
  throw RunStopped(stop_message(step_count, time_s) + ": its restart file could not be written (" +
                       failure + "); " + earlier_file_note(),
                   has_earlier_file());
}

void Checkpointer::stop_point(long long step_count, double time_s) const {
  if (!stop_requested()) return;
  std::string m = stop_message(step_count, time_s) +
                  ", before the steps that write restart files: nothing is written";
  if (every_ > 0) m += "; " + earlier_file_note();
  throw RunStopped(m, every_ > 0 && has_earlier_file());
}

std::string Checkpointer::stop_message(long long step_count, double time_s) const {
  std::ostringstream m;
  m << "stopped by " << stop_signal_name() << " at solver step " << step_count << " (t = " << time_s
    << " s)";
  return m.str();
}

bool Checkpointer::has_earlier_file() const {
  return written_step_ >= 0 || resume_ != nullptr;
}

std::string Checkpointer::earlier_file_note() const {
  if (written_step_ >= 0)
    return "'" + file_ + "' still holds solver step " + std::to_string(written_step_) +
           " (continue from there with: beltlab run --resume " + file_ + ")";
  if (resume_)
    return "the restart file this run was resumed from (solver step " +
           std::to_string(resume_->step_count) + ") is unchanged: resume it again";
  return "no restart file of this run exists yet";
}

void Checkpointer::restore(io::RunRecord& record, std::mt19937_64& rng) const {
  record.results = resume_->record.results;
  record.result_units = resume_->record.result_units;
  record.warnings = resume_->record.warnings;
  for (const auto& saved : resume_->record.series) {
    io::TimeSeries* target = nullptr;
    for (auto& s : record.series)
      if (s.name() == saved.name() && s.columns() == saved.columns()) target = &s;
    if (!target)
      throw InputError("restart file: time series '" + saved.name() + "' unknown to scene '" +
                       record.scene + "' (written by another beltlab version?)");
    target->assign(saved.data());
  }
  std::istringstream is(resume_->rng_state);
  is >> rng;
  if (!is) throw InputError("restart file: unreadable random-generator state");
}

void run_phase_sequence(const std::vector<Phase>& phases, const PhaseSolver& solver,
                        Checkpointer& checkpoints, std::mt19937_64& rng, io::RunRecord& record) {
  io::PhaseCursor from;
  if (checkpoints.resuming()) {
    from = checkpoints.resume_cursor();
    if (from.phase < 0 || from.phase >= static_cast<int>(phases.size()))
      throw InputError("restart file: phase " + std::to_string(from.phase) + " but scene '" +
                       record.scene + "' has " + std::to_string(phases.size()) + " phases");
    solver.load(checkpoints.resume_solver_state());
    checkpoints.restore(record, rng);
  }
  for (int i = from.phase; i < static_cast<int>(phases.size()); ++i) {
    const Phase& ph = phases[i];
    const bool resumed = checkpoints.resuming() && i == from.phase;
    const double start = resumed ? from.phase_start_time_s : solver.time();
    if (ph.start) ph.start(resumed);
    solver.advance(ph, i, resumed ? from.step : 0, start);
    if (ph.end) ph.end(solver.time() - start);
  }
}

}  // namespace beltlab::fullmodel
