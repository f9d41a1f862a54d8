#pragma once
// The reduced belt-bulk model (docs/rom.md): for each output of modelled_outputs(),
//   value(x) = baseline(x) exp(h(u)^T beta + f(u)),  f ~ GP(0, sigma_f^2 r(u, u'; l)),
// with u the design variables on the unit cube (log where the plan says so), h = (1, u) the
// fitted power-law correction of the baseline (a linear mean in log space, estimated by GLS),
// f a Gaussian process on what the correction leaves (Matern 5/2, anisotropic, REML), and each
// training run's own standard error as its known noise (log space: se / value). A prediction
// gives the value and its 95 % interval, baseline(x) exp(m +- 1.96 s), s the standard deviation
// of a new run's log value without its own window noise (latent plus nugget).
//
// Fitted only on runs whose balances held; judged by k-fold cross-validation on the training
// runs and on the held-out runs the fit never saw (validation.hpp), against the baseline's own
// error on the same runs.
#include <H5Cpp.h>

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "conveyor/conveyor_design.hpp"
#include "output_baselines.hpp"
#include "rom/fidelity_correction.hpp"
#include "rom/gaussian_process.hpp"
#include "rom/training_runs.hpp"
#include "rom/validation.hpp"

namespace beltlab::rom {

inline constexpr const char* kReducedModelFormat = "beltlab-rom-1";

struct ReducedModelOptions {
  GaussianProcessOptions gp;        // its mean basis is the linear correction (kLinear)
  int folds = 5;                    // k of the cross-validation
  std::uint64_t seed = 0;           // folds and optimiser starts
  bool include_unbalanced = false;  // fit runs whose balances missed their tolerance too
  /// Fit on the first this many training runs (by index) and every adaptive run; 0: every
  /// training run. The learning curves compare designs of equal size so.
  int training_runs_limit = 0;
  /// Fit on the first this many adaptive runs (by index); -1: every one.
  int adaptive_runs_limit = -1;
  /// Cross-validate and score on the held-out runs (off: the GPs only, for adaptive steps).
  bool validate = true;
  ReducedModelOptions();
  bool IsValid(std::string* why) const;
};

/// How an output's model did on runs it never saw.
struct OutputValidation {
  int training_runs = 0, heldout_runs = 0;
  // Relative errors of the value, |predicted - observed| / observed.
  double cv_rms_relative_error = 0, cv_max_relative_error = 0;
  double heldout_rms_relative_error = 0, heldout_max_relative_error = 0;
  double baseline_heldout_rms_relative_error = 0;  // the baseline alone, same held-out runs
  double baseline_cv_rms_relative_error = 0;       // the baseline alone, the training runs
  // Coverage of the 95 % interval (of the observed value: its own noise included) over the
  // k-fold predictions of every training run, with the Wilson interval, and on the held-out set.
  int coverage_n = 0;
  double coverage_95 = 0, coverage_95_low = 0, coverage_95_high = 0;
  double heldout_coverage_95 = 0;
  double rms_standardised_residual = 0;  // k-fold, of the GP's own intervals; about 1 if right
  /// The factor on the GP's standard deviation of log(value) in every prediction: the k-fold
  /// RMS standardised residual where it exceeds 1 (the leave-out estimate of the process
  /// variance, Bachoc 2013), else 1. The GP's marginal-likelihood variances over a few dozen
  /// runs in 7 dimensions came out too small (k-fold coverage of 0.4-0.75 at a nominal 0.95).
  /// coverage_95 is that of the scaled intervals (its scale fitted on the same residuals);
  /// heldout_coverage_95, on runs the fit never saw, is the honest one.
  double interval_scale = 1;
  double coverage_95_unscaled = 0;  // k-fold coverage of the GP's own intervals
  std::string fit_report;           // the full fit's summary
  /// Each held-out run's prediction against what the full model gave, in the order of the
  /// training file (the fit's report; not stored in the model file).
  struct HeldoutRun {
    long long index = 0;  // TrainingRun::index
    double observed = 0, predicted = 0, lower_95 = 0, upper_95 = 0;
  };
  std::vector<HeldoutRun> heldout;
};

struct OutputModel {
  ModelledOutput output;
  GaussianProcess gp;
  OutputValidation validation;
};

struct OutputPrediction {
  double value = 0, lower_95 = 0, upper_95 = 0;
  double baseline = 0;
  double log_sd = 0;  // standard deviation of log(value)
};

class ReducedModel {
 public:
  /// Fits every output whose training runs allow it (enough balanced runs with a positive value)
  /// and validates it. InputError for a training file without enough runs.
  static ReducedModel fit(const TrainingRuns& runs, const ReducedModelOptions& options);

  const std::vector<std::string>& variables() const { return variables_; }
  const std::vector<std::string>& variable_units() const { return units_; }
  const std::vector<OutputModel>& outputs() const { return outputs_; }
  const std::string& plan_name() const { return plan_name_; }
  const std::string& plan_fingerprint() const { return plan_fingerprint_; }
  /// The training plan's text (read_training_plan_text makes the plan of it again).
  const std::string& plan_text() const { return plan_text_; }
  /// The base design's values of the variables (the training plan's template).
  std::vector<double> base_point() const;
  /// The design the training plan varied (its template's), with x's variables set.
  conveyor::ConveyorDesign design_at(const std::vector<double>& x) const;
  /// x outside the training ranges: one message per variable, naming it and the range.
  std::vector<std::string> outside_training_range(const std::vector<double>& x) const;
  double range_min(size_t i) const { return min_[i]; }
  bool log_scale(size_t i) const { return log_[i] != 0; }
  double range_max(size_t i) const { return max_[i]; }

  /// Every output at design point x (the variables' units), in outputs() order.
  std::vector<OutputPrediction> predict(const std::vector<double>& x) const;
  /// Every output of a whole design: its values of the variables give the correction, the design
  /// itself the baselines. Where the design differs from the training's base design in a
  /// property that is not a variable (a catalogue belt's mass per area, say), the baselines carry
  /// that difference and the correction is assumed to hold (an extrapolation: say so).
  std::vector<OutputPrediction> predict_design(const conveyor::ConveyorDesign& design) const;
  /// The design's values of the variables.
  std::vector<double> point_of(const conveyor::ConveyorDesign& design) const;
  /// Many points (rows of x, the variables' units): values and interval bounds, M x outputs.
  struct Batch {
    Eigen::MatrixXd value, lower_95, upper_95;
  };
  Batch predict_batch(const Eigen::Ref<const Eigen::MatrixXd>& x) const;
  /// The same into *out, whose storage is reused when it has the size already (a caller that
  /// predicts many batches of one size allocates nothing after the first).
  void predict_batch(const Eigen::Ref<const Eigen::MatrixXd>& x, Batch* out) const;
  /// The output's index (InputError naming the outputs there are).
  size_t output_index(const std::string& name) const;

  /// A design point's unit-cube coordinates (log where the plan samples in log).
  Eigen::VectorXd unit_point(const std::vector<double>& x) const;
  /// A model over the variables, ranges and base design of `runs` with no outputs yet: the frame
  /// that unit_point and design_at need (rom_reports.cpp fits co-kriging models in it).
  static ReducedModel frame_of(const TrainingRuns& runs);

  /// The correction to a higher fidelity (fidelity_correction.hpp), empty when the model
  /// predicts at its training's fidelity.
  const FidelityCorrection& fidelity_correction() const { return fidelity_; }
  /// From now on every prediction is at the correction's level. InputError for a correction of
  /// another number of outputs.
  void set_fidelity_correction(FidelityCorrection correction);
  /// The level the predictions are at, for reports: "the training plan's (NAME)" or "plan
  /// HIGH's (corrected from NAME)".
  std::string fidelity_description() const;

  void write(const std::filesystem::path& file) const;
  /// InputError naming the file for a file that is not a beltlab-rom-1 model, or a damaged one.
  static ReducedModel read(const std::filesystem::path& file);

 private:
  std::string plan_name_, plan_fingerprint_, plan_text_;
  std::vector<std::string> variables_, units_;
  std::vector<double> min_, max_;
  std::vector<int> log_;
  // The base design (TrainingRuns::design_keys and values): the design a point varies.
  std::vector<std::string> design_keys_;
  std::vector<double> design_values_;
  // Resolved once from the keys and ranges above (resolve_design): the base design and the
  // member each variable sets, so that a prediction looks up no key by name.
  void resolve_design();
  // Variable i's unit-cube coordinate (InputError naming it if not finite, or not > 0 in log).
  double unit_coordinate(size_t i, double x) const;
  conveyor::ConveyorDesign base_design_;
  // The variables' design keys (each reaches the member it sets), and whether the base design
  // is valid with every key (then a batch design, the base with its variables set, needs only
  // their ranges checked again).
  std::vector<const conveyor::DesignKey*> variable_keys_;
  bool base_design_valid_ = false;
  // log(min) and log(max) - log(min) of the variables sampled in log (unit_coordinate).
  std::vector<double> log_min_, log_span_;
  std::vector<OutputModel> outputs_;
  FidelityCorrection fidelity_;
};

}  // namespace beltlab::rom
