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

// Starts `first` (a beltlab command line), waits for `lock_file`, runs `second` and checks that
// it is refused (exit 3) with "OUTPUT is in use by another process" naming the first's pid; then
// stops the first with SIGTERM and returns its exit code.
int second_refused_while_first_runs(const std::string& first, const std::string& second,
                                    const fs::path& lock_file, const std::string& output,
                                    const fs::path& logs) {
  const pid_t pid = beltlab_test::start_beltlab(first, logs / "first.log");
  REQUIRE(pid > 0);
  const bool locked = beltlab_test::wait_for([&] { return fs::exists(lock_file); });
  const auto r = beltlab_test::run_beltlab(second);
  kill(pid, SIGTERM);
  const int first_code = beltlab_test::wait_exit_code(pid);
  INFO(text_of(logs / "first.log"));
  REQUIRE(locked);
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains(output + " is in use by another process") &&
                           Catch::Contains("pid " + std::to_string(pid) + ": "));
  CHECK(!fs::exists(lock_file));  // released by the stopped first
  return first_code;
}

}  // namespace

TEST_CASE("two calibrations on one runs file: the second is refused, naming the first",
          "[io][cli][calibration]") {
  const ScratchDir dir("beltlab_lock_calibrate"), logs("beltlab_lock_calibrate_logs");
  const std::string config = std::string(BELTLAB_SOURCE_DIR) + "/tests/batch/mpi_calibration.toml";
  const std::string runs = (dir / "runs.h5").string();
  const auto calibrate = [&](const char* json) {
    return "calibrate " + config + " --json " + (dir / json).string() + " --runs " + runs +
           " --quiet";
  };
  // 6: the first stopped, its runs kept.
  CHECK(second_refused_while_first_runs(calibrate("a.json"), calibrate("b.json"),
                                        dir / ".runs.h5.lock", "--runs '" + runs + "'",
                                        logs.path) == 6);
  CHECK(!fs::exists(dir / "b.json"));
  CHECK(!fs::exists(dir / ".a.json.lock"));
}

TEST_CASE("two studies into one folder: the second is refused, naming the first", "[io][cli]") {
  const ScratchDir dir("beltlab_lock_study"), logs("beltlab_lock_study_logs");
  // Two packings settling 1 s each: the first study is still running when the second starts.
  beltlab_test::write_small_packing_study(dir / "packings.toml", "lock_packing", 1.0, 2);
  const std::string study = "study " + (dir / "packings.toml").string() + " --out " +
                            (dir / "out").string() + " --threads 1 --no-plots --quiet";
  CHECK(second_refused_while_first_runs(study, study, dir / ".out.lock",
                                        "study folder (--out) '" + (dir / "out").string() + "'",
                                        logs.path) == 6);
}

TEST_CASE("two runs with one --out: the second is refused before it runs", "[io][cli]") {
  const ScratchDir dir("beltlab_lock_run"), logs("beltlab_lock_run_logs");
  // The default packing (5000 beads, minutes): still running when the second starts.
  const std::string run =
      "run " + scenes + "packing.toml --threads 1 --quiet --out " + (dir / "bed.h5").string();
  // 7: the first stopped without a restart file, nothing written.
  CHECK(second_refused_while_first_runs(run, run, dir / ".bed.h5.lock",
                                        "--out '" + (dir / "bed.h5").string() + "'",
                                        logs.path) == 7);
  CHECK(dir.files().empty());
}
