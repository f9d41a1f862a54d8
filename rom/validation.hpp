#pragma once
// Judging a GP only on runs it never saw: k-fold cross-validation and a held-out set, with the
// error, the coverage of the 95 % predictive interval (and the binomial uncertainty of that
// coverage) and the standardised residuals.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rom/gaussian_process.hpp"
#include "rom/training_data.hpp"

namespace beltlab::rom {

struct ValidationMetrics {
  int points = 0;
  double rms_error = 0;      // sqrt(mean (mean - y)^2), the output's unit
  double max_abs_error = 0;  // max |mean - y|
  /// |mean - y| / |y| (RMS and max); only where every observed y is nonzero.
  std::optional<double> rms_relative_error, max_relative_error;
  /// Runs with |y - mean| <= 1.96 sd, sd the predictive one of the observed value.
  int inside_95 = 0;
  double coverage_95 = 0;  // inside_95 / points
  /// The Wilson score interval of that coverage at 95 % confidence (Wilson 1927): where it does
  /// not contain 0.95 the intervals are too narrow or too wide beyond sampling chance.
  double coverage_95_low = 0, coverage_95_high = 0;
  double mean_standardised_residual = 0;  // mean (y - mean) / sd, about 0 if unbiased
  double rms_standardised_residual = 0;   // about 1 if the variances are right
};

/// The metrics of predictions (mean, variance of the observed value) against observations.
/// InputError for mismatched sizes, no points or a variance <= 0.
ValidationMetrics validation_metrics(const Eigen::VectorXd& observed, const Eigen::VectorXd& mean,
                                     const Eigen::VectorXd& variance);

/// Relative errors |p - o| / o of predictions p against observations o (o > 0): RMS and max
/// (0 and 0 for none).
std::pair<double, double> relative_errors(const std::vector<double>& predicted,
                                          const std::vector<double>& observed);

/// The Wilson score interval for k successes in n trials at the normal quantile z.
std::pair<double, double> wilson_interval(int k, int n, double z = 1.959963984540054);

struct CrossValidationOptions {
  int folds = 5;           // 2..N (N: leave-one-out)
  std::uint64_t seed = 0;  // assigns the runs to folds (balanced, random, the same for a seed)
  /// Each fold's GP is fitted anew with these options: its hyperparameters are refitted on the
  /// fold's training runs, so the out-of-fold errors include the hyperparameters' own
  /// uncertainty (reusing the full data's hyperparameters would let every held-out run inform
  /// its own prediction).
  GaussianProcessOptions gp;
  bool IsValid(std::string* why) const;
};

/// Predictions at runs a GP did not see. predictive_variance is that of the observed value:
/// latent + nugget + the run's own known noise variance.
struct OutOfSamplePredictions {
  Eigen::VectorXd mean, latent_variance, predictive_variance;
  ValidationMetrics metrics;
};

struct CrossValidationResult {
  OutOfSamplePredictions predictions;  // every run, predicted by the GP of its fold
  std::vector<int> fold;               // each run's fold
  std::vector<FitSummary> fits;        // each fold's fit
};

/// k-fold cross-validation of a GP fitted with options.gp.
CrossValidationResult cross_validate(const TrainingData& data,
                                     const CrossValidationOptions& options);

/// A fitted GP on held-out runs (x, y, noise variances, and h for an explicit basis).
OutOfSamplePredictions validate_held_out(const GaussianProcess& gp, const TrainingData& test);

}  // namespace beltlab::rom
