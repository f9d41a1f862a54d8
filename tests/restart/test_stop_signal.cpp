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

// No temporary file (".NAME.tmp-PID") and no lock file (".NAME.lock") among `files`.
bool no_temporary_files(const std::vector<std::string>& files) {
  for (const auto& f : files)
    if (f.find(".tmp-") != std::string::npos || f.find(".lock") != std::string::npos) return false;
  return true;
}

// Runs `args`, stops it with SIGTERM once `ready()`, and checks that it stopped with 6 and a
// message holding `says`; returns its output.
template <class Ready>
std::string stopped_with_6(const std::string& args, const fs::path& log, const Ready& ready,
                           const std::string& says) {
  const int code = beltlab_test::signal_when(args, log, ready, SIGTERM);
  const std::string out = text_of(log);
  INFO(out);
  REQUIRE(code == 6);
  CHECK_THAT(out, Catch::Contains(says));
  return out;
}

}  // namespace

TEST_CASE(
    "SIGTERM stops a run with --checkpoint at its next step with a restart file (exit 6); "
    "resumed, it gives the unbroken run's results bitwise",
    "[restart][cli][two_cores]") {
  const ScratchDir out("beltlab_stop_term"), logs("beltlab_stop_term_logs");
  REQUIRE(beltlab_test::shell(beltlab_test::kSmallHeapRun + " --out " + (out / "full.h5").string(),
                              logs / "full.log") == 0);
  const fs::path ckpt = out / "run.restart";
  // The first regular file at step 2000, then the signal: the stop's file is a later step.
  const std::string log = stopped_with_6(
      beltlab_test::kSmallHeapRun + " --out " + (out / "stopped.h5").string() +
          " --checkpoint-every 2000 " + "--checkpoint " + ckpt.string(),
      logs / "stopped.log", [&] { return fs::exists(ckpt); }, "stopped by SIGTERM at solver step");
  CHECK_THAT(log, Catch::Contains("restart file '" + ckpt.string() + "' written") &&
                      Catch::Contains("beltlab run --resume " + ckpt.string()));
  CHECK(io::read_restart_file(ckpt).step_count > 2000);
  // No results yet, no temporary file, no lock left.
  CHECK(out.files() == std::vector<std::string>{"full.h5", "run.restart"});

  REQUIRE(beltlab_test::shell("run --resume " + ckpt.string() + " --quiet", logs / "resume.log") ==
          0);
  CHECK(beltlab_test::same_hdf5(out / "full.h5", out / "stopped.h5", logs.path));
}

TEST_CASE("SIGINT stops a run without --checkpoint cleanly: exit 7, no file written or left",
          "[restart][cli][two_cores]") {
  const ScratchDir out("beltlab_stop_int"), logs("beltlab_stop_int_logs");
  // The default packing (5000 beads, minutes): still running when the signal comes, which is
  // once the lock files of --out and --json show that it is past its start (the handlers are
  // in).
  const int code = beltlab_test::signal_when(
      "run " + scenes + "packing.toml --threads 2 --quiet --out " + (out / "run.h5").string() +
          " --json " + (out / "run.json").string(),
      logs / "run.log", [&] { return out.files().size() == 2; }, SIGINT);
  INFO(text_of(logs / "run.log"));
  CHECK(code == 7);
  CHECK_THAT(text_of(logs / "run.log"),
             Catch::Contains("stopped by SIGINT") && Catch::Contains("nothing is written"));
  CHECK(out.files().empty());
}

TEST_CASE(
    "a study stopped by SIGTERM keeps its finished points whole (exit 6) and the same command "
    "continues from them",
    "[restart][cli][studies][two_cores]") {
  const ScratchDir dir("beltlab_stop_study"), logs("beltlab_stop_study_logs");
  // Four small packings, about a second each on one thread.
  beltlab_test::write_small_packing_study(dir / "packings.toml", "stop_packing", 0.5, 4);
  const fs::path out = dir / "out";
  const std::string study = "study " + (dir / "packings.toml").string() + " --out " + out.string() +
                            " --threads 1 --no-plots --quiet";
  const auto stored = [&] {
    std::vector<std::string> h5;
    if (fs::exists(out / "points"))
      for (const auto& e : fs::directory_iterator(out / "points"))
        if (e.path().extension() == ".h5") h5.push_back(e.path().filename().string());
    return h5;
  };
  stopped_with_6(
      study, logs / "stopped.log", [&] { return !stored().empty(); },
      "study stop_packing stopped by SIGTERM");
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
  INFO(text_of(logs / "again.log"));
  CHECK(stored().size() == 4);
  CHECK(fs::exists(out / "study.json"));
  CHECK_THAT(text_of(logs / "again.log"), Catch::Contains("stored"));
}

TEST_CASE(
    "a calibration stopped by SIGTERM keeps a whole runs file (exit 6) and the same command "
    "continues from it",
    "[restart][cli][calibration][two_cores]") {
  const ScratchDir dir("beltlab_stop_calibrate"), logs("beltlab_stop_calibrate_logs");
  // tests/batch's small calibration: 10 wall-friction runs of 60 beads, about half a second each.
  const std::string calibrate =
      "calibrate " + std::string(BELTLAB_SOURCE_DIR) + "/tests/batch/mpi_calibration.toml --json " +
      (dir / "cal.json").string() + " --runs " + (dir / "runs.h5").string() + " --quiet";
  const std::string log = stopped_with_6(
      calibrate, logs / "stopped.log", [&] { return fs::exists(dir / "runs.h5"); },
      "calibration stopped by SIGTERM");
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
