#pragma once
// The checkpoint hook of a run (RunContext::checkpoints(), docs/restart.md). A scene's driver
// asks due() after every step and calls write() when it is; a resumed run reads the cursor, the
// solver state and the record back from it. Scenes bind the variables that carry state from one
// step to the next (a servo's set point, samples collected for an average): their values go into
// every restart file and are put back when the scene binds them in a resumed run.
//
// It is also where a run stops on request (SIGTERM, SIGINT: core/stop_request.hpp): the steps
// after which a restart file can be written are the run's safe points, so a stop request makes
// due() true, write() writes the file (with --checkpoint) and throws RunStopped. Steps where no
// file can be written (the building before the phases) call stop_point().
#include <chrono>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "core/stop_request.hpp"
#include "core/vec3.hpp"
#include "fullmodel/io/binary_io.hpp"
#include "fullmodel/io/restart_file.hpp"
#include "fullmodel/io/run_record.hpp"
#include "phase.hpp"

namespace beltlab::fullmodel {

struct RunOptions;

class Checkpointer {
 public:
  explicit Checkpointer(const RunOptions& options);
  bool writing() const { return every_ > 0; }
  bool resuming() const { return resume_ != nullptr; }

  /// A scalar (or any trivially copyable value) or a vector of them.
  template <class T>
  void bind(const std::string& name, T& variable) {
    static_assert(std::is_trivially_copyable_v<T>, "bind a trivially copyable value or a vector");
    add_binding(
        name,
        [&variable] { return std::string(reinterpret_cast<const char*>(&variable), sizeof(T)); },
        [&variable](const std::string& b) {
          if (b.size() != sizeof(T)) return false;
          std::memcpy(&variable, b.data(), sizeof(T));
          return true;
        });
  }
  /// An Eigen vector (a sum over a window of belt states), as its doubles.
  void bind(const std::string& name, Eigen::VectorXd& variable);
  template <class T>
  void bind(const std::string& name, std::vector<T>& variable) {
    // Vec3 (a fixed-size Eigen vector) is three doubles, copied as such by the DEM checkpoint too.
    static_assert(std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec3>);
    add_binding(
        name,
        [&variable] {
          return std::string(reinterpret_cast<const char*>(variable.data()),
                             variable.size() * sizeof(T));
        },
        [&variable](const std::string& b) {
          if (b.size() % sizeof(T) != 0) return false;
          variable.resize(b.size() / sizeof(T));
          if (!b.empty()) std::memcpy(static_cast<void*>(variable.data()), b.data(), b.size());
          return true;
        });
  }

  /// A state that lists its fields once, `template <class IO> void fields(IO& io)`, called
  /// with an io::BinaryWriter to save and an io::BinaryReader to load (a map, structs holding
  /// Vec3s: what is not one trivially copyable value).
  template <class State>
  void bind_fields(const std::string& name, State& state) {
    add_binding(
        name,
        [&state] {
          std::ostringstream out;
          io::BinaryWriter writer(out);
          state.fields(writer);
          return out.str();
        },
        [&state, name](const std::string& b) {
          std::istringstream in(b);
          io::BinaryReader reader(in, "restart file: variable '" + name + "'");
          state.fields(reader);
          return in.peek() == std::char_traits<char>::eof();  // every byte read
        });
  }

  /// True after the steps at which a restart file is due (every checkpoint_every solver steps),
  /// and after every step once a stop was asked for (stop_requested()).
  bool due(long long step_count) const {
    return (every_ > 0 && step_count % every_ == 0) || stop_requested();
  }
  /// Writes the restart file: the record so far (results, units, warnings, series), the cursor,
  /// the bound variables, the RNG and the solver's checkpoint bytes. A file that cannot be
  /// written (a full disk) is a warning on standard error: the previous file is kept and the run
  /// goes on. After a stop request, throws RunStopped (resumable if a restart file of the run
  /// exists: this one, or the previous one if this one failed) once the file is written.
  void write(const io::PhaseCursor& cursor, const io::RunRecord& record, const std::mt19937_64& rng,
             std::string solver_state, long long step_count, double time_s);
  /// At a step after which no restart file can be written (the building before the phases,
  /// phases that write none): throws RunStopped if a stop was asked for.
  void stop_point(long long step_count, double time_s) const;

  // Resuming: what the restart file says.
  const io::PhaseCursor& resume_cursor() const { return resume_->cursor; }
  const std::string& resume_solver_state() const { return resume_->solver_state; }
  /// Puts the record so far and the RNG state of the restart file into the resumed run. Series
  /// are matched by name: the scene must have added them (same names, columns) before.
  void restore(io::RunRecord& record, std::mt19937_64& rng) const;
  /// Wall time spent by the earlier parts of a resumed run (0 for a fresh run).
  double earlier_wall_time_s() const { return resume_ ? resume_->wall_time_s : 0.0; }

 private:
  void add_binding(const std::string& name, std::function<std::string()> save,
                   const std::function<bool(const std::string&)>& load);
  std::string stop_message(long long step_count, double time_s) const;
  /// A restart file of this run exists (written here, or the one it was resumed from).
  bool has_earlier_file() const;
  /// Where the run can be continued from without a new file, for the messages.
  std::string earlier_file_note() const;
  struct Binding {
    std::string name;
    std::function<std::string()> save;
  };
  long long every_;
  std::string file_;
  std::map<std::string, std::string> notes_;
  std::shared_ptr<const io::RestartFile> resume_;
  std::vector<Binding> bindings_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  long long written_step_ = -1;  // the step of the last restart file this process wrote
};

/// A solver's part in a phase sequence with restart files (DemDriver, CoupledBelt).
struct PhaseSolver {
  /// Resuming: loads the restart file's solver state (before the record and RNG are restored).
  std::function<void(const std::string& solver_state)> load;
  /// Runs the steps of phases[index] from step `first` on, writing restart files when
  /// Checkpointer::due; phase_start_s: the simulated time at which the phase began.
  std::function<void(const Phase& phase, int index, long long first, double phase_start_s)> advance;
  /// The simulated time, s.
  std::function<double()> time;
};
/// Runs the phases in order (docs/restart.md, "How a scene resumes"): in a resumed run first
/// loads the solver state, record and RNG of the restart file, then skips to the phase and step
/// of its cursor, calling that phase's start with resumed = true.
void run_phase_sequence(const std::vector<Phase>& phases, const PhaseSolver& solver,
                        Checkpointer& checkpoints, std::mt19937_64& rng, io::RunRecord& record);

}  // namespace beltlab::fullmodel
