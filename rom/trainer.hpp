#pragma once
// `beltlab train PLAN.toml --out runs.h5`: the training runs of a plan, run through the design
// evaluator (evaluation/), serially or spread over MPI ranks, each appended to the runs file as
// it finishes (training_runs.hpp). A killed training resumes where it stopped: the runs the file
// holds are not run again; a runs file of another plan (or of an edited template) is refused.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "training_plan.hpp"
#include "training_runs.hpp"

namespace beltlab::rom {

struct TrainOptions {
  std::filesystem::path out;
  bool overwrite = false;  // start a new file where one exists (else resume it)
  int threads = 0;         // per run; 0: the plan's
  /// Adaptive runs after the plan's (adaptive_training.hpp); 0: none. The file's adaptive runs
  /// count towards it; the training stops earlier once every output's k-fold error meets its goal.
  int adaptive = 0;
  /// The adaptive runs' starting design: the first this many training runs of the plan (0: all).
  int adaptive_base = 0;
  int adaptive_candidates = 2048;  // scrambled Sobol' candidates per choice
  /// Another training file whose runs are taken where they are this plan's runs: the same
  /// template with the same fidelity, variables and threads, the same design point (to the bit)
  /// and seed. A plan grown or shrunk (more or fewer Sobol' points, whose sequence is the same)
  /// so reuses every run it shares with the file. Empty: none.
  std::filesystem::path reuse;
  /// Run again the runs stored as failed (in the file and in `reuse`), e.g. after a fix of the
  /// full model: a run that stopped unstable is otherwise kept as it is.
  bool retry_failed = false;
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
  bool IsValid(std::string* why) const;
};

struct TrainSummary {
  enum class Termination {
    kAllRunsDone,     // every run of the plan is in the file
    kSomeRunsFailed,  // some stopped unstable: kept in the file, flagged failed
  };
  Termination termination = Termination::kAllRunsDone;
  int planned = 0, reused = 0, ran = 0;
  int reused_from_other = 0;       // of `reused`: taken from TrainOptions::reuse
  int failed = 0, unbalanced = 0;  // of every run in the file
  double run_wall_time_s = 0;      // sum of the runs' own wall times (this invocation's)
  double wall_time_s = 0;          // of the command
  std::string termination_text() const;
};

/// The outputs a training file stores: every result the trough scene declares but the standard
/// errors, which go beside their result.
std::vector<std::string> training_outputs();

/// Runs (or resumes) the plan's training and held-out runs. InputError for a runs file of
/// another plan, or an unreadable one.
TrainSummary train(const TrainingPlan& plan, const TrainOptions& options);

}  // namespace beltlab::rom
