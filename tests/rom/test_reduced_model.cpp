// The reduced model on synthetic training files whose truth is known: a physics baseline times a
// known correction, plus noise of a known standard error. The fit must recover the correction to
// the noise, its intervals must cover at their rate, its file must predict to the bit as the
// model it came from, and it must say when a design lies outside its training ranges.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "rom/output_baselines.hpp"
#include "rom/reduced_model.hpp"
#include "rom/training_runs.hpp"
#include "sampling/sobol.hpp"
#include "tests/rom/synthetic_runs.hpp"

using namespace beltlab;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

using beltlab_test::synthetic_runs;

TEST_CASE("the reduced model recovers a known correction of the baselines to the noise", "[rom]") {
  const double rel_se = 0.01;  // 1 % window noise on every output
  const rom::TrainingRuns runs = synthetic_runs(40, 40, rel_se, 3);
  rom::ReducedModelOptions o;
  o.gp.starts = 4;
  const rom::ReducedModel m = rom::ReducedModel::fit(runs, o);
  REQUIRE(m.outputs().size() == rom::modelled_outputs().size());
  for (const auto& om : m.outputs()) {
    INFO(om.output.name);
    const auto& v = om.validation;
    CHECK(v.training_runs == 40);
    CHECK(v.heldout_runs == 40);
    // Against noisy held-out values the RMS error cannot fall below the noise (1 %); a model that
    // learned the smooth factor stays within twice it (the factor varies by +-10 % over the box).
    CHECK(v.heldout_rms_relative_error < 2 * rel_se);
    CHECK(v.heldout_rms_relative_error > 0.5 * rel_se);
    // The baseline alone misses the factor (its RMS over the box is about 6 %).
    CHECK(v.baseline_heldout_rms_relative_error > 3 * v.heldout_rms_relative_error);
    // Coverage of 40 k-fold intervals: binomial sd sqrt(0.95 x 0.05 / 40) = 0.034; 0.80 is
    // more than 4 sd below 0.95, so only intervals that are too narrow fail it.
    CHECK(v.coverage_95 >= 0.80);
    CHECK(v.coverage_n == 40);
    // The held-out runs never seen by the fit, against the scaled intervals: the same bound.
    CHECK(v.heldout_coverage_95 >= 0.80);
    // A model whose variances are right needs no scale: the RMS standardised residual of 40
    // runs is 1 with a standard deviation of about 1 / sqrt(2 x 40) = 0.11, so a scale above
    // 1.5 (more than 4 sd) would say the GP's own intervals are too narrow where they are not.
    INFO("interval scale " << v.interval_scale << ", k-fold coverage of the GP's own intervals "
                           << v.coverage_95_unscaled);
    CHECK(v.interval_scale >= 1.0);
    CHECK(v.interval_scale < 1.5);
  }
}

TEST_CASE("a reduced model file predicts to the bit as the model it was written from", "[rom]") {
  const rom::TrainingRuns runs = synthetic_runs(24, 4, 0.02, 5);
  rom::ReducedModelOptions o;
  o.gp.starts = 2;
  const rom::ReducedModel m = rom::ReducedModel::fit(runs, o);
  const fs::path dir = fs::temp_directory_path() / "beltlab_rom_round_trip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  m.write(dir / "rom.h5");
  const rom::ReducedModel back = rom::ReducedModel::read(dir / "rom.h5");
  for (const std::vector<double>& x :
       {std::vector<double>{12345.6, 1.23}, std::vector<double>{29000.0, 0.81}}) {
    const auto a = m.predict(x), b = back.predict(x);
    REQUIRE(a.size() == b.size());
    for (size_t j = 0; j < a.size(); ++j) {
      CHECK(a[j].value == b[j].value);
      CHECK(a[j].lower_95 == b[j].lower_95);
      CHECK(a[j].upper_95 == b[j].upper_95);
      CHECK(a[j].lower_95 < a[j].value);
      CHECK(a[j].value < a[j].upper_95);
    }
  }
  // The batch path gives what the single points give (the same GP, another code path).
  Eigen::MatrixXd xs(2, 2);
  xs << 12345.6, 1.23, 29000.0, 0.81;
  const auto batch = back.predict_batch(xs);
  const auto p0 = back.predict({12345.6, 1.23});
  for (size_t j = 0; j < p0.size(); ++j)
    CHECK(batch.value(0, static_cast<Eigen::Index>(j)) == Approx(p0[j].value).epsilon(1e-12));
  // The batch checks only its variables' ranges again (the base design was checked whole) and
  // every check that joins keys: a design out of a variable's range, and one whose pretension is
  // in range but not above m'_B v^2 (a slack belt), are refused as a single design is.
  Eigen::MatrixXd out_of_range(2, 2), slack(1, 2);
  out_of_range << 12345.6, 1.23, 12345.6, -1.0;
  slack << 1.0, 1.23;
  CHECK_THROWS_WITH(back.predict_batch(out_of_range), Contains("trough.idler_spacing = -1"));
  CHECK_THROWS_WITH(back.predict({12345.6, -1.0}), Contains("trough.idler_spacing = -1"));
  CHECK_THROWS_WITH(back.predict_batch(slack), Contains("is not above m'_B v^2"));
  CHECK_THROWS_WITH(back.predict({1.0, 1.23}), Contains("is not above m'_B v^2"));
  // The training ranges.
  CHECK(back.outside_training_range({12345.6, 1.23}).empty());
  const auto w = back.outside_training_range({40000.0, 1.23});
  REQUIRE(w.size() == 1);
  CHECK_THAT(w[0], Contains("trough.pretension") && Contains("[5000, 30000]"));
  // A damaged file or one of another format is refused, naming it.
  { std::ofstream(dir / "junk.h5") << "not an HDF5 file"; }
  CHECK_THROWS_WITH(rom::ReducedModel::read(dir / "junk.h5"), Contains("junk.h5"));
  rom::write_training_runs(runs, dir / "runs.h5");
  CHECK_THROWS_WITH(rom::ReducedModel::read(dir / "runs.h5"),
                    Contains("has format 'beltlab-training-1'"));
  fs::remove_all(dir);
}

TEST_CASE("a training file round-trips and a damaged one is refused naming the dataset", "[rom]") {
  const rom::TrainingRuns runs = synthetic_runs(5, 2, 0.02, 7);
  const fs::path dir = fs::temp_directory_path() / "beltlab_training_round_trip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  rom::write_training_runs(runs, dir / "runs.h5");
  const rom::TrainingRuns back = rom::read_training_runs(dir / "runs.h5");
  REQUIRE(back.runs.size() == runs.runs.size());
  for (size_t i = 0; i < runs.runs.size(); ++i) {
    CHECK(back.runs[i].x == runs.runs[i].x);
    CHECK(back.runs[i].value == runs.runs[i].value);
    CHECK(back.runs[i].kind == runs.runs[i].kind);
  }
  CHECK(back.design_values == runs.design_values);
  // Runs of another length than the outputs: the reader names the dataset.
  rom::TrainingRuns bad = runs;
  bad.runs[1].value.pop_back();
  CHECK_THROWS_WITH(rom::read_training_runs_image(rom::training_runs_image(bad), "bad"),
                    Contains("runs/value"));
  CHECK_THROWS_WITH(rom::read_training_runs(dir / "missing.h5"), Contains("no such file"));
  fs::remove_all(dir);
}

TEST_CASE("too few usable training runs are refused with the count", "[rom]") {
  rom::TrainingRuns runs = synthetic_runs(8, 0, 0.02, 9);
  for (auto& r : runs.runs) r.balanced = false;
  CHECK_THROWS_WITH(rom::ReducedModel::fit(runs, {}), Contains("0 usable training runs"));
}
