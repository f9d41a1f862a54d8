#pragma once
// The designer's optimum checked by the full coupled model (model management):
//  - verification: the optimum found on the model is run once in the full model; every output is
//    compared with the model's 95 % interval there (widened by 1.96 standard errors of the run's
//    own window noise, as model_management.hpp does), and the constraints are judged on the run;
//  - trust region, when the run falls outside the model's interval: with a reduced model and its
//    training file, for a design of the training plan, the run joins the training set (kind
//    "adaptive", beltlab-training-1) and the ROM is refitted (rom::ReducedModel::fit); otherwise
//    (a catalogue belt other than the training's, or no training file) the model is corrected by
//    the runs' ratios (bias_corrected_surrogate.hpp). Either way the optimisation is repeated
//    within a trust region around the last accepted design (model_management.hpp), at most a few
//    rounds, each reported.
// The full model is reached through evaluation::DesignEvaluator (a trough scene template with its
// fidelity); a synthetic truth can stand in for it (the tests').
#include <toml++/toml.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "designer/conveyor_model.hpp"
#include "designer/design_problem.hpp"
#include "designer/model_management.hpp"
#include "evaluation/evaluator.hpp"
#include "rom/reduced_model.hpp"
#include "rom/training_runs.hpp"

namespace beltlab::designer {

/// The full model at a design of the problem: one trough run per evaluation, every training
/// output kept (so that a run can join a training file whole).
class FullModelTruth final : public TruthModel {
 public:
  /// scene: a trough scene table (the template with its fidelity); source names it in messages.
  /// failure_state_dir: where a run that stops unstable saves its state, as
  /// full_model_run<k>_dem_state.csv / _fem_state.csv (empty: where the scene's keys say).
  FullModelTruth(const DesignProblem& problem, toml::table scene, std::string source, int threads,
                 unsigned long long seed, std::filesystem::path failure_state_dir = {});
  /// A design run before is not run again: its result is returned.
  TruthResult evaluate(const std::vector<double>& x) override;

  struct Run {
    std::vector<double> x;
    evaluation::Evaluation evaluation;
  };
  const std::vector<Run>& runs() const { return runs_; }
  /// The run at x, or null.
  const Run* find(const std::vector<double>& x) const;
  /// The outputs whose run gave no standard error (taken as 0 in the interval test).
  const std::vector<std::string>& missing_std_errors() const { return missing_; }

 private:
  // The designer's outputs of a run (missing standard errors noted).
  TruthResult truth_of(const Run& run);
  const DesignProblem& problem_;
  toml::table scene_;
  std::string source_;
  int threads_;
  unsigned long long seed_;
  std::filesystem::path failure_state_dir_;
  std::vector<Run> runs_;
  std::vector<std::string> missing_;
};

/// The reduced model as the surrogate of the model management: a truth point joins its training
/// runs (written to `file` after each, unless empty) and the ROM is refitted on them.
class RomSurrogate final : public Surrogate {
 public:
  /// full_run(x): the truth's whole run at x as a training run (every output of the training
  /// file), or nullopt, in which case the run holds the designer's outputs only.
  RomSurrogate(const DesignProblem& problem, ReducedConveyorModel& model, rom::TrainingRuns runs,
               std::filesystem::path file, rom::ReducedModelOptions fit_options,
               std::function<std::optional<rom::TrainingRun>(const std::vector<double>&)> full_run);
  std::vector<std::string> output_names() const override { return conveyor_output_names(); }
  ModelOutputs predict(const std::vector<double>& x) const override;
  /// InputError when the design is not a design of the training plan (a catalogue belt other
  /// than the base belt): such a run cannot join the training set.
  void add_training_point(const std::vector<double>& x, const TruthResult& truth) override;
  void refit() override;
  const rom::TrainingRuns& runs() const { return runs_; }
  int added() const { return added_; }

 private:
  const DesignProblem& problem_;
  ReducedConveyorModel& model_;
  rom::TrainingRuns runs_;
  std::filesystem::path file_;
  rom::ReducedModelOptions fit_options_;
  std::function<std::optional<rom::TrainingRun>(const std::vector<double>&)> full_run_;
  int added_ = 0;
};

/// One output at the checked design: the model's prediction and the full model's value.
struct OutputCheck {
  std::string name, unit;
  double predicted = 0, lower95 = 0, upper95 = 0;
  double full_model = 0, std_error = 0;
  bool inside = false;  // within [lower95, upper95] widened by 1.96 std_error
};

struct FullModelCheck {
  std::string mode;       // "verification", "trust region" or "trust region (bias-corrected model)"
  std::vector<double> x;  // the checked (final) design's variables
  DesignPoint model_point;  // the final design under the model (refitted, in the trust region)
  DesignPoint truth_point;  // under the full model's values (bounds value -+ 1.96 s.e.)
  std::vector<OutputCheck> outputs;
  bool inside_interval = false;  // every output
  bool truth_feasible = false;   // every constraint on the full model's values
  std::vector<std::string> violated_on_truth;
  // The trust region's rounds (empty in a verification) and its summary line.
  std::vector<TrustRegionRound> rounds;
  std::string trust_region_report;
  int truth_runs = 0, refits = 0, runs_added = 0;
  // The bias-corrected trust region's factors beta per output (conveyor_output_names() order)
  // and the standard errors of log beta; empty otherwise.
  std::vector<double> bias_factors, bias_log_std_errors;
  std::vector<std::string> notes;
};

/// Runs the truth once at x and compares it with the model.
FullModelCheck verify_design(const DesignProblem& problem, const ConveyorModel& model,
                             const std::vector<double>& x, TruthModel& truth);

/// The trust-region loop from x (the model's optimum): truth runs, training points, refits; the
/// checked design's outputs are the surrogate's after its last refit.
FullModelCheck manage_design(const DesignProblem& problem, Surrogate& surrogate,
                             const std::vector<double>& x, TruthModel& truth,
                             const TrustRegionOptions& options);

/// The outputs of the checked design, from the model's prediction y and the truth t.
std::vector<OutputCheck> compare_outputs(const ModelOutputs& y, const TruthResult& t);

}  // namespace beltlab::designer
