#pragma once
// A model corrected by the full model's runs, for the trust region of a design whose full-model
// runs cannot join the reduced model's training set (a catalogue belt other than the training's
// base belt, or no training file at hand): the zeroth-order multiplicative correction of model
// management (Alexandrov, Dennis, Lewis & Torczon, Struct. Optim. 15, 1998; Eldred, Giunta &
// Collis, AIAA 2004-4457, "beta correction"), per output i
//   y_i^c(x) = beta_i y_i(x),   log beta_i = mean_k log(t_ik / y_i(x_k))
// over the truth runs k so far. With one run the corrected model equals the truth there; with
// several, beta is their geometric mean and its spread says how much the model's bias varies
// over the region. The 95 % interval is the model's own (in log: its half-widths above and below
// the mean), widened in quadrature by 1.96 standard errors of log beta: the runs' own window
// noise (se_ik / t_ik, over n) and, from two runs on, the scatter of the log ratios (over n).
// The model itself is not changed.
#include <string>
#include <vector>

#include "designer/conveyor_model.hpp"
#include "designer/design_problem.hpp"
#include "designer/model_management.hpp"

namespace beltlab::designer {

class BiasCorrectedSurrogate final : public Surrogate {
 public:
  BiasCorrectedSurrogate(const DesignProblem& problem, const ConveyorModel& model);
  std::vector<std::string> output_names() const override { return conveyor_output_names(); }
  ModelOutputs predict(const std::vector<double>& x) const override;
  /// InstabilityError when the model or the run gives an output that is not positive (the
  /// correction is a ratio; every designer output is a positive load, sag or resistance).
  void add_training_point(const std::vector<double>& x, const TruthResult& truth) override;
  void refit() override;

  /// beta_i per output (1 before the first refit) and the standard error of log beta_i.
  const std::vector<double>& factors() const { return factor_; }
  const std::vector<double>& log_factor_std_errors() const { return log_se_; }
  int runs() const { return static_cast<int>(log_ratio_.size()); }

 private:
  const DesignProblem& problem_;
  const ConveyorModel& model_;
  // Per truth run: log(t_i / y_i) and (se_i / t_i)^2 for each output.
  std::vector<std::vector<double>> log_ratio_, relative_variance_;
  std::vector<double> factor_, log_se_;
};

}  // namespace beltlab::designer
