#include "window_statistics.hpp"

#include <cmath>

namespace beltlab::fullmodel {

void WindowStatistic::add(double x) {
  ++n_;
  const double d = x - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (x - mean_);
  partial_sum_ += x;
  if (++partial_n_ < batch_size_) return;
  batch_sum_[full_++] = partial_sum_;
  partial_sum_ = 0;
  partial_n_ = 0;
  if (full_ == kMaxBatches) merge();
}

void WindowStatistic::merge() {
  for (int b = 0; b < kMaxBatches / 2; ++b)
    batch_sum_[b] = batch_sum_[2 * b] + batch_sum_[2 * b + 1];
  for (int b = kMaxBatches / 2; b < kMaxBatches; ++b) batch_sum_[b] = 0;
  full_ = kMaxBatches / 2;
  batch_size_ *= 2;
}

double WindowStatistic::std() const {
  return n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1)) : 0.0;
}

double WindowStatistic::batch_mean(int b) const {
  return batch_sum_[b] / static_cast<double>(batch_size_);
}

double WindowStatistic::mean_of_batch_means() const {
  double mean = 0;
  for (int b = 0; b < full_; ++b) mean += batch_mean(b);
  return mean / full_;
}

double WindowStatistic::std_error() const {
  if (full_ < kMinBatches) return NAN;
  const double mean = mean_of_batch_means();
  double var = 0;
  for (int b = 0; b < full_; ++b) {
    const double d = batch_mean(b) - mean;
    var += d * d;
  }
  var /= full_ - 1;  // of one batch mean
  return std::sqrt(var / full_);
}

double WindowStatistic::batch_lag1_correlation() const {
  if (full_ < kMinBatches) return NAN;
  const double mean = mean_of_batch_means();
  double c0 = 0, c1 = 0;
  for (int b = 0; b < full_; ++b) {
    const double d = batch_mean(b) - mean;
    c0 += d * d;
    if (b + 1 < full_) c1 += d * (batch_mean(b + 1) - mean);
  }
  return c0 > 0 ? c1 / c0 : 0.0;
}

}  // namespace beltlab::fullmodel
