#include "kernel.hpp"

#include <cmath>

#include "core/error.hpp"
#include "rom/enum_names.hpp"
#include "rom/vector_exponential.hpp"

namespace beltlab::rom {

namespace {
const double kSqrt5 = std::sqrt(5.0);
// t^2 / 3 as a product: a division costs as much as the square root in the batch path's
// vectorised kernel matrix (and the scalar and vector paths must do the same arithmetic).
constexpr double kThird = 1.0 / 3.0;
}  // namespace

namespace {
// In the order of Kernel's values.
constexpr const char* kKernelNames[] = {"squared_exponential", "matern52"};
}  // namespace

std::string kernel_name(Kernel kernel) {
  return name_or_error(kernel, kKernelNames, "kernel");
}

Kernel kernel_from_name(const std::string& name, const std::string& what) {
  return value_or_error<Kernel>(name, kKernelNames, "kernel", what);
}

double correlation(Kernel kernel, double q) {
  if (kernel == Kernel::kSquaredExponential) return std::exp(-0.5 * q);
  const double t = kSqrt5 * std::sqrt(q);
  return (1.0 + t + t * t * kThird) * std::exp(-t);
}

double correlation_slope(Kernel kernel, double q) {
  // Squared exponential: dr/dq = -r / 2. Matern 5/2: dr/dt = -(t / 3)(1 + t) e^-t and
  // dt/dq = 5 / (2 t), so -2 dr/dq = (5 / 3)(1 + t) e^-t, finite at q = 0.
  if (kernel == Kernel::kSquaredExponential) return std::exp(-0.5 * q);
  const double t = kSqrt5 * std::sqrt(q);
  return (5.0 / 3.0) * (1.0 + t) * std::exp(-t);
}

namespace {
// r(q) of every entry of an array expression, in place (coefficient-wise expressions may read
// and write the same array).
template <class Array>
void correlation_of(Kernel kernel, Array&& a) {
  if (kernel == Kernel::kSquaredExponential) {
    a = (-0.5 * a).exp();
    return;
  }
  a = kSqrt5 * a.sqrt();
  a = (1.0 + a + a.square() * kThird) * (-a).exp();
}

// Column j of the squared distances, |a_i - b_j|^2 for every row i of a.
template <class Column>
void squared_distance_column(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::Index j,
                             Column&& column) {
  column = (a.col(0).array() - b(j, 0)).square();
  for (Eigen::Index d = 1; d < a.cols(); ++d) column += (a.col(d).array() - b(j, d)).square();
}

// sf2 r(q) of a chunk in place, with the division-free exponential (vector_exponential.hpp):
// the formula of correlation_of, its exponential within 1 ulp of Eigen's.
template <class Chunk>
void covariance_of_chunk(Kernel kernel, double sf2, Chunk& a) {
  if (kernel == Kernel::kSquaredExponential) {
    a *= -0.5;
    exp_in_place(a.data(), a.size());
    a *= sf2;
    return;
  }
  Chunk t = kSqrt5 * a.sqrt();
  a = -t;
  exp_in_place(a.data(), a.size());
  a = (1.0 + t + t.square() * kThird) * a;
  a *= sf2;
}
}  // namespace

void correlation_in_place(Kernel kernel, Eigen::MatrixXd& q) {
  correlation_of(kernel, q.array());
}

void squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd* q) {
  q->resize(a.rows(), b.rows());
  for (Eigen::Index j = 0; j < b.rows(); ++j) squared_distance_column(a, b, j, q->col(j).array());
}

void covariance_rows(Kernel kernel, double sf2, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     Eigen::MatrixXd* q) {
  // A chunk of rows at a time, held in registers through the distance, the correlation and the
  // product by sf2 (one store per entry instead of one per input dimension and per operation);
  // the last, partial chunk is padded so that every entry takes the same vectorised path.
  constexpr Eigen::Index kChunk = 64;
  using Chunk = Eigen::Array<double, kChunk, 1>;
  const Eigen::Index n = a.rows(), m = b.rows(), dim = a.cols();
  q->resize(n, m);
  Eigen::Matrix<double, kChunk, Eigen::Dynamic> rows_of_a(kChunk, dim);
  for (Eigen::Index i0 = 0; i0 < n; i0 += kChunk) {
    const Eigen::Index rows = std::min(kChunk, n - i0);
    if (rows < kChunk) rows_of_a.setZero();
    rows_of_a.topRows(rows) = a.middleRows(i0, rows);
    for (Eigen::Index j = 0; j < m; ++j) {
      Chunk r = (rows_of_a.col(0).array() - b(j, 0)).square();
      for (Eigen::Index d = 1; d < dim; ++d) r += (rows_of_a.col(d).array() - b(j, d)).square();
      covariance_of_chunk(kernel, sf2, r);
      q->col(j).segment(i0, rows) = r.head(rows).matrix();
    }
  }
}

Eigen::MatrixXd squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd q;
  squared_distances(a, b, &q);
  return q;
}

}  // namespace beltlab::rom
