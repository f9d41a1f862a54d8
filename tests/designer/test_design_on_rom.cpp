// The designer on reduced models fitted in the test to a synthetic full model
// (tests/designer/synthetic_rom.hpp): the same optimum from two algorithms and several starts,
// the ROM's view of a catalogue belt, and the trust-region loop on a truth that differs from the
// ROM ending at the truth's optimum; the bias-corrected trust region of a design whose runs cannot
// join the training set.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "designer/bias_corrected_surrogate.hpp"
#include "designer/catalogue.hpp"
#include "designer/conveyor_designer.hpp"
#include "designer/full_model_check.hpp"
#include "tests/designer/synthetic_rom.hpp"

using namespace beltlab;
using namespace beltlab::designer;
using Catch::Matchers::Contains;

namespace {

const std::string kData = std::string(BELTLAB_SOURCE_DIR) + "/data/";

// The truth's optimum and `model`'s alone, both feasible, the model's idler spacing more than
// `off` (relative) from the truth's: the optimum a trust region on the model has to correct.
std::pair<OptimizerSummary, OptimizerSummary> optima_apart(const DesignProblem& problem,
                                                           const ConveyorModel& truth,
                                                           const ConveyorModel& model, double off) {
  const OptimizerSummary t = minimize(problem.optimization_problem(truth), OptimizerOptions{});
  const OptimizerSummary m = minimize(problem.optimization_problem(model), OptimizerOptions{});
  REQUIRE(t.feasible);
  REQUIRE(m.feasible);
  INFO("truth optimum " << t.x[0] << " m, " << t.x[1] << " N; the model's " << m.x[0] << " m, "
                        << m.x[1] << " N");
  CHECK(std::abs(m.x[0] / t.x[0] - 1) > off);
  return {t, m};
}

const std::vector<designer_test::SyntheticVariable> kSpacingAndTension = {
    {"trough.idler_spacing", 0.8, 2.0}, {"trough.pretension", 5000.0, 30000.0}};

DesignSettings rig_settings() {
  DesignSettings s;
  s.base = designer_test::hettler_rig();
  s.variables = {{"idler_spacing", "trough.idler_spacing", "m", 0.8, 2.0, {}},
                 {"pretension", "trough.pretension", "N", 5000.0, 30000.0, {}}};
  s.idler = find_idler(read_idler_catalogue(kData + "idlers/idler_classes.toml"), "DIN 108/6204");
  s.roll_rotating_mass_kg = 3.5;
  return s;
}

BeltOption rig_belt() {
  BeltOption b;
  b.name = "design file belt";
  b.belt = designer_test::hettler_rig().belt;
  b.bottom_cover =
      find_belt(read_belt_catalogue(kData + "belts/fabric_ep.toml"), "EP 630/3", 0.8).bottom_cover;
  b.safety_factor = 8;
  return b;
}

}  // namespace

TEST_CASE("designer: the optimum on a ROM is the same for two algorithms and several starts",
          "[designer]") {
  // 40 runs of the synthetic full model with 1 % noise over lT and F. On it the full model's sag
  // grows with the tension (factor 0.6 ... 2.3 of DIN's), so that its upper 95 % bound, not
  // DIN's sag, limits the spacing at the largest pretension.
  const ReducedConveyorModel rom(
      designer_test::fit_rom(designer_test::synthetic_training(
          designer_test::hettler_rig(), kSpacingAndTension, 40, 0, 0.01, 11)),
      "synthetic ROM");
  const DesignSettings s = rig_settings();
  DesignOptions o;
  o.pareto_points = 0;
  std::vector<DesignSummary> runs;
  for (unsigned seed : {1u, 2u, 3u}) {
    o.optimizer.global = GlobalStage::kMultistartHalton;
    o.optimizer.local = LocalStage::kCobyla;
    o.optimizer.seed = seed;
    runs.push_back(optimise_design(s, rig_belt(), {rig_belt()}, rom, o));
  }
  o.optimizer.global = GlobalStage::kMlslLds;
  runs.push_back(optimise_design(s, rig_belt(), {rig_belt()}, rom, o));
  o.optimizer.global = GlobalStage::kMultistartHalton;
  o.optimizer.local = LocalStage::kSlsqp;  // central-difference gradients
  runs.push_back(optimise_design(s, rig_belt(), {rig_belt()}, rom, o));

  REQUIRE(runs[0].feasible());
  const OptimizerSummary& ref = runs[0].optimum().summary;
  INFO(ref.FullReport());
  // The optimum: the pretension on its upper bound, the full model's sag (upper 95 %) active.
  CHECK(ref.variables[1].at_upper);
  REQUIRE(ref.constraints[1].name == "sag ratio, full model's centre line (upper 95 %)");
  CHECK(ref.constraints[1].active);
  CHECK_FALSE(ref.constraints[0].active);  // DIN's sag is below the full model's there
  for (const auto& r : runs) {
    REQUIRE(r.feasible());
    const OptimizerSummary& k = r.optimum().summary;
    INFO(k.FullReport());
    // Every run converges on the same active constraint to its feasibility tolerance (1e-8 of
    // the sag limit) and x tolerance: lT to 1e-5, the objective to 1e-7 (SLSQP's differences
    // of 1e-6 of the range bound its stationarity, not the point on the constraint).
    CHECK(k.x[0] == Approx(ref.x[0]).epsilon(1e-5));
    CHECK(k.x[1] == Approx(ref.x[1]).epsilon(1e-7));
    CHECK(k.objective == Approx(ref.objective).epsilon(1e-7));
  }
}

TEST_CASE("designer: the ROM sees a catalogue belt on its base thickness", "[designer]") {
  const ReducedConveyorModel rom(
      designer_test::fit_rom(designer_test::synthetic_training(
          designer_test::hettler_rig(),
          {{"trough.idler_spacing", 0.8, 2.0}, {"belt.Ex", 4e8, 1e9}, {"belt.Dy", 1.5, 7.0, true}},
          24, 0, 0.01, 5)),
      "synthetic ROM");
  const auto catalogue = read_belt_catalogue(kData + "belts/fabric_ep.toml");
  conveyor::ConveyorDesign d = designer_test::hettler_rig();
  d.belt = belt_option_of(find_belt(catalogue, "EP 1000/5", 0.8), 0.8, 0.002).belt;
  const conveyor::ConveyorDesign v = rom.rom_view(d);
  // Membrane stiffness and mass per width kept on the base's 10 mm: EP 1000/5 has 1e7 N/m and
  // 14.95 kg/m2 (data/belts/fabric_ep.toml).
  CHECK(v.belt.thickness_m == 0.01);
  CHECK(v.belt.Ex_Pa * v.belt.thickness_m == Approx(1e7).epsilon(1e-5));
  CHECK(v.belt.mass_per_area_kg_m2() == Approx(14.95).epsilon(1e-5));
  CHECK(v.belt.Dy_N_m == d.belt.Dy_N_m);
  // The properties the training did not vary are named as an extrapolation.
  const auto extra = rom.extrapolated_properties(d);
  bool density = false, gxy = false;
  for (const auto& e : extra) {
    density = density || e.find("belt.density") == 0;
    gxy = gxy || e.find("belt.Gxy") == 0;
  }
  CHECK(density);
  CHECK(gxy);
  CHECK_FALSE(rom.is_training_design(d));
  CHECK(rom.is_training_design(designer_test::hettler_rig()));
  // EP 1000/5 on 10 mm: Ex = 1.0000003e9 Pa, the top of the range to the catalogue's six
  // figures (inside); Dy 6.6 N m inside.
  CHECK(rom.outside_validity(d, {}).empty());
  // A belt stiffer than the training's: outside, naming the key and the range.
  d.belt.Ex_Pa = 1.2e9;
  d.belt.thickness_m = 0.01;
  d.belt.density_kg_m3 = 1150;
  const auto out = rom.outside_validity(d, {});
  REQUIRE(out.size() == 1);
  CHECK_THAT(out[0], Contains("belt.Ex") && Contains("[4e+08, 1e+09]"));
  CHECK(rom.outside_validity(d, {"belt.Ex"}).empty());
}

TEST_CASE(
    "designer: the trust region on a truth that differs from the ROM ends at the truth's "
    "optimum",
    "[designer]") {
  // The truth: the synthetic full model with a bump of +15 % in its sag near lT = 1.1 m at the
  // largest pretension, which the ROM's 12 training runs (of the truth itself, 0.2 % noise) do
  // not resolve: the ROM alone puts the optimum more than 5 % away from the truth's (the same
  // problem solved on the truth itself). The loop must end at the truth's optimum, adding its
  // runs (0.05 % noise, a long window's) to the training set and refitting the ROM.
  const designer_test::Factor truth_factor = [](std::size_t j, const conveyor::ConveyorDesign& d) {
    const std::string& name = rom::modelled_outputs()[j].name;
    const double f = designer_test::synthetic_factor(j, d);
    const double lT = d.station.idler_spacing_m, F = d.operation.pretension_N;
    const double bump =
        0.15 * std::exp(-std::pow((lT - 1.1) / 0.2, 2) - std::pow((F - 30000) / 8000, 2));
    return name == "sag_max_m" ? (1 + bump) * f : f;
  };
  const rom::TrainingRuns runs = designer_test::synthetic_training(
      designer_test::hettler_rig(), kSpacingAndTension, 12, 0, 0.002, 21, truth_factor);
  // The GP's own intervals, unscaled (no k-fold validation): the ROM's 12 runs of an
  // under-resolved truth give k-fold residuals that widen every interval, its sag's upper 95 %
  // bound then holds the design back from the truth's optimum on the sag limit, and the test is
  // of the loop's mechanics, not of the intervals' calibration (tests/rom).
  const auto unscaled = [] {
    rom::ReducedModelOptions o;
    o.gp.starts = 2;
    o.folds = 2;
    o.validate = false;
    return o;
  };
  ReducedConveyorModel rom(rom::ReducedModel::fit(runs, unscaled()), "synthetic ROM");
  const double truth_se = 5e-4;  // a full-model run's window noise, relative
  const DesignSettings s = rig_settings();
  const DesignProblem problem(s, rig_belt(), true);

  // The truth's optimum, and the ROM's alone.
  const designer_test::SyntheticModel truth_model(truth_se, truth_factor);
  // The ROM alone: 5 % or more off.
  const auto [truth_opt, rom_opt] = optima_apart(problem, truth_model, rom, 0.05);

  designer_test::SyntheticTruth truth(problem, truth_se, truth_factor);
  RomSurrogate surrogate(problem, rom, runs, "", unscaled(), nullptr);
  TrustRegionOptions tr;
  tr.max_rounds = 8;
  const FullModelCheck c = manage_design(problem, surrogate, rom_opt.x, truth, tr);
  INFO(c.trust_region_report);
  std::string rounds;
  for (const auto& r : c.rounds)
    rounds +=
        "round " + std::to_string(r.round) + ": centre " + std::to_string(r.centre[0]) + " m " +
        std::to_string(r.centre[1]) + " N, candidate " + std::to_string(r.candidate[0]) + " m " +
        std::to_string(r.candidate[1]) + " N, radius " + std::to_string(r.radius) + ", predicted " +
        std::to_string(r.predicted_centre) + " -> " + std::to_string(r.predicted_candidate) +
        ", truth " + std::to_string(r.truth_centre) + " -> " + std::to_string(r.truth_candidate) +
        (r.accepted ? " accepted" : "") + " " + r.note + "\n";
  INFO(rounds);
  CHECK(c.truth_feasible);
  CHECK(c.inside_interval);
  CHECK(surrogate.added() >= 1);
  CHECK(surrogate.runs().runs.size() == runs.runs.size() + surrogate.added());
  CHECK(surrogate.runs().runs.back().kind == "adaptive");
  // The loop's design against the truth's optimum. The pretension is on its bound in both. The
  // loop ends at its last truth-feasible design, on the feasible side of the truth's sag limit;
  // at the runs it added the ROM's mean is within their noise (5e-4) and the sag grows as about
  // lT^0.6 there, so each such error is ~1e-3 in lT: lT to 0.5 % (a few of them and the last
  // step's length), the main resistance (flat along the active sag limit) to 0.1 %.
  CHECK(c.x[1] == Approx(truth_opt.x[1]).epsilon(1e-6));
  CHECK(c.x[0] == Approx(truth_opt.x[0]).epsilon(0.005));
  CHECK(c.truth_point.objective == Approx(truth_opt.objective).epsilon(0.001));
}

namespace {

// The synthetic full model with constant factors on three outputs: a model whose bias does not
// vary over the design space (as the medium fidelity's against the fine, or a catalogue belt's
// run against a reduced model of another belt).
designer_test::Factor biased_by(double sag, double middle, double bulk_flexure) {
  return [=](std::size_t j, const conveyor::ConveyorDesign& d) {
    const std::string& name = rom::modelled_outputs()[j].name;
    const double f = designer_test::synthetic_factor(j, d);
    if (name == "sag_max_m") return sag * f;
    if (name == "middle_normal_N") return middle * f;
    if (name == "bulk_flexure_resistance_energy_N") return bulk_flexure * f;
    return f;
  };
}

}  // namespace

TEST_CASE("designer: the bias-corrected model equals the truth at its run, its interval widened",
          "[designer]") {
  const DesignSettings s = rig_settings();
  const DesignProblem problem(s, rig_belt(), true);
  const double se = 5e-4;
  const designer_test::SyntheticModel model(se);
  designer_test::SyntheticTruth truth(problem, se, biased_by(0.93, 0.97, 1.2));
  BiasCorrectedSurrogate corrected(problem, model);
  const std::vector<double> x0 = {1.2, 20000}, x1 = {1.5, 12000};
  // Before any run: the model itself.
  CHECK(corrected.predict(x0).mean == model.predict(problem.design_at(x0)).mean);

  const TruthResult t0 = truth.evaluate(x0);
  corrected.add_training_point(x0, t0);
  corrected.refit();
  const ModelOutputs y0 = corrected.predict(x0);
  const ModelOutputs m0 = model.predict(problem.design_at(x0));
  for (std::size_t i = 0; i < y0.mean.size(); ++i) {
    INFO(conveyor_output_names()[i]);
    // One run: beta = t / y there, so the corrected mean is the run's value to rounding.
    CHECK(y0.mean[i] == Approx(t0.value[i]).epsilon(1e-12));
    // The interval: the model's half-width (1.96 x 5e-4 in log, to first order) and 1.96 x the
    // run's relative standard error 5e-4 in quadrature: sqrt(2) x the model's.
    const double model_half = std::log(m0.upper95[i] / m0.mean[i]);
    CHECK(std::log(y0.upper95[i] / y0.mean[i]) ==
          Approx(std::sqrt(2.0) * model_half).epsilon(1e-3));
    CHECK(y0.lower95[i] < t0.value[i]);
    CHECK(y0.upper95[i] > t0.value[i]);
  }
  CHECK(corrected.factors()[0] == Approx(0.93).epsilon(1e-12));  // sag_max_m

  // Two runs whose ratios differ: the geometric mean, and the standard error of the mean log
  // ratio from their scatter, |d0 - d1| / 2 (s^2 = (d0 - d1)^2 / 2 over n = 2), which is far
  // above the runs' noise (5e-4 / sqrt 2).
  designer_test::SyntheticTruth other(problem, se, biased_by(0.85, 0.97, 1.2));
  const TruthResult t1 = other.evaluate(x1);
  corrected.add_training_point(x1, t1);
  corrected.refit();
  CHECK(corrected.factors()[0] == Approx(std::sqrt(0.93 * 0.85)).epsilon(1e-12));
  CHECK(corrected.log_factor_std_errors()[0] ==
        Approx(std::abs(std::log(0.93) - std::log(0.85)) / 2).epsilon(1e-12));

  // A ratio of a non-positive output is refused with the output's name.
  TruthResult bad = t0;
  bad.value[0] = 0;
  CHECK_THROWS_AS(corrected.add_training_point(x0, bad), InstabilityError);
  CHECK_THROWS_WITH(corrected.add_training_point(x0, bad), Contains("sag_max_m"));
}

TEST_CASE(
    "designer: the bias-corrected trust region ends at the truth's optimum for a model off by "
    "constant factors",
    "[designer]") {
  // The model is the synthetic full model; the truth sags 7 % less, loads the middle roll 3 %
  // less and has 20 % more bulk flexure resistance. On the model the sag limit holds the idler
  // spacing back; the corrected model is the truth times its noise after the first run, so the
  // loop must end at the truth's optimum: lT to 0.5 % (the corrected interval's half-width is
  // sqrt 2 that of the truth's own bounds, 1.4e-3 against 1e-3 in the sag, and the sag grows as
  // about lT^0.6 along the limit), the main resistance to 0.1 %.
  const DesignSettings s = rig_settings();
  const DesignProblem problem(s, rig_belt(), true);
  const double se = 5e-4;
  const designer_test::SyntheticModel model(se);
  const auto factor = biased_by(0.93, 0.97, 1.2);
  const designer_test::SyntheticModel truth_model(se, factor);
  // The model alone: 2 % or more off.
  const auto [truth_opt, model_opt] = optima_apart(problem, truth_model, model, 0.02);

  designer_test::SyntheticTruth truth(problem, se, factor);
  BiasCorrectedSurrogate corrected(problem, model);
  TrustRegionOptions tr;
  tr.max_rounds = 8;
  const FullModelCheck c = manage_design(problem, corrected, model_opt.x, truth, tr);
  INFO(c.trust_region_report);
  CHECK(c.truth_feasible);
  CHECK(c.inside_interval);
  CHECK(c.refits >= 1);
  CHECK(corrected.factors()[0] == Approx(0.93).epsilon(1e-9));
  CHECK(c.x[1] == Approx(truth_opt.x[1]).epsilon(1e-3));
  CHECK(c.x[0] == Approx(truth_opt.x[0]).epsilon(0.005));
  CHECK(c.truth_point.objective == Approx(truth_opt.objective).epsilon(0.001));
}
