#pragma once
// The forming of a belt by static load stepping (belt_span, trough_empty, pipe_empty, and the
// forming steps of the coupled trough and pipe) as a sequence of stages of converged load
// increments: load ramps (BeltProblem::solve_static) and stages of single Newton solves (the
// pipe's release of its closing moments). In the static scenes the increments are the run's
// solver steps (docs/restart.md, "The static scenes"): a restart file every checkpoint_every
// increments, counted over the whole run, and a resumed run continues at the file's stage and
// increment from the belt state, the ramp (load factor, increment size), the contributions'
// history and the solver counts the file holds.
#include <functional>
#include <string>
#include <vector>

#include "fem_scene_support.hpp"
#include "fullmodel/fem/end_moment.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

class StaticStages {
 public:
  /// record: the run's, for restart files; null: none (the forming inside a coupled scene, whose
  /// solver steps are its coupled steps and which repeats the forming when it resumes).
  /// References must outlive it.
  StaticStages(fem::BeltProblem& problem, fem::NewtonSolver& newton, Eigen::VectorXd& x,
               RunContext& context, io::RunRecord* record);

  /// History a restart file holds besides x: the rolls' friction, an end moment's rotations.
  void keep_history(fem::RollContact& contact) { contacts_.push_back(&contact); }
  void keep_history(fem::EndMoment& moment) { moments_.push_back(&moment); }

  // Stages run in the order added. set_up puts the stage's loads and supports on the problem as
  // assignments (not increments): a resumed run also sets up the stages it skips, in order, so
  // that the problem is as the unbroken run left it.
  /// What finishes a ramp that load stepping gave up on (the NewtonFailure it threw): from the
  /// ramp's last converged state (x, its load factor) to load factor 1, or it throws.
  using RampFallback = std::function<void(fem::NewtonSolver& newton, Eigen::VectorXd& x,
                                          fem::LoadRamp& ramp, const fem::NewtonFailure& failure)>;
  /// A ramp of the dead load from 0 to 1 in `steps` increments; after_increment(load factor).
  /// A fallback, if given, is taken only where the ramp fails; its end counts as one increment.
  void add_ramp(std::string label, int steps, std::function<void()> set_up,
                std::function<void(double load_factor)> after_increment = nullptr,
                RampFallback fallback = nullptr);
  /// `solves` Newton solves at load factor 0, the k-th (k = 1 .. solves) after prepare(k) (a
  /// moment released in steps); after_increment(k). Resuming past the stage calls prepare(solves).
  void add_solves(std::string label, int solves, std::function<void()> set_up,
                  std::function<void(int k)> prepare,
                  std::function<void(int k)> after_increment = nullptr);

  /// Runs the stages; a resumed run (with a record) from the restart file's stage and increment.
  /// With a record, stats.steps is the number of increments.
  void run();
  /// The solver counts of the earlier parts of a resumed run (zero otherwise), for
  /// record_belt_run_end.
  const BeltSolverCounts& earlier_counts() const { return earlier_; }

 private:
  struct Stage {
    std::string label;
    int ramp_steps = 0;  // > 0: a load ramp
    int solves = 0;      // else: this many single solves
    std::function<void()> set_up;
    std::function<void(int)> prepare;
    std::function<void(double)> after_increment;  // load factor (ramps) or k (solves)
    RampFallback fallback;                        // ramps only; may be empty
  };
  void advance(int stage, long long done);
  void increment_done(int stage);
  std::string save() const;
  void load(const std::string& bytes);

  fem::BeltProblem& problem_;
  fem::NewtonSolver& newton_;
  Eigen::VectorXd& x_;
  RunContext& ctx_;
  io::RunRecord* record_;
  std::vector<fem::RollContact*> contacts_;
  std::vector<fem::EndMoment*> moments_;
  std::vector<Stage> stages_;
  fem::LoadRamp ramp_;        // of the current ramp stage
  long long increments_ = 0;  // over the run
  long long done_in_stage_ = 0;
  BeltSolverCounts earlier_;
};

}  // namespace beltlab::fullmodel
