// `beltlab estimate`: the report for Hettler's rig, the JSON file, exit codes for bad input.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../cli/cli_test_support.hpp"

namespace fs = std::filesystem;

namespace {
using beltlab_test::run_beltlab;
const std::string rig = std::string(BELTLAB_SOURCE_DIR) + "/data/rigs/hettler_rig.toml";
}  // namespace

TEST_CASE("beltlab estimate prints Hettler's rig and writes JSON once", "[baselines][cli]") {
  const beltlab_test::ScratchDir scratch("beltlab_estimate_out");
  const fs::path& dir = scratch.path;
  const std::string json = (dir / "e.json").string();
  auto r = run_beltlab("estimate " + rig + " --json " + json);
  REQUIRE(r.code == 0);
  // The figures of test_krause_hettler / test_hettler_flexure, as printed.
  CHECK_THAT(r.output, Catch::Contains("F_middle = 606.8 N") && Catch::Contains("zeta = 1.645"));
  CHECK_THAT(r.output, Catch::Contains("14.58"));
  std::ifstream is(json);
  std::stringstream ss;
  ss << is.rdbuf();
  for (const char* k :
       {"\"middle_roll_normal_n\"", "\"side_inner_bearing_n\"", "\"operating_points\"",
        "\"flexure_resistance_at_speed_n\"", "\"inputs\"", "\"input_units\""})
    CHECK_THAT(ss.str(), Catch::Contains(k));
  CHECK(run_beltlab("estimate " + rig + " --json " + json).code == 3);
  CHECK(run_beltlab("estimate " + rig + " --json " + json + " --overwrite").code == 0);
}

TEST_CASE("beltlab estimate exits 2 on bad rig input, naming the key", "[baselines][cli]") {
  auto r = run_beltlab("estimate " + rig + " --set bulk.bulk_density=-1");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("bulk.bulk_density"));
  r = run_beltlab("estimate " + rig + " --set bulk.free_edge=0.3");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("bulk.free_edge"));
  r = run_beltlab("estimate " + rig + " --set krause_hettler.lateral_stress_ratio=2");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("custom"));
}
