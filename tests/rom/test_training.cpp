// The training runs: plan files checked key by key, a killed training resumed to the same runs
// file as an unbroken one, a runs file of another plan refused.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/result_schema.hpp"
#include "rom/output_baselines.hpp"
#include "rom/training_plan.hpp"
#include "rom/training_runs.hpp"
#include "tests/cli/cli_test_support.hpp"

using namespace beltlab;
using beltlab_test::fresh_dir;
using beltlab_test::run_beltlab;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const fs::path kRomTests = fs::path(BELTLAB_SOURCE_DIR) / "tests" / "rom";

/// A copy of the tiny plan in `dir` (with its template) with `replace` -> `by` in its text.
fs::path plan_with(const fs::path& dir, const std::string& replace, const std::string& by) {
  fs::copy_file(kRomTests / "tiny_trough.toml", dir / "tiny_trough.toml",
                fs::copy_options::overwrite_existing);
  std::string text = beltlab_test::text_of(kRomTests / "tiny_plan.toml");
  if (!replace.empty()) {
    const auto at = text.find(replace);
    REQUIRE(at != std::string::npos);
    text.replace(at, replace.size(), by);
  }
  const fs::path p = dir / "plan.toml";
  std::ofstream(p) << text;
  return p;
}

std::string refusal(const fs::path& dir, const std::string& replace, const std::string& by) {
  try {
    rom::read_training_plan(plan_with(dir, replace, by));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("a training plan is checked key by key", "[rom]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_plan_checks");
  const std::filesystem::path& dir = scratch_dir.path;
  const rom::TrainingPlan ok = rom::read_training_plan(plan_with(dir, "", ""));
  CHECK(ok.variables.size() == 2);
  CHECK(ok.training_points().size() == 3);
  CHECK(ok.heldout_points().size() == 1);
  // Every point lies in its variable's range.
  for (const auto& p : ok.training_points())
    for (size_t i = 0; i < p.size(); ++i) {
      CHECK(p[i] >= ok.variables[i].min);
      CHECK(p[i] <= ok.variables[i].max);
    }
  CHECK_THAT(refusal(dir, "runs = 3", "runs = 3\nbudget = 4"), Contains("unknown key 'budget'"));
  CHECK_THAT(refusal(dir, "min = 8000.0", "min = 13000.0"),
             Contains("reversed or empty range") && Contains("trough.pretension"));
  CHECK_THAT(refusal(dir, "runs = 3", "runs = 1"), Contains("runs = 1") && Contains("at least 2"));
  CHECK_THAT(refusal(dir, "runs = 3\nheldout_runs = 1", "runs = 0\nheldout_runs = 0"),
             Contains("a plan without runs"));
  CHECK_THAT(refusal(dir, "[variables.\"belt.speed\"]", "[variables.\"belt.rated_tension\"]"),
             Contains("design-only key"));
  CHECK_THAT(refusal(dir, "[variables.\"belt.speed\"]", "[variables.\"station.idler_spacing\"]"),
             Contains("not a design key"));
  CHECK_THAT(refusal(dir, "template = \"tiny_trough.toml\"", "template = \"nowhere.toml\""),
             Contains("no such file"));
  CHECK_THAT(refusal(dir, "sampling = \"sobol\"", "sampling = \"grid\""), Contains("\"lhs\""));
  fs::remove_all(dir);
}

TEST_CASE("a training run that stops unstable saves its state beside the runs file, by its name",
          "[rom]") {
  // The tiny plan's trough with an overlap guard of 1e-5 R*, checked every step: its runs stop
  // at the bulk's first firm contacts (a resting contact of these grains overlaps about
  // 1e-3 R*), a few hundred steps after insertion (measured: 3 of the 4). Every failed run's DEM
  // state must be at <runs file's stem>_run<index>_dem_state.csv, named in its error, a run that
  // did not fail must have none, and nothing may go to the working folder.
  const beltlab_test::ScratchDir scratch_dir("beltlab_train_failed");
  const fs::path& dir = scratch_dir.path;
  const fs::path plan = plan_with(dir, "", "");
  std::ofstream(dir / "tiny_trough.toml", std::ios::app)
      << "\n[dem]\nmax_overlap_ratio = 1e-5\nguard_every = 1\n";
  const auto r = beltlab_test::run_beltlab_as("cd " + dir.string() + " &&",
                                              "train plan.toml --out t.h5 --quiet");
  INFO(r.output);
  CHECK(r.code == 5);  // the file holds failed runs
  const rom::TrainingRuns runs = rom::read_training_runs(dir / "t.h5");
  REQUIRE(runs.runs.size() == 4);
  int failed = 0;
  for (const auto& run : runs.runs) {
    INFO("run " << run.index << ": " << run.error);
    const fs::path state = dir / ("t_run" + std::to_string(run.index) + "_dem_state.csv");
    CHECK(fs::exists(state) == run.failed);
    if (run.failed) CHECK_THAT(run.error, Catch::Contains(state.string()));
    failed += run.failed ? 1 : 0;
  }
  CHECK(failed >= 2);  // several failures, so that one overwriting another would show
  CHECK(!fs::exists(dir / "dem_failure_state.csv"));
  CHECK(!fs::exists(dir / "fem_failure_state.csv"));
}

TEST_CASE("a killed training resumes to the runs file of an unbroken one", "[rom][restart]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_train_resume");
  const std::filesystem::path& dir = scratch_dir.path;
  const fs::path plan = plan_with(dir, "", "");
  // The unbroken training.
  const auto full = run_beltlab("train " + plan.string() + " --out " + (dir / "full.h5").string());
  REQUIRE(full.code == 0);
  // The same, killed by SIGKILL once its file holds a first run, then resumed.
  const fs::path killed = dir / "killed.h5";
  const pid_t child = ::fork();
  if (child == 0) {
    ::execl(BELTLAB_BINARY, BELTLAB_BINARY, "train", plan.c_str(), "--out", killed.c_str(),
            "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  size_t runs_before_kill = 0;
  for (int i = 0; i < 6000 && runs_before_kill == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fs::exists(killed)) runs_before_kill = rom::read_training_runs(killed).runs.size();
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(runs_before_kill >= 1);
  const auto resumed =
      run_beltlab("train " + plan.string() + " --out " + killed.string() + " --quiet");
  REQUIRE(resumed.code == 0);
  const rom::TrainingRuns a = rom::read_training_runs(dir / "full.h5");
  const rom::TrainingRuns b = rom::read_training_runs(killed);
  REQUIRE(a.runs.size() == 4);
  REQUIRE(b.runs.size() == a.runs.size());
  for (size_t i = 0; i < a.runs.size(); ++i) {
    INFO("run " << i);
    CHECK(b.runs[i].seed == a.runs[i].seed);
    CHECK(b.runs[i].x == a.runs[i].x);
    // Every output to the bit (NaN where neither gave one): the same scene, seed and threads.
    for (size_t j = 0; j < a.outputs.size(); ++j) {
      INFO(a.outputs[j]);
      const double x = a.runs[i].value[j], y = b.runs[i].value[j];
      CHECK(((std::isnan(x) && std::isnan(y)) || x == y));
    }
  }
  // Stopped by SIGTERM (a scheduler's notice) once its file holds a first run: exit 6, every
  // stored run whole; a second training on the same file meanwhile is refused (the lock); the
  // same command then completes it to the unbroken runs.
  const fs::path stopped = dir / "stopped.h5";
  const std::string stop_args = "train " + plan.string() + " --out " + stopped.string();
  bool second_refused = false;
  const int stop_code = beltlab_test::signal_when(
      stop_args, dir / "stopped.log",
      [&] {
        if (!fs::exists(stopped) || rom::read_training_runs(stopped).runs.empty()) return false;
        const auto second = run_beltlab(stop_args + " --quiet");
        second_refused =
            second.code == 3 && second.output.find(".stopped.h5.lock") != std::string::npos;
        return true;
      },
      SIGTERM);
  CHECK(stop_code == 6);
  CHECK(second_refused);
  CHECK_THAT(beltlab_test::text_of(dir / "stopped.log"), Contains("training stopped by SIGTERM"));
  REQUIRE(run_beltlab(stop_args + " --quiet").code == 0);
  const rom::TrainingRuns c = rom::read_training_runs(stopped);
  REQUIRE(c.runs.size() == a.runs.size());
  for (size_t i = 0; i < a.runs.size(); ++i)
    for (size_t j = 0; j < a.outputs.size(); ++j) {
      const double x = a.runs[i].value[j], y = c.runs[i].value[j];
      CHECK(((std::isnan(x) && std::isnan(y)) || x == y));
    }
  // Another plan on the same file is refused, naming both.
  const fs::path other = plan_with(dir, "seed = 7", "seed = 8");
  const auto refused =
      run_beltlab("train " + other.string() + " --out " + killed.string() + " --quiet");
  CHECK(refused.code == 2);
  CHECK_THAT(refused.output, Contains("holds the runs of plan 'tiny'") && Contains("--overwrite"));
  // A smaller plan (2 training runs, whose Sobol' points are the first 2 of the 3) reuses them
  // from the unbroken file, to the bit; its held-out run is another point, so it runs.
  const fs::path smaller = plan_with(dir, "runs = 3", "runs = 2");
  const fs::path reused = dir / "reused.h5";
  const auto r = run_beltlab("train " + smaller.string() + " --out " + reused.string() +
                             " --reuse " + (dir / "full.h5").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Contains("(2 of them from"));
  const rom::TrainingRuns d = rom::read_training_runs(reused);
  REQUIRE(d.runs.size() == 3);
  for (size_t i = 0; i < 2; ++i) {
    CHECK(d.runs[i].x == a.runs[i].x);
    for (size_t j = 0; j < a.outputs.size(); ++j) {
      const double x = a.runs[i].value[j], y = d.runs[i].value[j];
      CHECK(((std::isnan(x) && std::isnan(y)) || x == y));
    }
    CHECK(d.runs[i].kind == "train");
  }
  CHECK(d.runs[2].kind == "heldout");
  CHECK(d.runs[2].x != a.runs[2].x);
  // A file of an older beltlab whose trough declared fewer results resumes with its outputs; one
  // holding an output the trough does not declare is refused, naming it.
  rom::TrainingRuns older = a;
  older.outputs.pop_back();
  older.output_units.pop_back();
  for (auto& run : older.runs) {
    run.value.pop_back();
    run.std_error.pop_back();
  }
  const fs::path plan3 = plan_with(dir, "", "");
  rom::write_training_runs(older, dir / "older.h5");
  const auto resumed_older =
      run_beltlab("train " + plan3.string() + " --out " + (dir / "older.h5").string() + " --quiet");
  CHECK(resumed_older.code == 0);
  CHECK(rom::read_training_runs(dir / "older.h5").outputs == older.outputs);
  older.outputs.back() = "no_such_result_N";
  rom::write_training_runs(older, dir / "foreign.h5");
  const auto foreign = run_beltlab("train " + plan3.string() + " --out " +
                                   (dir / "foreign.h5").string() + " --quiet");
  CHECK(foreign.code == 2);
  CHECK_THAT(foreign.output, Contains("no_such_result_N"));
  // A run stored as failed is kept on resume, and run again with --retry-failed (after a fix of
  // the full model): then it is the unbroken run, to the bit.
  rom::TrainingRuns with_failed = a;
  with_failed.runs[1].failed = true;
  with_failed.runs[1].error = "a stand-in failure";
  with_failed.runs[1].value.assign(a.outputs.size(), NAN);
  rom::write_training_runs(with_failed, dir / "failed.h5");
  // Exit 5: the file holds a failed run.
  REQUIRE(
      run_beltlab("train " + plan3.string() + " --out " + (dir / "failed.h5").string() + " --quiet")
          .code == 5);
  CHECK(rom::read_training_runs(dir / "failed.h5").runs[1].failed);
  REQUIRE(run_beltlab("train " + plan3.string() + " --out " + (dir / "failed.h5").string() +
                      " --retry-failed --quiet")
              .code == 0);
  const rom::TrainingRuns retried = rom::read_training_runs(dir / "failed.h5");
  REQUIRE(retried.runs.size() == a.runs.size());
  CHECK_FALSE(retried.runs[1].failed);
  for (size_t j = 0; j < a.outputs.size(); ++j) {
    const double x = a.runs[1].value[j], y = retried.runs[1].value[j];
    CHECK(((std::isnan(x) && std::isnan(y)) || x == y));
  }
  // Runs of other threads (another fidelity of the same scene) are refused, naming the file.
  const fs::path threads = plan_with(dir, "threads = 1", "threads = 2");
  const auto refused_reuse =
      run_beltlab("train " + threads.string() + " --out " + (dir / "t.h5").string() + " --reuse " +
                  (dir / "full.h5").string() + " --quiet");
  CHECK(refused_reuse.code == 2);
  CHECK_THAT(refused_reuse.output, Contains("--reuse") && Contains("are not this plan's"));
  fs::remove_all(dir);
}

TEST_CASE("every output the reduced model fits carries the trough's standard error", "[rom]") {
  // The fit takes each run's standard error as its known noise (docs/rom.md): an output whose
  // declaration lacks its error key would be read without one, and its noise left to the
  // nugget. The key follows std_error_key_of (the unit suffix last).
  const io::ResultSchema& declared = fullmodel::scene_results("trough");
  for (const auto& o : rom::modelled_outputs()) {
    INFO(o.name);
    const io::ResultSpec* spec = declared.find(o.name);
    REQUIRE(spec != nullptr);
    CHECK(spec->std_error_key == io::std_error_key_of(o.name));
    CHECK(declared.find(spec->std_error_key) != nullptr);
  }
}
