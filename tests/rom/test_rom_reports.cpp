// The reduced model's reports on synthetic levels whose errors are known: a "coarse" level
// biased by a known factor, the reference without bias; the learning curve's and the
// multi-fidelity comparison's structure and their direction.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "rom/reduced_model.hpp"
#include "rom/rom_reports.hpp"
#include "tests/rom/synthetic_runs.hpp"

using namespace beltlab;
using beltlab_test::synthetic_runs;

TEST_CASE("error against run time: each level's error against the reference, and its time",
          "[rom]") {
  // The reference: 2 % noise; a coarse level 10 % biased, ten times cheaper.
  const rom::TrainingRuns fine = synthetic_runs(24, 12, 0.002, 11, 0.0, 100.0);
  const rom::TrainingRuns coarse = synthetic_runs(24, 12, 0.002, 11, 0.10, 10.0);
  rom::ReducedModelOptions o;
  o.gp.starts = 2;
  const rom::ReducedModel model = rom::ReducedModel::fit(fine, o);
  const toml::table t = rom::error_vs_time({"fine", fine}, {{"coarse", coarse}}, model);
  CHECK(t["designs"].value_or(0) == 12);
  const auto& levels = *t["levels"].as_array();
  REQUIRE(levels.size() == 4);  // baselines, ROM, coarse, the reference
  for (const auto& row : levels) {
    const auto& r = *row.as_table();
    const std::string level = r["level"].value_or(std::string());
    INFO(level);
    const double e = r["outputs"]["sag_max_m"]["rms_relative_error"].value_or(-1.0);
    if (level == "coarse") {
      // 10 % bias with 0.2 % noise on both: within 0.5 % of 10 %.
      CHECK(e == Approx(0.10).margin(0.005));
      CHECK(r["wall_time_per_evaluation_s"].value_or(0.0) == 10.0);
    }
    if (level == "reduced model") {
      CHECK(e < 0.01);  // a smooth factor learned from 24 runs, to well below the bias
      CHECK(r["wall_time_per_evaluation_s"].value_or(1.0) < 1e-3);
    }
    if (level == "analytic baselines") CHECK(e > 0.02);  // the factor is up to +-10 %
  }
}

TEST_CASE("learning curve and multi-fidelity comparison on synthetic levels", "[rom]") {
  const rom::TrainingRuns fine = synthetic_runs(32, 16, 0.005, 13, 0.0, 100.0);
  // The coarse level: the same points, a smooth 5 % bias (co-kriging's rho takes it), cheap.
  const rom::TrainingRuns coarse = synthetic_runs(64, 16, 0.005, 13, 0.05, 10.0);
  rom::ReducedModelOptions o;
  o.gp.starts = 2;
  const toml::table lc = rom::learning_curve(fine, {8, 16, 32}, 0, 4, o);
  const auto& sf = *lc["space_filling"].as_array();
  REQUIRE(sf.size() == 3);
  // More runs, smaller held-out error (a smooth truth: each doubling helps).
  const auto err = [&](size_t i) {
    return (*sf[i].as_table())["outputs"]["middle_normal_N"]["heldout_rms_relative_error"].value_or(
        1.0);
  };
  CHECK(err(2) < err(0));
  const toml::table mf = rom::multi_fidelity(fine, coarse, {8, 16}, o);
  CHECK(mf["fine_run_s"].value_or(0.0) == 100.0);
  CHECK(mf["coarse_run_s"].value_or(0.0) == 10.0);
  const auto& b = *mf["budgets"].as_array();
  REQUIRE(b.size() == 2);
  // Budget 16 fine runs: 8 fine, and 8 x 100 s / 10 s = 80 coarse wanted, 64 available.
  CHECK((*b[1].as_table())["multi_fidelity_fine_runs"].value_or(0) == 8);
  CHECK((*b[1].as_table())["multi_fidelity_coarse_runs"].value_or(0) == 64);
  const double co =
      (*b[1].as_table())["multi_fidelity"]["middle_normal_N"]["rms_relative_error"].value_or(1.0);
  // The coarse runs carry the truth's shape: co-kriging with 8 fine runs stays within the noise
  // of a model of twice as many fine ones (a factor 2 of margin: 8 fine runs fix rho).
  CHECK(co < 2 * 0.005 + 0.01);
}
