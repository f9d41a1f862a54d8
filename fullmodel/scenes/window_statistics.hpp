#pragma once
// Statistics of a quantity sampled every step of a measuring window: its mean, the standard
// deviation of its samples, and the standard error of the mean by non-overlapping batch means
// (Flyvbjerg & Petersen, J. Chem. Phys. 91 (1989) 461; Alexopoulos & Seila 1996): successive
// samples of a coupled run are strongly correlated (the bulk's configuration changes on the time
// a particle takes to cross a span, lT / v), so the naive std / sqrt(n) understates the error by
// the square root of the correlation time in steps. The batches are made by doubling: up to
// kMaxBatches batches of `batch_size` samples are kept; when they are full, neighbours are merged
// and the batch size doubles. The window's length need not be known in advance (an automatic
// window extends it until the error is small enough), the memory is fixed, and the state is one
// trivially copyable value (bound as such in restart files).
#include <array>

namespace beltlab::fullmodel {

class WindowStatistic {
 public:
  /// Batches kept at most; after a merge there are kMaxBatches / 2 full ones. With 16 to 32
  /// batches the relative uncertainty of the error estimate is 13-18 % (1/sqrt(2 (n - 1))).
  static constexpr int kMaxBatches = 32;
  /// Fewer full batches than this give no standard error (NaN): too few to estimate a variance.
  static constexpr int kMinBatches = 8;

  void add(double x);
  long long samples() const { return n_; }
  double mean() const { return mean_; }
  /// Standard deviation of the samples (not of the mean).
  double std() const;
  /// Standard error of the mean from the full batches; NaN below kMinBatches full batches.
  double std_error() const;
  /// Full batches and their size in samples.
  int batches() const { return full_; }
  long long batch_size() const { return batch_size_; }
  /// Lag-1 autocorrelation of the batch means: near 0 when the batches are long enough for the
  /// error to be trusted; NaN below kMinBatches.
  double batch_lag1_correlation() const;

 private:
  void merge();
  double batch_mean(int b) const;      // the mean of full batch b
  double mean_of_batch_means() const;  // over the full batches
  long long n_ = 0;
  double mean_ = 0, m2_ = 0;  // Welford
  std::array<double, kMaxBatches> batch_sum_{};
  int full_ = 0;
  long long batch_size_ = 1;
  double partial_sum_ = 0;
  long long partial_n_ = 0;
};

}  // namespace beltlab::fullmodel
