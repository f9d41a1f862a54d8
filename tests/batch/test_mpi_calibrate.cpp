// `beltlab calibrate` under `mpirun -np 2` against the same command run serially: the report,
// the runs file and every run record must be equal apart from timings and clocks
// (scripts/compare_results.py says exactly what it compares); and an MPI calibration killed
// part-way restarts without redoing the runs it stored. Skipped when beltlab was built without
// MPI or mpirun is not installed.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "calibration/run_store.hpp"
#include "tests/batch/mpi_test_support.hpp"

namespace fs = std::filesystem;
using beltlab::test::mpirun;
using beltlab::test::read_text;
using beltlab::test::sh;

namespace {

const std::string source = BELTLAB_SOURCE_DIR;
const std::string config = source + "/tests/batch/mpi_calibration.toml";

std::string calibrate_in(const fs::path& dir, const std::string& launcher) {
  return beltlab::test::beltlab_in(dir, launcher,
                                   "calibrate " + config + " --json report.json --overwrite");
}

long long json_count(const fs::path& report, const std::string& key) {
  const std::string text = read_text(report);
  const auto at = text.find("\"" + key + "\"");
  if (at == std::string::npos) return -1;
  return std::atoll(text.c_str() + text.find(':', at) + 1);
}

size_t stored_runs(const fs::path& dir) {
  if (!fs::exists(dir / "report_runs.h5")) return 0;
  try {
    beltlab::calibration::RunStore store(dir / "report_runs.h5", {"mu_r", "mu_w"}, false);
    return store.runs().size();
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

TEST_CASE("calibrate under mpirun -np 2 leaves the files of a serial run and restarts",
          "[mpi][two_cores]") {
  if (const std::string why = beltlab::test::mpi_unavailable(); !why.empty()) {
    WARN(why + ": skipped");
    return;
  }
  const fs::path root =
      fs::temp_directory_path() / ("beltlab_mpi_test_" + std::to_string(getpid()));
  fs::remove_all(root);
  for (const char* d : {"serial", "mpi", "killed"}) fs::create_directories(root / d);

  const int serial = sh(calibrate_in(root / "serial", ""));
  INFO(read_text(root / "serial" / "log"));
  REQUIRE((serial == 0 || serial == 5));
  const int parallel = sh(calibrate_in(root / "mpi", mpirun()));
  INFO(read_text(root / "mpi" / "log"));
  REQUIRE(parallel == serial);
  CHECK(json_count(root / "mpi" / "report.json", "dem_runs_new") == 10);

  const auto same = [&](const fs::path& a, const fs::path& b) {
    return beltlab::test::same_results(a, b, root / "compare.log");
  };
  for (const char* f : {"report.json", "report_runs.h5", "report_runs"}) {
    INFO(f << ": " << read_text(root / "compare.log"));
    CHECK(same(root / "serial" / f, root / "mpi" / f));
  }

  // Rerun on the same store: every run is reused, nothing runs, the report is the same.
  REQUIRE(sh(calibrate_in(root / "mpi", mpirun())) == serial);
  CHECK(json_count(root / "mpi" / "report.json", "dem_runs_new") == 0);
  CHECK(json_count(root / "mpi" / "report.json", "dem_runs_reused") == 10);

  // Kill an MPI calibration once it has stored 3 runs (SIGKILL to mpirun and its ranks, one
  // process group: with SIGTERM mpirun let the ranks run on, and at 0.15 s a run the calibration
  // sometimes finished all 10 before it stopped), then restart it: the stored runs are reused,
  // and the files end up equal to the serial ones.
  const fs::path killed = root / "killed";
  const std::string command = "cd " + killed.string() + " && exec " + mpirun() + BELTLAB_BINARY +
                              " calibrate " + config + " --json report.json > log 2>&1";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (stored_runs(killed) < 3 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // The ranks are mpirun's children but may sit in their own process group; orphaned, they
  // abort once they notice mpirun is gone, and rank 0 may store one more run before that:
  // count once the store has stopped changing.
  size_t before = stored_runs(killed);
  for (int quiet = 0; quiet < 3;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const size_t now = stored_runs(killed);
    quiet = now == before ? quiet + 1 : 0;
    before = now;
  }
  CHECK(before >= 3);
  CHECK(before < 10);
  CHECK_FALSE(fs::exists(killed / "report.json"));
  REQUIRE(sh(calibrate_in(killed, mpirun())) == serial);
  CHECK(json_count(killed / "report.json", "dem_runs_reused") == static_cast<long long>(before));
  CHECK(json_count(killed / "report.json", "dem_runs_new") == 10 - static_cast<long long>(before));
  for (const char* f : {"report_runs.h5", "report_runs"}) {
    INFO(f << ": " << read_text(root / "compare.log"));
    CHECK(same(root / "serial" / f, killed / f));
  }
  fs::remove_all(root);
}
