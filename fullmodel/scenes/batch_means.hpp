#pragma once
// Batch means: the standard error of a time average over correlated samples (a DEM force sampled
// every step). The window is cut into consecutive batches much longer than the correlation time;
// the batch means are then close to independent, and their scatter gives the standard error of
// the window's mean (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461, 1989).
#include <vector>

namespace beltlab::fullmodel {

/// Means of `batches` consecutive batches of equal length, samples.size() / batches each (the
/// remainder at the end is dropped). Needs batches >= 1 and at least one sample per batch.
std::vector<double> batch_means(const std::vector<double>& samples, int batches);

struct MeanWithError {
  double mean = 0;
  double std_error = 0;  // sample standard deviation / sqrt(n)
};
/// The mean of independent values and its standard error (n >= 2).
MeanWithError mean_with_error(const std::vector<double>& values);

}  // namespace beltlab::fullmodel
