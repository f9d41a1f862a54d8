// Command-line flags are checked as the scene keys are (cli/flag_checks.hpp): a value that is
// not a whole number, out of range or of the wrong sign gives a message with the allowed range
// and exit code 2, before anything runs; the largest seed is recorded exactly.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "cli_test_support.hpp"

namespace fs = std::filesystem;
using beltlab_test::scenes;
using beltlab_test::ScratchDir;
using beltlab_test::text_of;

TEST_CASE("every whole-number flag out of range or of the wrong sign gives exit 2 and the range",
          "[cli]") {
  const ScratchDir dir("beltlab_cli_flags");
  const std::string run = "run " + scenes + "packing.toml --json " + (dir / "x.json").string();
  const std::string calibrate = "calibrate " + std::string(BELTLAB_SOURCE_DIR) +
                                "/tests/batch/mpi_calibration.toml --json " +
                                (dir / "c.json").string();
  const std::string study = "study " + std::string(BELTLAB_SOURCE_DIR) +
                            "/data/studies/belt_span_sag.toml --out " + (dir / "s").string();
  const std::string seeds = "a whole number from 0 to 9223372036854775807";
  const std::string threads = "a whole number from 1 to 1024";
  const std::string steps = "a whole number from 1 to 9223372036854775807";
  struct Case {
    std::string args, flag, value, range;
  };
  const Case cases[] = {
      {run, "--seed", "-5", seeds},                    // was taken and recorded as -5
      {run, "--seed", "99999999999999999999", seeds},  // was recorded as -1
      {run, "--seed", "9223372036854775808", seeds},   // 2^63: not a signed 64-bit integer
      {run, "--seed", "1.5", seeds},
      {run, "--seed", "7x", seeds},
      {run, "--threads", "0", threads},
      {run, "--threads", "-2", threads},
      {run, "--threads", "1025", threads},
      {run, "--vtk-every", "0", steps},
      {run, "--vtk-every", "-3", steps},
      {run, "--checkpoint-every", "0", steps},
      {run, "--checkpoint-every", "2.5", steps},
      {calibrate, "--seed", "-1", seeds},
      {calibrate, "--threads", "0", threads},
      {calibrate, "--budget", "0", "a whole number from 1 to 1000000"},
      {study, "--seed", "-2", seeds},
      {study, "--threads", "0", threads},
      {"check stability --quick", "--threads", "-1", threads},
  };
  for (const auto& c : cases) {
    const auto r = beltlab_test::run_beltlab(c.args + " " + c.flag + " " + c.value);
    INFO(c.args << " " << c.flag << " " << c.value << "\n" << r.output);
    CHECK(r.code == 2);
    CHECK_THAT(r.output,
               Catch::Contains(c.flag + ": '" + c.value + "' is not allowed: " + c.range));
  }
  // Nothing ran: no output file, no lock, no study folder.
  CHECK(dir.files().empty());
}

TEST_CASE("the largest seed is taken and recorded exactly", "[cli]") {
  const ScratchDir dir("beltlab_cli_seed_max");
  const fs::path json = dir / "run.json";
  const auto r = beltlab_test::run_beltlab(
      "run " + scenes +
      "packing.toml --set packing.particles=20 --set packing.settle_time=0.0002 "
      "--set packing.measure_time=0 --threads 1 --quiet --seed 9223372036854775807 --json " +
      json.string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(text_of(json), Catch::Contains("\"seed\" : 9223372036854775807"));
}
