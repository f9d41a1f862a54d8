// The correction of a reduced model to a higher fidelity (rom/fidelity_correction.hpp) on
// synthetic levels whose ratio is known: the higher level is the lower one times constant
// factors per output, each level with its own 0.2 % window noise.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "rom/fidelity_correction.hpp"
#include "rom/reduced_model.hpp"
#include "tests/cli/cli_test_support.hpp"
#include "tests/designer/synthetic_rom.hpp"

using namespace beltlab;
using namespace beltlab::rom;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::vector<designer_test::SyntheticVariable> kVariables = {
    {"trough.idler_spacing", 0.8, 2.0}, {"trough.pretension", 5000.0, 30000.0}};

// The higher level's factor on the lower's: the fine trough's against the medium's are about
// these (docs/rom.md, "Error against run time").
double level_factor(const std::string& name) {
  if (name == "bulk_flexure_resistance_energy_N") return 0.84;
  if (name == "sag_max_m") return 0.97;
  if (name == "middle_normal_N") return 0.967;
  return 1.0;
}

designer_test::Factor higher_level() {
  return [](std::size_t j, const conveyor::ConveyorDesign& d) {
    return level_factor(modelled_outputs()[j].name) * designer_test::synthetic_factor(j, d);
  };
}

const double kNoise = 0.002;  // each run's relative window noise

}  // namespace

TEST_CASE("fidelity correction: the known ratio of two levels recovered and applied", "[rom]") {
  const TrainingRuns lower =
      designer_test::synthetic_training(designer_test::hettler_rig(), kVariables, 16, 0, kNoise, 5);
  const TrainingRuns higher = designer_test::synthetic_training(
      designer_test::hettler_rig(), kVariables, 8, 8, kNoise, 9, higher_level());
  ReducedModel model = designer_test::fit_rom(lower);
  const FidelityCorrection c = fit_fidelity_correction(model, higher);
  REQUIRE(c.outputs.size() == model.outputs().size());
  CHECK(c.plan_fingerprint == higher.plan_fingerprint);
  for (std::size_t j = 0; j < c.outputs.size(); ++j) {
    const std::string& name = model.outputs()[j].output.name;
    const OutputFidelityCorrection& o = c.outputs[j];
    INFO(name << ": factor " << std::exp(o.log_factor) << ", s " << o.log_sd);
    CHECK(o.runs == 8);
    // Each log ratio scatters by the two runs' noise (sqrt 2 x 0.2 %) and the lower model's own
    // error at the higher level's designs (its 16 runs: up to about 1.5 % for the sag, whose
    // factor varies most, F^0.69 lT^-0.5); the mean of 8 is within 1 % of the factor, and s
    // and the corrected held-out error are of the lower model's error, not of the factor's.
    CHECK(std::exp(o.log_factor) == Approx(level_factor(name)).epsilon(0.01));
    CHECK(o.log_sd < 0.02);
    CHECK(o.heldout_runs == 8);
    CHECK(o.heldout_rms_relative_error < 0.02);
    // The correction is what closes the gap where the levels differ: below the uncorrected
    // error, and below a third of it where the gap (16 % in the bulk flexure) dwarfs the lower
    // model's own error.
    if (level_factor(name) < 0.98) {
      CHECK(o.heldout_rms_relative_error_uncorrected > 0.025);
      CHECK(o.heldout_rms_relative_error < o.heldout_rms_relative_error_uncorrected);
    }
    if (level_factor(name) < 0.9)
      CHECK(o.heldout_rms_relative_error < o.heldout_rms_relative_error_uncorrected / 3);
  }

  // Applied: the value times exp(c), the log variance plus s^2 (1 + 1/n).
  const std::vector<double> x = {1.37, 17500};
  const std::vector<OutputPrediction> before = model.predict(x);
  model.set_fidelity_correction(c);
  const std::vector<OutputPrediction> after = model.predict(x);
  Eigen::MatrixXd xs(1, 2);
  xs << x[0], x[1];
  const ReducedModel::Batch batch = model.predict_batch(xs);
  for (std::size_t j = 0; j < after.size(); ++j) {
    const OutputFidelityCorrection& o = c.outputs[j];
    const double v2 = before[j].log_sd * before[j].log_sd + o.log_sd * o.log_sd * (1 + 1.0 / 8);
    // exp(m + c) against exp(m) exp(c): a few ulps.
    CHECK(after[j].value == Approx(before[j].value * std::exp(o.log_factor)).epsilon(1e-13));
    CHECK(after[j].log_sd == Approx(std::sqrt(v2)).epsilon(1e-13));
    // The batch path does the same arithmetic in blocks: a few ulps of the point path's.
    const Eigen::Index k = static_cast<Eigen::Index>(j);
    CHECK(batch.value(0, k) == Approx(after[j].value).epsilon(1e-12));
    CHECK(batch.upper_95(0, k) == Approx(after[j].upper_95).epsilon(1e-12));
    CHECK(batch.lower_95(0, k) == Approx(after[j].lower_95).epsilon(1e-12));
  }

  // Stored and read back: the same predictions to the bit, the same correction.
  const beltlab_test::ScratchDir dir("fidelity_correction");
  const fs::path file = dir / "corrected.rom.h5";
  model.write(file);
  const ReducedModel back = ReducedModel::read(file);
  REQUIRE_FALSE(back.fidelity_correction().empty());
  CHECK(back.fidelity_correction().plan_name == higher.plan_name);
  CHECK(back.fidelity_correction().plan_text == higher.plan_text);
  const std::vector<OutputPrediction> again = back.predict(x);
  for (std::size_t j = 0; j < after.size(); ++j) {
    CHECK(again[j].value == after[j].value);
    CHECK(again[j].upper_95 == after[j].upper_95);
    CHECK(back.fidelity_correction().outputs[j].log_sd == c.outputs[j].log_sd);
  }
}

TEST_CASE("fidelity correction: the refusals name what is wrong", "[rom]") {
  const TrainingRuns lower =
      designer_test::synthetic_training(designer_test::hettler_rig(), kVariables, 16, 0, kNoise, 5);
  ReducedModel model = designer_test::fit_rom(lower);
  // The model's own plan.
  CHECK_THROWS_WITH(fit_fidelity_correction(model, lower), Contains("own plan"));
  // Other variables.
  const TrainingRuns other = designer_test::synthetic_training(
      designer_test::hettler_rig(), {{"trough.idler_spacing", 0.8, 2.0}}, 8, 0, kNoise, 9);
  CHECK_THROWS_WITH(fit_fidelity_correction(model, other), Contains("other variables"));
  // Too few runs.
  const TrainingRuns two = designer_test::synthetic_training(
      designer_test::hettler_rig(), kVariables, 2, 4, kNoise, 9, higher_level());
  CHECK_THROWS_WITH(fit_fidelity_correction(model, two), Contains("at least 3"));
  // A model corrected already.
  const TrainingRuns higher = designer_test::synthetic_training(
      designer_test::hettler_rig(), kVariables, 8, 0, kNoise, 9, higher_level());
  model.set_fidelity_correction(fit_fidelity_correction(model, higher));
  CHECK_THROWS_WITH(fit_fidelity_correction(model, higher), Contains("already"));
  // A correction of another number of outputs.
  FidelityCorrection wrong = model.fidelity_correction();
  wrong.outputs.pop_back();
  CHECK_THROWS_AS(model.set_fidelity_correction(wrong), InputError);
}
