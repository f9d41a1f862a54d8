// A read-only output folder is refused before the run starts (io::check_output_path,
// io::check_output_folder), for every output of run, calibrate and study. Root may write
// anywhere, so the commands run as an unprivileged user (setpriv to nobody); where privileges
// cannot be dropped (the tests do not run as root) the test is skipped with a message.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_test_support.hpp"

namespace fs = std::filesystem;
using beltlab_test::scenes;
using beltlab_test::ScratchDir;

namespace {
constexpr int kNobody = 65534;  // Debian's nobody / nogroup
const std::string kAsNobody = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
}  // namespace

TEST_CASE("a read-only output folder is refused before the run starts (as an unprivileged user)",
          "[cli]") {
  if (std::system((kAsNobody + "true > /dev/null 2>&1").c_str()) != 0) {
    WARN("skipped: cannot drop privileges to nobody (setpriv needs root)");
    return;
  }
  const ScratchDir dir("beltlab_read_only_output");
  const fs::path ro = dir / "read_only", rw = dir / "writable";
  fs::create_directories(ro);
  fs::create_directories(rw);
  // nobody's own folders: one read-only (r-x), one writable.
  REQUIRE(::chown(ro.c_str(), kNobody, kNobody) == 0);
  REQUIRE(::chown(rw.c_str(), kNobody, kNobody) == 0);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);

  // The default packing (5000 beads) would run for a while: each refusal comes at once, before
  // its first step, with the folder named.
  const std::string run = "run " + scenes + "packing.toml --quiet";
  const std::string config = std::string(BELTLAB_SOURCE_DIR) + "/tests/batch/mpi_calibration.toml";
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {run + " --out " + (ro / "run.h5").string(), "--out '" + (ro / "run.h5").string() + "'"},
      {run + " --json " + (ro / "run.json").string(),
       "--json '" + (ro / "run.json").string() + "'"},
      {run + " --checkpoint-every 100 --checkpoint " + (ro / "run.restart").string(),
       "--checkpoint '" + (ro / "run.restart").string() + "'"},
      {run + " --vtk " + (ro / "vtk").string(), "--vtk '" + (ro / "vtk").string() + "'"},
      {"calibrate " + config + " --quiet --json " + (ro / "cal.json").string(),
       "--json '" + (ro / "cal.json").string() + "'"},
      {"calibrate " + config + " --quiet --json " + (rw / "cal.json").string() + " --runs " +
           (ro / "runs.h5").string(),
       "--runs '" + (ro / "runs.h5").string() + "'"},
      {"study " + std::string(BELTLAB_SOURCE_DIR) + "/data/studies/belt_span_sag.toml --out " +
           (ro / "study").string() + " --no-plots --quiet",
       "--out '" + (ro / "study").string() + "'"},
  };
  for (const auto& c : cases) {
    const auto r = beltlab_test::run_beltlab_as(kAsNobody, c.args);
    INFO(c.args << "\n" << r.output);
    CHECK(r.code == 3);
    CHECK_THAT(r.output, Catch::Contains(c.message) &&
                             Catch::Contains("folder '" + ro.string() + "' is not writable"));
  }
  // Nothing was written anywhere.
  CHECK(fs::is_empty(ro));
  CHECK(fs::is_empty(rw));
}
