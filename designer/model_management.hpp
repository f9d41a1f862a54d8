#pragma once
// Trust-region model management (Alexandrov, Dennis, Lewis & Torczon, Struct. Optim. 15, 1998):
// optimise on a cheap surrogate within a trust region around the current design, evaluate the
// expensive truth (the full coupled model) at the surrogate's optimum, and judge the step by the
// ratio of the truth's actual improvement to the surrogate's predicted one,
//   rho = [f_truth(x_c) - f_truth(x_s)] / [f_surr(x_c) - f_surr(x_s)]:
// rho >= accept_ratio (and the truth feasible there) accepts x_s as the new centre; rho below
// poor_ratio shrinks the region, rho above good_ratio with the step on the region's edge expands
// it. When the truth falls outside the surrogate's 95 % interval (widened by the truth's own
// 1.96 standard errors), or is infeasible where the surrogate found it feasible, the truth point
// joins the surrogate's training set and the surrogate is refitted; so is the truth at the centre
// before the loop stops there (the surrogate's interval can be what holds a conservatively
// constrained design in place). The loop stops, converged, when the surrogate predicts no
// improvement from a centre whose truth it has been fitted to. At most max_rounds rounds; every
// round is reported. Generic: nothing here knows the ROM or the full model (the lead wires those
// in).
#include <string>
#include <vector>

#include "core/normal_quantile.hpp"
#include "designer/optimizer.hpp"

namespace beltlab::designer {

/// Per output: mean and 95 % interval.
struct ModelOutputs {
  std::vector<double> mean, lower95, upper95;
};

/// A truth run: per output, its value and standard error (0 for a deterministic model).
struct TruthResult {
  std::vector<double> value, standard_error;
};

/// A truth run as model outputs: its value, and its 95 % bounds from its standard error (the
/// normal quantile 1.96: a window mean over many batches).
ModelOutputs truth_as_outputs(const TruthResult& t);

/// A cheap model with uncertainty that can take truth points and be refitted.
class Surrogate {
 public:
  virtual ~Surrogate() = default;
  virtual std::vector<std::string> output_names() const = 0;
  /// Mean and 95 % bounds of every output at the full design vector x.
  virtual ModelOutputs predict(const std::vector<double>& x) const = 0;
  virtual void add_training_point(const std::vector<double>& x, const TruthResult& truth) = 0;
  virtual void refit() = 0;
};

/// The expensive model (minutes per call).
class TruthModel {
 public:
  virtual ~TruthModel() = default;
  virtual TruthResult evaluate(const std::vector<double>& x) = 0;
};

/// A function of the design and of the model's outputs: the surrogate stage passes the
/// surrogate's outputs, the truth check the truth's (value as mean, value -+ 1.96 s.e. as the
/// bounds), so that a constraint written on upper95 is the conservative one in both.
struct OutputFunction {
  std::string name;
  std::string unit;
  std::function<double(const std::vector<double>& x, const ModelOutputs& y)> value;
  double scale = 1.0;
};

struct ManagedProblem {
  std::vector<DesignVariable> variables;
  OutputFunction objective;
  std::vector<OutputFunction> constraints;  // <= 0
};

struct TrustRegionOptions {
  int max_rounds = 5;
  double initial_radius = 0.25;  // half-width of the region, as a fraction of each range
  double min_radius = 1e-3;
  double max_radius = 1.0;
  double shrink_factor = 0.5;
  double expand_factor = 2.0;
  double accept_ratio = 0.1;
  double poor_ratio = 0.25;
  double good_ratio = 0.75;
  // Converged when the surrogate predicts less improvement than this (in units of the
  // objective's scale) and the truth at the centre lies within the surrogate's interval.
  double improvement_tolerance = 1e-6;
  // false: a truth run joins the training set only when it falls outside the surrogate's interval
  // (or when the loop would stop at it); true: every truth run does.
  bool add_every_truth_point = false;
  OptimizerOptions optimizer;  // for the surrogate stage of every round
  bool IsValid(std::string* why) const;
};

enum class TrustRegionTermination { kConverged, kMaxRounds, kRadiusTooSmall, kInfeasible };
const char* to_string(TrustRegionTermination t);

struct TrustRegionRound {
  int round = 0;
  double radius = 0;  // of this round's region
  std::vector<double> centre, candidate;
  double predicted_centre = 0, predicted_candidate = 0;  // surrogate objective
  double truth_centre = 0, truth_candidate = 0;          // truth objective
  double predicted_improvement = 0, actual_improvement = 0, ratio = 0;
  OptimizerTermination surrogate_optimizer = OptimizerTermination::kFailure;
  bool truth_evaluated = false;
  bool truth_feasible = false;
  bool truth_inside_interval = false;
  std::vector<std::string> outputs_outside;  // outputs whose truth fell outside the interval
  bool refitted = false;
  bool accepted = false;
  std::string note;
};

struct TrustRegionSummary {
  TrustRegionTermination termination = TrustRegionTermination::kMaxRounds;
  std::vector<TrustRegionRound> rounds;
  std::vector<double> x;  // the last accepted centre (truth-feasible when feasible is true)
  TruthResult truth;      // the truth there
  double objective = 0;   // the truth objective there
  bool feasible = false;
  int truth_evaluations = 0;
  int refits = 0;
  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Runs the loop from the variables' start values (centres of their bounds where unset): the truth
/// is evaluated at the start first. Throws InputError for invalid options or problem.
TrustRegionSummary manage_model(const ManagedProblem& problem, Surrogate& surrogate,
                                TruthModel& truth, const TrustRegionOptions& options);

}  // namespace beltlab::designer
