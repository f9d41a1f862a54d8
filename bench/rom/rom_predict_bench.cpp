// Speed of the reduced model's predictions of whole designs (bench/rom/rom_predict.sh runs it;
// figures in bench/RESULTS.md): a shipped ROM file is read and, on one thread,
//   - the analytic baselines alone (the design at a point, Krause-Hettler, DIN sag, Hettler),
//   - ReducedModel::predict of one design point (every output with its 95 % interval),
//   - ReducedModel::predict_batch of many points,
// at scrambled Sobol' points inside the training ranges. The reference in the same run is the
// baselines' own time: what the GP correction adds to them.
//
//   rom_predict_bench ROM.h5 [--single S] [--batch M] [--chunk C]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "bench/rom/bench_timer.hpp"
#include "core/thread_scope.hpp"
#include "rom/output_baselines.hpp"
#include "rom/reduced_model.hpp"
#include "sampling/sobol.hpp"

using namespace beltlab;
using namespace beltlab::rom;

namespace {

/// Sobol' points of the unit cube mapped onto the model's training ranges (log where it samples
/// in log), as design points in the variables' units.
std::vector<std::vector<double>> design_points(const ReducedModel& m, int count) {
  sampling::SobolOptions so;
  so.seed = 7;
  const int dim = static_cast<int>(m.variables().size());
  const Eigen::MatrixXd u = sampling::sobol_points(count, dim, so);
  std::vector<std::vector<double>> points(static_cast<size_t>(count), std::vector<double>(dim));
  for (int i = 0; i < count; ++i)
    for (int d = 0; d < dim; ++d) {
      const double lo = m.range_min(d), hi = m.range_max(d);
      points[i][d] = m.log_scale(d) ? lo * std::pow(hi / lo, u(i, d)) : lo + (hi - lo) * u(i, d);
    }
  return points;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: rom_predict_bench ROM.h5 [--single S] [--batch M] [--chunk C]\n");
    return 2;
  }
  int single = 200000, batch = 200000, chunk = 10000;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--single")
      single = std::atoi(argv[i + 1]);
    else if (a == "--batch")
      batch = std::atoi(argv[i + 1]);
    else if (a == "--chunk")
      chunk = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (single < 1 || batch < 1 || chunk < 1) {
    std::fprintf(stderr, "--single, --batch and --chunk: allowed >= 1\n");
    return 2;
  }
  try {
    const ThreadScope one_thread(1);
    const ReducedModel m = ReducedModel::read(argv[1]);
    std::printf("ROM %s: plan %s, %zu variables, %zu outputs, one thread\n", argv[1],
                m.plan_name().c_str(), m.variables().size(), m.outputs().size());
    const auto points = design_points(m, single);
    double sink = 0;
    {
      const double t0 = bench::thread_cpu_seconds();
      BaselineValues b;
      for (const auto& x : points) {
        baseline_values(m.design_at(x), b);
        sink += b[0];
      }
      std::printf("the analytic baselines of one design: %.2f us CPU per design (%d designs)\n",
                  1e6 * (bench::thread_cpu_seconds() - t0) / single, single);
    }
    {
      const double t0 = bench::thread_cpu_seconds();
      for (const auto& x : points) sink += m.predict(x)[0].upper_95;
      std::printf(
          "predict, one design (every output, value and 95 %% interval): %.2f us CPU per design\n",
          1e6 * (bench::thread_cpu_seconds() - t0) / single);
    }
    {
      const auto rows = design_points(m, batch);
      Eigen::MatrixXd x(batch, static_cast<Eigen::Index>(m.variables().size()));
      for (int i = 0; i < batch; ++i)
        for (Eigen::Index d = 0; d < x.cols(); ++d) x(i, d) = rows[i][d];
      const double t0 = bench::thread_cpu_seconds();
      const ReducedModel::Batch b = m.predict_batch(x);
      const double t = bench::thread_cpu_seconds() - t0;
      sink += b.upper_95.sum();
      std::printf("predict_batch of %d designs at once: %.3f s CPU, %.3g designs/s\n", batch, t,
                  batch / t);
      // As an optimiser or a sweep calls it: batches of `chunk` designs into one reused result
      // (no allocation after the first call: the page faults of fresh memory are not counted).
      const Eigen::Index c = std::min<Eigen::Index>(chunk, batch);
      ReducedModel::Batch reused;
      m.predict_batch(x.topRows(c), &reused);
      const double t1 = bench::thread_cpu_seconds();
      Eigen::Index done = 0;
      for (Eigen::Index b0 = 0; b0 + c <= batch; b0 += c, done += c) {
        m.predict_batch(x.middleRows(b0, c), &reused);
        sink += reused.upper_95(0, 0);
      }
      const double tc = bench::thread_cpu_seconds() - t1;
      std::printf(
          "predict_batch in batches of %ld designs, result reused: %.3f s CPU, %.3g "
          "designs/s\n",
          static_cast<long>(c), tc, done / tc);
    }
    std::printf("(checksum %.6g)\n", sink);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rom_predict_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
