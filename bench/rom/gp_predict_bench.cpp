// Speed of GP predictions (bench/rom/gp_predict.sh runs it; figures in bench/RESULTS.md): one
// point (mean + variance, and with gradients) and batches, for N training runs in D inputs,
// on one thread. Also the cost of each stage of the batch path, and of a hyperparameter fit.
//
//   gp_predict_bench [--runs N] [--inputs D] [--batch M] [--single S] [--kernel
//   matern52|squared_exponential]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/rom/bench_timer.hpp"
#include "core/thread_scope.hpp"
#include "rom/gaussian_process.hpp"
#include "rom/kernel.hpp"
#include "sampling/sobol.hpp"

using namespace beltlab;
using namespace beltlab::rom;
using beltlab::bench::Timer;

namespace {

// A smooth test function of the belt-bulk kind on the unit cube: a product of gentle trends with
// one interaction, O(1) values.
double response(const Eigen::VectorXd& u) {
  double s = 0.3 * std::sin(3 * u[0]) + 0.5 * u[1] * u[1];
  for (Eigen::Index d = 2; d < u.size(); ++d) s += 0.2 * std::cos(2 * u[d] + d) * u[0];
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 150, dim = 7, batch = 1000000, single = 200000;
  Kernel kernel = Kernel::kMatern52;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--runs")
      n = std::atoi(argv[i + 1]);
    else if (a == "--inputs")
      dim = std::atoi(argv[i + 1]);
    else if (a == "--batch")
      batch = std::atoi(argv[i + 1]);
    else if (a == "--single")
      single = std::atoi(argv[i + 1]);
    else if (a == "--kernel")
      kernel = kernel_from_name(argv[i + 1], "--kernel");
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  const ThreadScope one_thread(1);

  // Training runs: scrambled Sobol' points, noise sd 0.01 known per run.
  TrainingData d;
  d.x = sampling::sobol_points(n, dim);
  d.y.resize(n);
  for (int i = 0; i < n; ++i) d.y[i] = response(d.x.row(i).transpose());
  d.noise_variance = Eigen::VectorXd::Constant(n, 1e-4);
  GaussianProcessOptions o;
  o.kernel = kernel;
  o.mean_basis = MeanBasis::kLinear;
  FitSummary summary;
  Timer fit_timer;
  const GaussianProcess gp = GaussianProcess::fit(d, o, &summary);
  std::printf("GP: N = %d runs, D = %d inputs, %s kernel, linear mean (P = %d), one thread\n", n,
              dim, kernel_name(kernel).c_str(), gp.basis_size());
  std::printf("fit (REML, %d starts, %d evaluations): %.3f s CPU, %.3f s wall; %s\n",
              summary.starts, summary.evaluations, fit_timer.cpu(), fit_timer.wall(),
              termination_name(summary.termination).c_str());

  sampling::SobolOptions so;
  so.seed = 42;
  const Eigen::MatrixXd xs = sampling::sobol_points(single, dim, so);
  double sink = 0;
  {
    Timer t;
    for (int i = 0; i < single; ++i) {
      const Prediction p = gp.predict(xs.row(i).transpose());
      sink += p.mean + p.latent_variance;
    }
    std::printf("single point, mean + variance: %.2f us CPU, %.2f us wall per point (%d points)\n",
                1e6 * t.cpu() / single, 1e6 * t.wall() / single, single);
  }
  {
    const int m = std::max(1, single / 4);
    Timer t;
    for (int i = 0; i < m; ++i) {
      const PredictionGradient g = gp.predict_gradient(xs.row(i).transpose());
      sink += g.mean_gradient[0] + g.latent_sd_gradient[0];
    }
    std::printf("single point, mean + sd + both gradients: %.2f us CPU, %.2f us wall per point\n",
                1e6 * t.cpu() / m, 1e6 * t.wall() / m);
  }

  const Eigen::MatrixXd xb = sampling::sobol_points(batch, dim, so);
  {
    Timer t;
    const BatchPrediction b = gp.predict_batch(xb);
    sink += b.mean.sum() + b.latent_variance.sum();
    std::printf(
        "batch of %d, mean + variance: %.3f s CPU, %.3f s wall: %.3g points/s CPU, "
        "%.3g points/s wall\n",
        batch, t.cpu(), t.wall(), batch / t.cpu(), batch / t.wall());
  }

  // The batch path's stages on blocks of 256 rows, timed apart (the same operations as
  // GaussianProcess::predict_rows): what limits the throughput.
  {
    const GaussianProcessState& s = gp.state();
    const Eigen::VectorXd inv_l = s.hyperparameters.length_scales.cwiseInverse();
    const Eigen::MatrixXd train = s.x * inv_l.asDiagonal();
    const auto upper = s.cholesky.transpose().triangularView<Eigen::Upper>();
    const int rows = 256, blocks = std::max(1, batch / rows / 4);
    double t_dist = 0, t_corr = 0, t_mean = 0, t_solve = 0;
    Eigen::MatrixXd scaled(rows, dim), v(rows, n);
    Eigen::VectorXd mean(rows);
    for (int b = 0; b < blocks; ++b) {
      Timer t1;
      scaled.noalias() = xb.middleRows(b * rows, rows) * inv_l.asDiagonal();
      squared_distances(scaled, train, &v);
      t_dist += t1.cpu();
      Timer t2;
      correlation_in_place(s.kernel, v);
      t_corr += t2.cpu();
      Timer t3;
      v *= s.hyperparameters.signal_variance;
      mean.noalias() = v * s.alpha;
      t_mean += t3.cpu();
      Timer t4;
      upper.solveInPlace<Eigen::OnTheRight>(v);
      t_solve += t4.cpu();
      sink += mean[0] + v(0, 0);
    }
    const double pts = static_cast<double>(blocks) * rows;
    std::printf(
        "batch stages per point (CPU, %d blocks of %d): distances %.3f us, "
        "correlation %.3f us, mean %.3f us, triangular solve %.3f us\n",
        blocks, rows, 1e6 * t_dist / pts, 1e6 * t_corr / pts, 1e6 * t_mean / pts,
        1e6 * t_solve / pts);
    std::printf("triangular solve: %.1f GFlop/s (N^2 = %d flops per point)\n",
                1e-9 * pts * n * n / t_solve, n * n);
  }
  std::printf("(checksum %.6g)\n", sink);
  return 0;
}
