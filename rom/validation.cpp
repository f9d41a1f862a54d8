#include "validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/error.hpp"
#include "core/normal_quantile.hpp"

namespace beltlab::rom {

namespace {

// A uniform integer in [0, bound) by rejection: the same on every platform (std's
// distributions are not specified bit for bit).
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t v;
  do v = rng();
  while (v >= limit);
  return v % bound;
}

OutOfSamplePredictions predictions_at(const GaussianProcess& gp, const TrainingData& test) {
  const BatchPrediction p = gp.state().mean_basis == MeanBasis::kExplicit
                                ? gp.predict_batch(test.x, test.h)
                                : gp.predict_batch(test.x);
  OutOfSamplePredictions out;
  out.mean = p.mean;
  out.latent_variance = p.latent_variance;
  out.predictive_variance = p.observation_variance + training_noise(test);
  return out;
}

}  // namespace

std::pair<double, double> wilson_interval(int k, int n, double z) {
  if (n <= 0 || k < 0 || k > n)
    throw InputError("wilson interval: " + std::to_string(k) + " of " + std::to_string(n) +
                     "; need 0 <= k <= n, n > 0");
  const double nn = n, p = k / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::pair<double, double> relative_errors(const std::vector<double>& predicted,
                                          const std::vector<double>& observed) {
  double s = 0, mx = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    const double e = std::abs(predicted[i] - observed[i]) / observed[i];
    s += e * e;
    mx = std::max(mx, e);
  }
  return {observed.empty() ? 0.0 : std::sqrt(s / observed.size()), mx};
}

ValidationMetrics validation_metrics(const Eigen::VectorXd& observed, const Eigen::VectorXd& mean,
                                     const Eigen::VectorXd& variance) {
  const Eigen::Index n = observed.size();
  if (n == 0 || mean.size() != n || variance.size() != n)
    throw InputError("validation metrics: " + std::to_string(n) + " observations, " +
                     std::to_string(mean.size()) + " means, " + std::to_string(variance.size()) +
                     " variances; equal and nonzero counts required");
  if (!(variance.array() > 0).all() || !variance.allFinite())
    throw InputError("validation metrics: a predictive variance is <= 0 or not finite");
  ValidationMetrics m;
  m.points = static_cast<int>(n);
  const Eigen::ArrayXd error = mean - observed;
  const Eigen::ArrayXd z = -error / variance.array().sqrt();
  m.rms_error = std::sqrt(error.square().mean());
  m.max_abs_error = error.abs().maxCoeff();
  if ((observed.array() != 0).all()) {
    const Eigen::ArrayXd rel = error.abs() / observed.array().abs();
    m.rms_relative_error = std::sqrt(rel.square().mean());
    m.max_relative_error = rel.maxCoeff();
  }
  m.inside_95 = static_cast<int>((z.abs() <= kZ95).count());
  m.coverage_95 = m.inside_95 / static_cast<double>(n);
  std::tie(m.coverage_95_low, m.coverage_95_high) = wilson_interval(m.inside_95, m.points);
  m.mean_standardised_residual = z.mean();
  m.rms_standardised_residual = std::sqrt(z.square().mean());
  return m;
}

bool CrossValidationOptions::IsValid(std::string* why) const {
  if (folds < 2) {
    if (why) *why = "cross-validation: folds = " + std::to_string(folds) + "; allowed: >= 2";
    return false;
  }
  return gp.IsValid(why);
}

CrossValidationResult cross_validate(const TrainingData& data,
                                     const CrossValidationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  check_training_data(data, options.gp.mean_basis, "cross-validation data");
  const int n = static_cast<int>(data.x.rows());
  if (options.folds > n)
    throw InputError("cross-validation: folds = " + std::to_string(options.folds) + " for " +
                     std::to_string(n) + " runs; allowed: 2.." + std::to_string(n));
  // Fisher-Yates shuffle, then fold i % k: folds differ in size by one at most.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(options.seed);
  for (int i = n - 1; i > 0; --i)
    std::swap(order[i], order[uniform_below(rng, static_cast<std::uint64_t>(i) + 1)]);
  CrossValidationResult out;
  out.fold.assign(n, 0);
  for (int i = 0; i < n; ++i) out.fold[order[i]] = i % options.folds;
  out.predictions.mean.resize(n);
  out.predictions.latent_variance.resize(n);
  out.predictions.predictive_variance.resize(n);
  for (int f = 0; f < options.folds; ++f) {
    std::vector<int> train, test;
    for (int i = 0; i < n; ++i) (out.fold[i] == f ? test : train).push_back(i);
    FitSummary summary;
    const GaussianProcess gp = GaussianProcess::fit(select_rows(data, train), options.gp, &summary);
    out.fits.push_back(std::move(summary));
    const OutOfSamplePredictions p = predictions_at(gp, select_rows(data, test));
    for (size_t j = 0; j < test.size(); ++j) {
      out.predictions.mean[test[j]] = p.mean[j];
      out.predictions.latent_variance[test[j]] = p.latent_variance[j];
      out.predictions.predictive_variance[test[j]] = p.predictive_variance[j];
    }
  }
  out.predictions.metrics =
      validation_metrics(data.y, out.predictions.mean, out.predictions.predictive_variance);
  return out;
}

OutOfSamplePredictions validate_held_out(const GaussianProcess& gp, const TrainingData& test) {
  if (test.x.rows() == 0) throw InputError("held-out validation: no runs");
  if (test.y.size() != test.x.rows() ||
      (test.noise_variance.size() != 0 && test.noise_variance.size() != test.x.rows()))
    throw InputError("held-out validation: " + std::to_string(test.x.rows()) + " runs, " +
                     std::to_string(test.y.size()) + " outputs, " +
                     std::to_string(test.noise_variance.size()) + " noise variances");
  if (!test.y.allFinite()) throw InputError("held-out validation: y is not finite");
  OutOfSamplePredictions out = predictions_at(gp, test);
  out.metrics = validation_metrics(test.y, out.mean, out.predictive_variance);
  return out;
}

}  // namespace beltlab::rom
