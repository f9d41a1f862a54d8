// One writer per output (io::OutputLock, fullmodel/io/output_lock.hpp): a runs file, a study
// folder or a run's outputs in use by another process are refused with a message naming the
// holder; the lock file goes with the lock.
#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/io/output_lock.hpp"

namespace fs = std::filesystem;
using namespace beltlab;
using beltlab_test::scenes;
using beltlab_test::ScratchDir;
using beltlab_test::text_of;

TEST_CASE("an output lock refuses a second holder, naming the first, and goes with its lock file",
          "[io]") {
  const ScratchDir dir("beltlab_output_lock");
  const fs::path out = dir / "runs.h5";
  const fs::path lock_file = dir / ".runs.h5.lock";
  {
    const io::OutputLock first(out, "--runs");
    CHECK(first.file() == lock_file);
    CHECK(fs::exists(lock_file));
    // flock locks belong to open files: a second lock in this process conflicts as another
    // process's would.
    CHECK_THROWS_AS(io::OutputLock(out, "--runs"), OutputError);
    CHECK_THROWS_WITH(
        io::OutputLock(out, "--runs"),
        Catch::Contains("--runs '" + out.string() + "' is in use by another process") &&
            Catch::Contains("pid " + std::to_string(getpid()) + ":"));
  }
  CHECK(!fs::exists(lock_file));
  { const io::OutputLock again(out, "--runs"); }  // free again
  CHECK(dir.files().empty());

  // A folder, with or without its trailing slash, is locked beside it.
  CHECK(io::OutputLock::lock_file_of(dir / "study/") == dir / ".study.lock");
  CHECK(io::OutputLock::lock_file_of(dir / "study") == dir / ".study.lock");
  // No folder to hold the lock file: named.
  CHECK_THROWS_WITH(io::OutputLock(dir / "missing" / "x.h5", "--out"),
                    Catch::Contains("cannot create its lock file"));
}

namespace {

// Starts `first` (a beltlab command line, output in `first_log`), waits for its lock file, runs
// `second` and returns its exit code and output; then stops the first with SIGTERM and returns
// its exit code in first_code.
beltlab_test::CliResult second_while_first_runs(const std::string& first, const std::string& second,
                                                const fs::path& lock_file,
                                                const fs::path& first_log, int& first_code,
                                                pid_t& first_pid) {
  first_pid = beltlab_test::start_beltlab(first, first_log);
  REQUIRE(first_pid > 0);
  const bool locked = beltlab_test::wait_for([&] { return fs::exists(lock_file); });
  const auto r = beltlab_test::run_beltlab(second);
  kill(first_pid, SIGTERM);
  first_code = beltlab_test::wait_exit_code(first_pid);
  INFO(text_of(first_log));
  REQUIRE(locked);
  return r;
}

}  // namespace

TEST_CASE("two calibrations on one runs file: the second is refused, naming the first",
          "[io][cli][calibration]") {
  const ScratchDir dir("beltlab_lock_calibrate"), logs("beltlab_lock_calibrate_logs");
  const std::string config = std::string(BELTLAB_SOURCE_DIR) + "/tests/batch/mpi_calibration.toml";
  const std::string runs = (dir / "runs.h5").string();
  int first_code = 0;
  pid_t first = 0;
  const auto second =
      second_while_first_runs("calibrate " + config + " --json " + (dir / "a.json").string() +
                                  " --runs " + runs + " --quiet",
                              "calibrate " + config + " --json " + (dir / "b.json").string() +
                                  " --runs " + runs + " --quiet",
                              dir / ".runs.h5.lock", logs / "first.log", first_code, first);
  INFO(second.output);
  CHECK(second.code == 3);
  CHECK_THAT(second.output, Catch::Contains("--runs '" + runs + "' is in use by another process") &&
                                Catch::Contains("pid " + std::to_string(first) + ": "));
  CHECK(first_code == 6);  // stopped, its runs kept
  CHECK(!fs::exists(dir / "b.json"));
  CHECK(!fs::exists(dir / ".runs.h5.lock"));
  CHECK(!fs::exists(dir / ".a.json.lock"));
}

TEST_CASE("two studies into one folder: the second is refused, naming the first", "[io][cli]") {
  const ScratchDir dir("beltlab_lock_study"), logs("beltlab_lock_study_logs");
  // Two packings of 300 beads settling 1 s: the first study is still running when the second
  // starts.
  std::ofstream(dir / "packings.toml") << R"(
name = "lock_packing"
scene = "packing"
outputs = ["packing_fraction"]
[fixed]
"packing.box_size" = [0.04, 0.04, 0.1]
"packing.fill_top" = 0.08
"packing.particles" = 300
"packing.settle_time" = 1.0
"packing.measure_time" = 0.0
[[sweep]]
key = "pairs.0.friction"
name = "mu"
values = [0.3, 0.5]
)";
  const std::string study = "study " + (dir / "packings.toml").string() + " --out " +
                            (dir / "out").string() + " --threads 1 --no-plots --quiet";
  int first_code = 0;
  pid_t first = 0;
  const auto second = second_while_first_runs(study, study, dir / ".out.lock", logs / "first.log",
                                              first_code, first);
  INFO(second.output);
  CHECK(second.code == 3);
  CHECK_THAT(second.output, Catch::Contains("study folder (--out) '" + (dir / "out").string() +
                                            "' is in use by another process") &&
                                Catch::Contains("pid " + std::to_string(first) + ": "));
  CHECK(first_code == 6);
  CHECK(!fs::exists(dir / ".out.lock"));
}

TEST_CASE("two runs with one --out: the second is refused before it runs", "[io][cli]") {
  const ScratchDir dir("beltlab_lock_run"), logs("beltlab_lock_run_logs");
  // The default heap (3000 beads): still running when the second starts.
  const std::string run =
      "run " + scenes + "repose.toml --threads 1 --quiet --out " + (dir / "heap.h5").string();
  int first_code = 0;
  pid_t first = 0;
  const auto second = second_while_first_runs(run, run, dir / ".heap.h5.lock", logs / "first.log",
                                              first_code, first);
  INFO(second.output);
  CHECK(second.code == 3);
  CHECK_THAT(second.output, Catch::Contains("--out '" + (dir / "heap.h5").string() +
                                            "' is in use by another process") &&
                                Catch::Contains("pid " + std::to_string(first) + ": "));
  CHECK(first_code == 7);  // stopped without a restart file: nothing written
  CHECK(dir.files().empty());
}
