#include "designer/bias_corrected_surrogate.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace beltlab::designer {

BiasCorrectedSurrogate::BiasCorrectedSurrogate(const DesignProblem& problem,
                                               const ConveyorModel& model)
    : problem_(problem),
      model_(model),
      factor_(conveyor_output_names().size(), 1.0),
      log_se_(conveyor_output_names().size(), 0.0) {}

ModelOutputs BiasCorrectedSurrogate::predict(const std::vector<double>& x) const {
  ModelOutputs y = model_.predict(problem_.design_at(x));
  if (log_ratio_.empty()) return y;
  for (std::size_t i = 0; i < y.mean.size(); ++i) {
    const double mean = factor_[i] * y.mean[i];
    const double extra = kZ95 * log_se_[i];
    // The model's half-widths in log, above and below (0 for a model without an interval).
    const double above = y.upper95[i] > 0 && y.mean[i] > 0 ? std::log(y.upper95[i] / y.mean[i]) : 0;
    const double below = y.lower95[i] > 0 && y.mean[i] > 0 ? std::log(y.mean[i] / y.lower95[i]) : 0;
    y.mean[i] = mean;
    y.upper95[i] = mean * std::exp(std::hypot(above, extra));
    y.lower95[i] = mean * std::exp(-std::hypot(below, extra));
  }
  return y;
}

void BiasCorrectedSurrogate::add_training_point(const std::vector<double>& x,
                                                const TruthResult& truth) {
  const ModelOutputs y = model_.predict(problem_.design_at(x));
  const auto& names = conveyor_output_names();
  std::vector<double> r, v;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double t = truth.value[i], m = y.mean[i];
    if (!(t > 0) || !(m > 0))
      throw InstabilityError("the bias correction of '" + names[i] + "': the full model gives " +
                             number_text(t) + ", the model " + number_text(m) +
                             "; a ratio needs both positive");
    r.push_back(std::log(t / m));
    v.push_back(std::pow(truth.standard_error[i] / t, 2));
  }
  log_ratio_.push_back(std::move(r));
  relative_variance_.push_back(std::move(v));
}

void BiasCorrectedSurrogate::refit() {
  if (log_ratio_.empty()) return;
  const double n = static_cast<double>(log_ratio_.size());
  for (std::size_t i = 0; i < factor_.size(); ++i) {
    double mean = 0, noise = 0;
    for (std::size_t k = 0; k < log_ratio_.size(); ++k) {
      mean += log_ratio_[k][i] / n;
      noise += relative_variance_[k][i];
    }
    // Var(mean of n log ratios): their window noise, sum se^2 / n^2; from two runs on the
    // scatter of the ratios about their mean, s^2 / n, which holds the noise and the bias's
    // variation over the runs' designs.
    double var = noise / (n * n);
    if (log_ratio_.size() >= 2) {
      double s2 = 0;
      for (const auto& r : log_ratio_) s2 += std::pow(r[i] - mean, 2) / (n - 1);
      var = std::max(var, s2 / n);
    }
    factor_[i] = std::exp(mean);
    log_se_[i] = std::sqrt(var);
  }
}

}  // namespace beltlab::designer
