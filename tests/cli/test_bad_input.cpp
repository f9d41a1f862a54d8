// Bad input that the other tests do not cover: truncated HDF5 files, output
// folders that cannot be written, particles larger than the repose cylinder. (An output path
// that exists is refused without --overwrite: test_cli.cpp and io/test_output_files.cpp.)
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibration/run_store.hpp"
#include "cli_test_support.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace {

using beltlab_test::fresh_dir;
using beltlab_test::scenes;
beltlab_test::CliResult run(const std::string& args) {
  return beltlab_test::run_beltlab(args);
}
const std::string short_impact = scenes + "impact.toml --set impact.duration=5e-5 --quiet";

// The first half of `from`, as a file cut off by a crash or a full disk.
void truncate_copy(const fs::path& from, const fs::path& to) {
  std::ifstream is(from, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  const std::string bytes = ss.str();
  std::ofstream(to, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
}

}  // namespace

TEST_CASE("fit-repose refuses a truncated HDF5 results file with a message", "[cli][bad_input]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_bad_h5");
  const std::filesystem::path& dir = scratch_dir.path;
  REQUIRE(run("run " + short_impact + " --out " + (dir / "r.h5").string()).code == 0);
  truncate_copy(dir / "r.h5", dir / "cut.h5");
  const auto r = run("fit-repose " + (dir / "cut.h5").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("cut.h5") &&
                           Catch::Contains("is not a readable beltlab results file"));
}

TEST_CASE("the calibration run store refuses a truncated HDF5 file with a message",
          "[calibration][bad_input]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_bad_runs");
  const std::filesystem::path& dir = scratch_dir.path;
  {
    beltlab::calibration::RunStore store(dir / "runs.h5", {"mu_s"}, false);
    beltlab::calibration::StoredRun run;
    run.target = "repose";
    run.key = "k0";
    run.phase = "design";
    run.params = {0.5};
    store.add(run);
  }
  truncate_copy(dir / "runs.h5", dir / "cut.h5");
  CHECK_THROWS_AS(beltlab::calibration::RunStore(dir / "cut.h5", {"mu_s"}, false),
                  beltlab::InputError);
  CHECK_THROWS_WITH(
      beltlab::calibration::RunStore(dir / "cut.h5", {"mu_s"}, false),
      Catch::Contains("cut.h5") && Catch::Contains("cannot be read") && Catch::Contains("--fresh"));
}

TEST_CASE("an output folder that cannot be written is refused before the run, naming it",
          "[cli][bad_input]") {
  // /proc: access(W_OK) says yes to root, but no file can be created there (not even by root).
  const auto t0 = std::chrono::steady_clock::now();
  const auto proc = run("run " + short_impact + " --out /proc/beltlab_results.h5");
  CHECK(proc.code == 3);
  CHECK_THAT(proc.output, Catch::Contains("/proc/beltlab_results.h5") &&
                              (Catch::Contains("cannot create a file in folder '/proc'") ||
                               Catch::Contains("folder '/proc' is not writable")));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));

  // A folder without write permission: root writes there anyway, so the check would test nothing.
  if (geteuid() == 0) {
    WARN("skipped the chmod 0555 folder case: running as root, who may write to any folder");
    return;
  }
  const beltlab_test::ScratchDir scratch_dir("beltlab_read_only");
  const std::filesystem::path& dir = scratch_dir.path;
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  const auto r = run("run " + short_impact + " --json " + (dir / "r.json").string());
  fs::permissions(dir, fs::perms::owner_all);
  CHECK(r.code == 3);
  CHECK_THAT(r.output,
             Catch::Contains((dir / "r.json").string()) && Catch::Contains("is not writable"));
}

TEST_CASE("particles larger than the repose cylinder are refused, naming the keys",
          "[cli][bad_input]") {
  const auto r = run("run " + scenes + "repose.toml --set repose.diameters=[0.03] --quiet");
  CHECK(r.code == 2);
  CHECK_THAT(r.output,
             Catch::Contains("repose.diameters") && Catch::Contains("repose.cylinder_radius"));
}

TEST_CASE("fit-repose refuses a LIGGGHTS dump without an ATOMS header (fuzz regression)",
          "[cli][bad_input]") {
  // Found by fuzz_results_reader: the header was read past its end (std::out_of_range, abort).
  const beltlab_test::ScratchDir scratch_dir("beltlab_bad_dump");
  const std::filesystem::path& dir = scratch_dir.path;
  std::ofstream(dir / "cut.dump") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n";
  const auto r = run("fit-repose " + (dir / "cut.dump").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("without an 'ITEM: ATOMS' header"));
}

TEST_CASE("a transport impact speed with a fixed DEM step is refused before the rig, naming both",
          "[cli][bad_input]") {
  // run.transport_impact_speed chooses the transport's DEM step, dem.dt fixes it: one of them.
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run("run " + scenes +
                     "trough.toml --set run.transport_impact_speed=0.4 --set dem.dt=5e-5 --quiet");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("run.transport_impact_speed") && Catch::Contains("dem.dt"));
  // Refused before the belt is formed (seconds), not after.
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
}
