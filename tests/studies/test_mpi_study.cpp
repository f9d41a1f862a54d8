// `beltlab study FILE.toml` under `mpirun -np 2` against the same command run serially: study.h5,
// study.json and every points/*.h5 must be equal apart from the timings, clocks and ranks that
// scripts/compare_results.py documents (docs/cluster.md). The study (mpi_study.toml) is eight
// small packings with random insertion, so a point's result depends on its seed: a seed that
// followed the rank or the order points finish in would show; one output is an integer result
// (particles_inserted), which a record from another rank holds as a real (run_reader.hpp): the
// table must not tell them apart. Then the plot script makes one plot per output. Skipped (WARN)
// when beltlab was built without MPI or mpirun is absent.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <regex>
#include <string>

#include "tests/batch/mpi_test_support.hpp"

namespace fs = std::filesystem;
using beltlab::test::read_text;
using beltlab::test::sh;

namespace {

const std::string source = BELTLAB_SOURCE_DIR;
const std::string study_file = source + "/tests/studies/mpi_study.toml";

// The same arguments in both folders (the command line is recorded in every file); one thread
// per run makes the runs deterministic. Plots are made separately below (they are PNG, which
// compare_results.py does not compare).
std::string study_in(const fs::path& dir, const std::string& launcher) {
  return beltlab::test::beltlab_in(dir, launcher,
                                   "study " + study_file + " --out out --threads 1 --no-plots");
}

/// How many points of a study.json ran on `rank`.
int points_on_rank(const fs::path& json, int rank) {
  const std::string text = read_text(json);
  const std::regex re("\"rank\"\\s*:\\s*" + std::to_string(rank) + "\\b");
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

}  // namespace

TEST_CASE("a study file under mpirun -np 2 leaves the files of a serial run",
          "[mpi][studies][two_cores]") {
  if (const std::string why = beltlab::test::mpi_unavailable(); !why.empty()) {
    WARN(why + ": skipped");
    return;
  }
  const fs::path root =
      fs::temp_directory_path() / ("beltlab_mpi_study_test_" + std::to_string(getpid()));
  fs::remove_all(root);
  for (const char* d : {"serial", "mpi"}) fs::create_directories(root / d);

  {
    const int serial = sh(study_in(root / "serial", ""));
    INFO(read_text(root / "serial" / "log"));
    REQUIRE(serial == 0);
  }
  {
    const int parallel = sh(study_in(root / "mpi", beltlab::test::mpirun()));
    INFO(read_text(root / "mpi" / "log"));
    REQUIRE(parallel == 0);
  }
  const fs::path serial = root / "serial" / "out", mpi = root / "mpi" / "out";
  // Both ranks ran points (rank 0 runs jobs too), so the comparison is one of a distributed run.
  CHECK(points_on_rank(serial / "study.json", 0) == 8);
  CHECK(points_on_rank(mpi / "study.json", 1) >= 1);
  CHECK(points_on_rank(mpi / "study.json", 0) + points_on_rank(mpi / "study.json", 1) == 8);

  const fs::path log = root / "compare.log";
  for (const char* f : {"study.h5", "study.json", "points"}) {
    const bool same = beltlab::test::same_results(serial / f, mpi / f, log);
    INFO(f << ": " << read_text(log));
    CHECK(same);
  }
  // Every point file was compared (eight of them, each with its datasets).
  {
    beltlab::test::same_results(serial / "points", mpi / "points", log);
    const std::string report = read_text(log);
    CHECK(report.find("8 files compared, 0 differences") != std::string::npos);
  }
  // The comparison is not blind: a point run with another seed (replicate r1's file in place of
  // r0's) differs from the serial point.
  fs::copy_file(mpi / "points" / "n150_mu0.3_r1.h5", root / "n150_mu0.3_r0.h5");
  CHECK_FALSE(beltlab::test::same_results(serial / "points" / "n150_mu0.3_r0.h5",
                                          root / "n150_mu0.3_r0.h5", log));

  // The generic plots of a file study: one per numeric output against the first swept key.
  REQUIRE(sh("/usr/bin/python3 " + source + "/scripts/plot_study.py " +
             (serial / "study.json").string() + " " + (root / "plots").string() + " > " +
             (root / "plot.log").string() + " 2>&1") == 0);
  for (const char* out :
       {"packing_fraction", "coordination_number", "bed_height_m", "particles_inserted"}) {
    INFO(read_text(root / "plot.log"));
    CHECK(fs::exists(root / "plots" / ("mpi_packing_" + std::string(out) + ".png")));
  }
  fs::remove_all(root);
}
