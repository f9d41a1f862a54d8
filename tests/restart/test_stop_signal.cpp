// Stop requests (core/stop_request.hpp, docs/restart.md "Stopping a run"): SIGTERM or SIGINT
// stops a run at its next safe step. With --checkpoint it writes a restart file there and exits
// with 6, and `run --resume` continues it to the unbroken run's results; without, it exits with
// 7 and leaves no file. A calibration or a study keeps the runs done (exit 6) and the same
// command continues from them. Real signals sent to the beltlab binary.
#include <signal.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "calibration/run_store.hpp"
#include "fullmodel/io/run_reader.hpp"
#include "restart_test_support.hpp"

namespace fs = std::filesystem;
using namespace beltlab;
using beltlab_test::scenes;
using beltlab_test::ScratchDir;
using beltlab_test::text_of;

namespace {

// A small heap (as the [restart] kill test): 300 beads, fill 0.04 s, lift at 0.1 m/s, heap up to
// 0.2 s; a few seconds per run at two threads.
const std::string kSmallHeap =
    "run " + scenes +
    "repose.toml --set repose.particles=300 --set repose.cylinder_radius=0.012 "
    "--set repose.cylinder_height=0.05 --set repose.settle_time=0.04 "
    "--set repose.lift_speed=0.1 --set repose.heap_settle_time=0.2 --threads 2 --quiet";

// No temporary file (".NAME.tmp-PID") and no lock file (".NAME.lock") in `files`.
bool no_temporary_files(const std::vector<std::string>& files) {
  for (const auto& f : files)
    if (f.find(".tmp-") != std::string::npos || f.find(".lock") != std::string::npos) return false;
  return true;
}

}  // namespace

TEST_CASE(
    "SIGTERM stops a run with --checkpoint at its next step with a restart file (exit 6); "
    "resumed, it gives the unbroken run's results bitwise",
    "[restart][cli]") {
  const ScratchDir out("beltlab_stop_term"), logs("beltlab_stop_term_logs");
  REQUIRE(beltlab_test::shell(kSmallHeap + " --out " + (out / "full.h5").string(),
                              logs / "full.log") == 0);
  const fs::path ckpt = out / "run.restart";
  const pid_t pid =
      beltlab_test::start_beltlab(kSmallHeap + " --out " + (out / "stopped.h5").string() +
                                      " --checkpoint-every 2000 " + "--checkpoint " + ckpt.string(),
                                  logs / "stopped.log");
  REQUIRE(pid > 0);
  // The first regular file at step 2000, then the signal: the stop's file is a later step.
  REQUIRE(beltlab_test::wait_for([&] { return fs::exists(ckpt); }));
  REQUIRE(kill(pid, SIGTERM) == 0);
  const int code = beltlab_test::wait_exit_code(pid);
  const std::string log = text_of(logs / "stopped.log");
  INFO(log);
  REQUIRE(code == 6);
  CHECK_THAT(log, Catch::Contains("stopped by SIGTERM at solver step") &&
                      Catch::Contains("restart file '" + ckpt.string() + "' written") &&
                      Catch::Contains("beltlab run --resume " + ckpt.string()));
  const auto stopped_at = io::read_restart_file(ckpt).step_count;
  CHECK(stopped_at > 2000);
  // No results yet, no temporary file, no lock left.
  CHECK(out.files() == std::vector<std::string>{"full.h5", "run.restart"});

  REQUIRE(beltlab_test::shell("run --resume " + ckpt.string() + " --quiet", logs / "resume.log") ==
          0);
  CHECK(beltlab_test::same_hdf5(out / "full.h5", out / "stopped.h5", logs.path));
}

TEST_CASE("SIGINT stops a run without --checkpoint cleanly: exit 7, no file written or left",
          "[restart][cli]") {
  const ScratchDir out("beltlab_stop_int"), logs("beltlab_stop_int_logs");
  // The default heap (3000 beads, tens of seconds): still running when the signal comes.
  const pid_t pid = beltlab_test::start_beltlab(
      "run " + scenes + "repose.toml --threads 2 --quiet --out " + (out / "run.h5").string() +
          " --json " + (out / "run.json").string(),
      logs / "run.log");
  REQUIRE(pid > 0);
  // The lock files of --out and --json show that it is past its start (the handlers are in).
  REQUIRE(beltlab_test::wait_for([&] { return out.files().size() == 2; }));
  REQUIRE(kill(pid, SIGINT) == 0);
  const int code = beltlab_test::wait_exit_code(pid);
  INFO(text_of(logs / "run.log"));
  CHECK(code == 7);
  CHECK_THAT(text_of(logs / "run.log"),
             Catch::Contains("stopped by SIGINT") && Catch::Contains("nothing is written"));
  CHECK(out.files().empty());
}

TEST_CASE(
    "a study stopped by SIGTERM keeps its finished points whole (exit 6) and the same command "
    "continues from them",
    "[restart][cli][studies]") {
  const ScratchDir dir("beltlab_stop_study"), logs("beltlab_stop_study_logs");
  // Four small packings (300 beads settling 0.5 s): about a second each on one thread.
  std::ofstream(dir / "packings.toml") << R"(
name = "stop_packing"
scene = "packing"
outputs = ["packing_fraction"]
[fixed]
"packing.box_size" = [0.04, 0.04, 0.1]
"packing.fill_top" = 0.08
"packing.particles" = 300
"packing.settle_time" = 0.5
"packing.measure_time" = 0.0
[[sweep]]
key = "pairs.0.friction"
name = "mu"
values = [0.2, 0.3, 0.4, 0.5]
)";
  const fs::path out = dir / "out";
  const std::string study = "study " + (dir / "packings.toml").string() + " --out " + out.string() +
                            " --threads 1 --no-plots --quiet";
  const pid_t pid = beltlab_test::start_beltlab(study, logs / "stopped.log");
  REQUIRE(pid > 0);
  const auto stored = [&] {
    std::vector<std::string> h5;
    if (fs::exists(out / "points"))
      for (const auto& e : fs::directory_iterator(out / "points"))
        if (e.path().extension() == ".h5") h5.push_back(e.path().filename().string());
    return h5;
  };
  REQUIRE(beltlab_test::wait_for([&] { return !stored().empty(); }));
  REQUIRE(kill(pid, SIGTERM) == 0);
  const int code = beltlab_test::wait_exit_code(pid);
  const std::string log = text_of(logs / "stopped.log");
  INFO(log);
  REQUIRE(code == 6);
  CHECK_THAT(log, Catch::Contains("study stop_packing stopped by SIGTERM") &&
                      Catch::Contains("the same command continues"));
  // The points written are whole files; nothing half-written, no table yet.
  const auto kept = stored();
  CHECK(kept.size() < 4);
  for (const auto& f : kept) CHECK_NOTHROW(io::read_hdf5(out / "points" / f));
  std::vector<std::string> points;
  for (const auto& e : fs::directory_iterator(out / "points"))
    points.push_back(e.path().filename().string());
  CHECK(no_temporary_files(points));
  CHECK(!fs::exists(out / "study.json"));
  CHECK(no_temporary_files(dir.files()));

  // The same command: the stored points are reused, the others run.
  REQUIRE(beltlab_test::shell(study, logs / "again.log") == 0);
  const std::string again = text_of(logs / "again.log");
  INFO(again);
  CHECK(stored().size() == 4);
  CHECK(fs::exists(out / "study.json"));
  CHECK_THAT(again, Catch::Contains("stored"));
}

TEST_CASE(
    "a calibration stopped by SIGTERM keeps a whole runs file (exit 6) and the same command "
    "continues from it",
    "[restart][cli][calibration]") {
  const ScratchDir dir("beltlab_stop_calibrate"), logs("beltlab_stop_calibrate_logs");
  // tests/batch's small calibration: 10 wall-friction runs of 60 beads, about half a second each.
  const std::string calibrate =
      "calibrate " + std::string(BELTLAB_SOURCE_DIR) + "/tests/batch/mpi_calibration.toml --json " +
      (dir / "cal.json").string() + " --runs " + (dir / "runs.h5").string() + " --quiet";
  const pid_t pid = beltlab_test::start_beltlab(calibrate, logs / "stopped.log");
  REQUIRE(pid > 0);
  REQUIRE(beltlab_test::wait_for([&] { return fs::exists(dir / "runs.h5"); }));
  REQUIRE(kill(pid, SIGTERM) == 0);
  const int code = beltlab_test::wait_exit_code(pid);
  const std::string log = text_of(logs / "stopped.log");
  INFO(log);
  REQUIRE(code == 6);
  CHECK_THAT(log, Catch::Contains("calibration stopped by SIGTERM") &&
                      Catch::Contains("the same command continues"));
  // The runs file reads whole and holds only finished runs; no report yet, nothing temporary.
  const calibration::RunStore store(dir / "runs.h5", {"mu_r", "mu_w"}, false);
  const size_t runs = store.runs().size();
  CHECK(runs >= 1);
  CHECK(runs < 10);
  CHECK_THAT(log, Catch::Contains("the " + std::to_string(runs) + " DEM runs done are stored"));
  CHECK(!fs::exists(dir / "cal.json"));
  CHECK(no_temporary_files(dir.files()));

  // 0 converged, 5 the budget spent first (this small calibration's targets are not its point):
  // either way a finished calibration with its report.
  const int again = beltlab_test::shell(calibrate, logs / "again.log");
  INFO(text_of(logs / "again.log"));
  CHECK((again == 0 || again == 5));
  CHECK(fs::exists(dir / "cal.json"));
  CHECK(calibration::RunStore(dir / "runs.h5", {"mu_r", "mu_w"}, false).runs().size() == 10);
}
