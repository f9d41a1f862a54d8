// `beltlab design` and `beltlab estimate --rom` through the binary: the main job's design file on
// a reduced model fitted in the test (the shipped plan's variables, ranges and base design), the
// report's keys, no result overwritten without --overwrite; bad input named with exit 2; an
// infeasible design space with exit 5; the full-model check on a tiny trough.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "rom/training_plan.hpp"
#include "tests/cli/cli_test_support.hpp"
#include "tests/designer/synthetic_rom.hpp"

using namespace beltlab;
using beltlab_test::fresh_dir;
using beltlab_test::run_beltlab;
using beltlab_test::text_of;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kSource = BELTLAB_SOURCE_DIR;
const std::string kDesign = kSource + "/data/designs/hettler_rig.toml";

/// A reduced model of the synthetic full model over the shipped plan's seven variables and
/// ranges, its base design `base`, written to dir/name. With the shipped plan's text and
/// fingerprint, it is a model "of that plan" (its full-model check finds the plan's scene).
fs::path write_rom(const fs::path& dir, const std::string& name,
                   const conveyor::ConveyorDesign& base) {
  const rom::TrainingPlan plan =
      rom::read_training_plan(kSource + "/data/rom/hettler_trough.plan.toml");
  std::vector<designer_test::SyntheticVariable> vars;
  for (const auto& v : plan.variables) vars.push_back({v.key, v.min, v.max, v.log_scale});
  rom::TrainingRuns runs = designer_test::synthetic_training(base, vars, 40, 0, 0.01, 3);
  runs.plan_name = plan.name;
  runs.plan_text = plan.text;
  runs.plan_fingerprint = plan.fingerprint();
  const fs::path file = dir / name;
  designer_test::fit_rom(runs).write(file);
  return file;
}

/// The shipped plan's base design: data/scenes/trough.toml (its design keys; the fidelity is not
/// a design key).
conveyor::ConveyorDesign plan_base() {
  return rom::read_training_plan(kSource + "/data/rom/hettler_trough.plan.toml").base;
}

}  // namespace

TEST_CASE("beltlab design: the main job's design file on a reduced model, its report once",
          "[designer][cli]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_design_main");
  const std::filesystem::path& dir = scratch_dir.path;
  const fs::path rom = write_rom(dir, "rom.h5", plan_base());
  const std::string out = (dir / "out").string();
  const auto r =
      run_beltlab("design " + kDesign + " --rom " + rom.string() + " --no-check --out " + out);
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Contains("optimum") && Contains("saved") && Contains("ACTIVE") &&
                           Contains("indentation") && Contains("Pareto-optimal"));
  const std::string json = text_of(dir / "out" / "design.json");
  for (const char* key :
       {"\"x\"", "\"objective\"", "\"breakdown\"", "\"constraints\"", "\"evaluations\"",
        "\"rounds\"", "\"wall_time_s\"", "\"full_model_check\"", "\"base_design\"", "\"pareto\"",
        "\"savings_percent\"", "\"multiplier\"", "\"unit\"", "\"indentation_N_per_m\""})
    CHECK_THAT(json, Contains(key));
  // The full model's sag (the ROM's, upper 95 %) is a constraint beside DIN 22101's.
  CHECK_THAT(json, Contains("full model's centre line"));
  CHECK(fs::exists(dir / "out" / "plots" / "pareto.png"));
  // No result is overwritten without --overwrite (exit 3), the report stays as it was.
  const auto again =
      run_beltlab("design " + kDesign + " --rom " + rom.string() + " --no-check --out " + out);
  CHECK(again.code == 3);
  CHECK(text_of(dir / "out" / "design.json") == json);
  const std::string j = (dir / "d.json").string();
  std::ofstream(j) << "keep";
  CHECK(run_beltlab("design " + kDesign + " --no-check --json " + j).code == 3);
  CHECK(text_of(j) == "keep");

  // beltlab estimate --rom: the ROM beside the baselines at the rig's point, the ranges.
  const auto e =
      run_beltlab("estimate " + kSource + "/data/rigs/hettler_rig.toml --rom " + rom.string());
  INFO(e.output);
  CHECK(e.code == 0);
  CHECK_THAT(e.output, Contains("reduced model") && Contains("ROM 95 % interval") &&
                           Contains("within the training ranges"));
  const auto far = run_beltlab("estimate " + kSource + "/data/rigs/hettler_rig.toml --rom " +
                               rom.string() + " --set trough.idler_spacing=2.5");
  CHECK(far.code == 0);
  CHECK_THAT(far.output,
             Contains("OUTSIDE the training ranges") && Contains("trough.idler_spacing = 2.5"));
}

TEST_CASE("beltlab design: bad input is named with exit 2, an infeasible space with exit 5",
          "[designer][cli]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_design_bad");
  const std::filesystem::path& dir = scratch_dir.path;
  const fs::path rom = write_rom(dir, "rom.h5", plan_base());
  const std::string base = "design " + kDesign + " --no-check ";
  const std::string with_rom = base + "--rom " + rom.string() + " ";
  // An unknown key.
  auto r = run_beltlab(base + "--set objective.price=1");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Contains("objective.price"));
  // Bounds reversed.
  r = run_beltlab(base +
                  "--set variables.idler_spacing.min=1.5 --set variables.idler_spacing.max=1.0");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Contains("variables.idler_spacing") && Contains("must be below"));
  // A free variable beyond the ROM's training range, a held one outside it.
  r = run_beltlab(with_rom + "--set variables.idler_spacing.max=2.5");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Contains("variables.idler_spacing") && Contains("training range [0.8, 2]"));
  r = run_beltlab(with_rom + "--set belt.speed=7");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Contains("belt.speed") && Contains("training range [1, 6]"));
  // A ROM of another conveyor (troughing angle 30 deg), and a file that is no ROM.
  conveyor::ConveyorDesign other = plan_base();
  other.station.troughing_angle_deg = 30;
  const fs::path other_rom = write_rom(dir, "other.h5", other);
  r = run_beltlab(base + "--rom " + other_rom.string());
  CHECK(r.code == 2);
  CHECK_THAT(r.output,
             Contains("trained on another conveyor") && Contains("trough.troughing_angle = 36"));
  const fs::path runs = dir / "runs.h5";
  rom::write_training_runs(designer_test::synthetic_training(
                               plan_base(), {{"trough.pretension", 5e3, 3e4}}, 4, 0, 0.01, 1),
                           runs);
  r = run_beltlab(base + "--rom " + runs.string());
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Contains("beltlab-training-1"));
  // --runs cannot go with the quick check's other fidelity.
  r = run_beltlab("design " + kDesign + " --rom " + rom.string() + " --quick --runs " +
                  runs.string() + " --out " + (dir / "o").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Contains("--quick"));
  // No design holds a sag ratio of 0.002: reported, naming the constraint (exit 5).
  r = run_beltlab(base +
                  "--set constraints.sag_ratio_max=0.002 --set belt_choice.kind=\"continuous\" "
                  "--set pareto.points=0");
  CHECK(r.code == 5);
  CHECK_THAT(r.output, Contains("NO FEASIBLE DESIGN") && Contains("sag ratio, DIN 22101"));
}

TEST_CASE("beltlab design: the optimum checked by a full-model run (tiny trough)",
          "[designer][cli]") {
  // The analytic baselines' optimum run in the tiny trough of the ROM's tests (40 mm grains,
  // 35 ms): the machinery of the check, not a physical verification.
  const beltlab_test::ScratchDir scratch_dir("beltlab_design_check");
  const std::filesystem::path& dir = scratch_dir.path;
  const std::string json = (dir / "d.json").string();
  const auto r = run_beltlab("design " + kDesign + " --json " + json +
                             " --set belt_choice.kind=\"continuous\" --set pareto.points=0" +
                             " --set check.template=\"" + kSource +
                             "/tests/rom/tiny_trough.toml\" --threads 1");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Contains("full-model check (verification, the template's own"));
  const std::string report = text_of(json);
  CHECK_THAT(report, Contains("\"full_model\"") && Contains("\"std_error\"") &&
                         Contains("\"inside_interval\"") &&
                         Contains("\"kind\" : \"verification\""));
  // The design the check ends on names its variables with units (the JSON's keys are sorted:
  // the check's next key after full_model_design is inside_interval).
  const auto from = report.find("\"full_model_design\"");
  REQUIRE(from != std::string::npos);
  const std::string design = report.substr(from, report.find("\"inside_interval\"", from) - from);
  CHECK_THAT(design, Contains("\"idler_spacing\"") && Contains("\"trough.pretension\"") &&
                         Contains("\"unit\" : \"m\""));
}

TEST_CASE("beltlab design: a full-model check that stops unstable saves its state in --out",
          "[designer][cli]") {
  // The check of the test above in a copy of the tiny trough whose overlap guard (1e-7 R*,
  // checked every step) stops the run at its bulk's first contacts: exit 4, the run's DEM state
  // in --out under the check run's name, nothing in the working folder.
  const beltlab_test::ScratchDir scratch_dir("beltlab_design_check_unstable");
  const std::filesystem::path& dir = scratch_dir.path;
  std::filesystem::copy_file(kSource + "/tests/rom/tiny_trough.toml", dir / "tiny_trough.toml");
  std::ofstream(dir / "tiny_trough.toml", std::ios::app)
      << "\n[dem]\nmax_overlap_ratio = 1e-7\nguard_every = 1\n";
  const auto r = beltlab_test::run_beltlab_as(
      "cd " + dir.string() + " &&",
      "design " + kDesign +
          " --out out --set belt_choice.kind=\"continuous\" --set pareto.points=0"
          " --set check.template=\"" +
          (dir / "tiny_trough.toml").string() + "\" --threads 1");
  INFO(r.output);
  CHECK(r.code == 4);
  const auto state = dir / "out" / "full_model_run0_dem_state.csv";
  CHECK(std::filesystem::exists(state));
  CHECK_THAT(r.output, Contains(state.string()));
  CHECK(!std::filesystem::exists(dir / "dem_failure_state.csv"));
}
