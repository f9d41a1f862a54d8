#include "batch_means.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace beltlab::fullmodel {

std::vector<double> batch_means(const std::vector<double>& samples, int batches) {
  if (batches < 1 || samples.size() < static_cast<size_t>(batches))
    throw std::logic_error("batch_means: fewer samples than batches");
  const size_t per = samples.size() / batches;
  std::vector<double> means;
  means.reserve(batches);
  for (int b = 0; b < batches; ++b) {
    const auto first = samples.begin() + b * per, last = first + per;
    means.push_back(std::accumulate(first, last, 0.0) / static_cast<double>(per));
  }
  return means;
}

MeanWithError mean_with_error(const std::vector<double>& v) {
  if (v.size() < 2) throw std::logic_error("mean_with_error: needs at least two values");
  MeanWithError m;
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - m.mean) * (x - m.mean);
  var /= static_cast<double>(v.size() - 1);
  m.std_error = std::sqrt(var / static_cast<double>(v.size()));
  return m;
}

}  // namespace beltlab::fullmodel
