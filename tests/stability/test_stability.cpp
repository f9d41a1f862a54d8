// The numerical stability suite (docs/stability.md). The quick subset of the
// case list (stability/stability_cases.cpp) runs here, each case judged by the same
// code as `beltlab check stability`: a case that runs passes its stated checks (every output
// finite, energy bounded, the ranges given and justified in the case list); a case that stops
// stops for its named reason and names a saved state that exists.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/dem/time_step.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/output_guard.hpp"
#include "stability/stability.hpp"

using namespace beltlab;
namespace st = beltlab::stability;

namespace {

st::SuiteOptions suite_options() {
  // One folder per test process, removed with its files when the process ends.
  static const beltlab_test::ScratchDir work("beltlab_stability_test");
  return {std::string(BELTLAB_SOURCE_DIR) + "/data/scenes", work.path, 1};
}

std::vector<std::string> quick_case_names() {
  std::vector<std::string> out;
  for (const auto& c : st::cases())
    if (c.quick) out.push_back(c.name);
  return out;
}

}  // namespace

TEST_CASE("stability: the quick cases meet their expectations", "[stability]") {
  const std::string name = GENERATE(from_range(quick_case_names()));
  const st::Case& c = st::find_case(name);
  const st::CaseResult r = st::run_case(c, suite_options());
  INFO("case " << name << ": "
               << (c.expect_stop ? "expected to stop (" + c.diagnosis + ")" : "expected to run")
               << ", " << r.outcome << " in " << r.wall_s << " s; " << r.message);
  for (const auto& f : r.failures) UNSCOPED_INFO("deviation: " << f);
  CHECK(r.passed);
  CHECK(r.outcome == (c.expect_stop ? "stops" : "runs"));
  if (c.expect_stop) {
    CHECK(r.diagnosis == c.diagnosis);
    CHECK_FALSE(r.saved_state.empty());
  }
}

TEST_CASE("stability: the case list is complete and well formed", "[stability]") {
  // Every case of the suite is in the list, each with a reason for its expectation.
  const auto& list = st::cases();
  for (const char* n :
       {"steel_cord_belt", "real_stiffness_10GPa", "real_stiffness_70GPa", "very_soft_particles",
        "zero_gravity_dem", "zero_gravity_belt", "empty_belt", "full_trough_100pct",
        "low_pretension_sag_0.05", "belt_speed_8", "idler_spacing_3m", "single_particle",
        "friction_mu_0", "friction_mu_1", "size_ratio_10", "dt_too_large_70GPa"})
    CHECK_NOTHROW(st::find_case(n));
  CHECK_THROWS_AS(st::find_case("no_such_case"), InputError);
  for (const auto& c : list) {
    INFO(c.name);
    CHECK(std::filesystem::exists(suite_options().scenes_dir / c.scene_file));
    if (c.expect_stop) {
      const auto& names = st::diagnosis_names();
      CHECK(std::find(names.begin(), names.end(), c.diagnosis) != names.end());
    } else {
      CHECK((!c.checks.empty() || c.energy_rise_limit >= 0));
    }
    for (const auto& ch : c.checks) CHECK_FALSE(ch.why.empty());
  }
}

TEST_CASE("stability: a too-large given step stops before the first step", "[stability]") {
  // The limits (dem_system.hpp): at most one Rayleigh time and t_contact/10. Two 2 mm grit beads
  // (E = 5e7) have dt_R = 7.81e-5 s and t_c = 1.917e-4 s at 2 m/s (test_timestep.cpp's hand
  // values; no wall here).
  dem::MaterialTable t;
  const int ia = t.add_material({"grit", 2600, 5e7, 0.25});
  t.set_pair(ia, ia, dem::PairProperties{});
  dem::DemOptions o;
  o.domain_min = Vec3(-0.05, -0.05, -0.05);
  o.domain_max = Vec3(0.05, 0.05, 0.05);
  dem::DemSystem sys(o, t);
  sys.particles().add(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 2600, ia);
  sys.particles().add(Vec3(0.01, 0, 0), Vec3::Zero(), Vec3::Zero(), 2e-3, 2600, ia);
  const double tR = 7.809165803068691e-05;
  const auto automatic = dem::time_step_report(sys, 0.0, 2.0, 0.1);
  CHECK(automatic.too_large.empty());
  CHECK(automatic.criterion == "rayleigh");  // 0.1 dt_R = 7.8e-6 < t_c/20 = 9.6e-6
  const auto hertz = dem::time_step_report(sys, 0.0, 2.0, 0.2);
  CHECK(hertz.criterion == "hertz");  // 0.2 dt_R = 1.56e-5 > t_c/20
  // Above the safe fraction but within the stop limit: warns only.
  // 1.7e-5 s: 0.22 dt_R (> 0.2) and t_c/11.3 (> t_c/20): warns, below both stop limits.
  const auto warned = dem::time_step_report(sys, 1.7e-5, 2.0, 0.1);
  CHECK(warned.too_large.empty());
  CHECK_FALSE(warned.warnings.empty());
  const auto stop = dem::time_step_report(sys, 1.1 * tR, 2.0, 0.1);
  CHECK(stop.criterion == "given");
  CHECK_THAT(stop.too_large, Catch::StartsWith("time step too large for the stiffness") &&
                                 Catch::Contains("dem.dt") && Catch::Contains("allowed (0, "));
}

TEST_CASE("stability: the output guard refuses NaN and Inf", "[stability]") {
  io::RunRecord r;
  r.scene = "test";
  r.set("fine", 1.0, "-");
  toml::array a;
  toml::table row;
  row.insert("x", 2.0);
  a.push_back(row);
  r.set_node("rows", std::move(a));
  CHECK(io::first_non_finite_output(r).empty());
  CHECK_NOTHROW(io::check_outputs_finite(r));
  SECTION("a result") {
    r.set("equilibrium_error", std::nan(""), "-");
    CHECK_THROWS_WITH(io::check_outputs_finite(r),
                      Catch::StartsWith("non-finite output") &&
                          Catch::Contains("result 'equilibrium_error' = nan"));
  }
  SECTION("an element of a structured result") {
    toml::array b;
    toml::table bad;
    bad.insert("normal_N", INFINITY);
    b.push_back(bad);
    r.set_node("roll_forces", std::move(b));
    CHECK_THAT(io::first_non_finite_output(r),
               Catch::Contains("result 'roll_forces.0.normal_N' = inf"));
  }
  SECTION("a time series") {
    auto& s = r.add_series("dem", {"time", "kinetic_energy"}, {"s", "J"});
    s.append({0.0, 1.0});
    s.append({1.0, -INFINITY});
    CHECK_THAT(io::first_non_finite_output(r),
               Catch::Contains("series 'dem' column 'kinetic_energy' row 1 = -inf"));
  }
  SECTION("a field") {
    r.fields.push_back({"final/particles/position", 1, 3, {0.0, NAN, 0.0}, "m"});
    CHECK_THAT(io::first_non_finite_output(r),
               Catch::Contains("field 'final/particles/position' entry 1"));
  }
}

TEST_CASE("stability: a DEM blow-up saves the particle state it names", "[stability]") {
  // The very soft bed of the case list, run through the public API: the message starts with
  // the diagnosis and ends with the absolute path of a CSV holding every particle.
  const beltlab_test::ScratchDir scratch_dir("beltlab_stability_state");
  const std::filesystem::path& dir = scratch_dir.path;
  const auto state = dir / "soft.csv";
  std::vector<io::Override> ov;
  for (const auto& s : st::find_case("very_soft_particles").overrides)
    ov.push_back(io::parse_override(s));
  ov.push_back({"dem.failure_state", "\"" + state.string() + "\""});
  const auto scene = fullmodel::load_scene(beltlab_test::scenes + "packing.toml", ov);
  std::string msg;
  fullmodel::RunOptions one_thread;
  one_thread.threads = 1;
  try {
    fullmodel::run_scene(scene, one_thread);
  } catch (const InstabilityError& e) {
    msg = e.what();
  }
  CHECK_THAT(msg, Catch::StartsWith("overlap blow-up at step") &&
                      Catch::Contains("DEM state (500 particles) saved to " + state.string()));
  std::ifstream f(state);
  std::string line;
  int rows = 0;
  while (std::getline(f, line))
    if (!line.empty() && line[0] != '#') ++rows;
  CHECK(rows == 500);
}

TEST_CASE("stability: beltlab check stability runs a case and reports it", "[stability][cli]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_check_cli");
  const std::filesystem::path& dir = scratch_dir.path;
  const auto json = dir / "check.json";
  const auto r = beltlab_test::run_beltlab("check stability --case dt_too_large_70GPa --scenes " +
                                           beltlab_test::scenes + " --state-dir " +
                                           (dir / "state").string() + " --json " + json.string());
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("dt_too_large_70GPa") &&
                           Catch::Contains("time step too large for the stiffness"));
  const std::string j = beltlab_test::text_of(json);
  CHECK_THAT(j, Catch::Contains("\"passed\" : true") || Catch::Contains("\"passed\": true"));
  const auto bad =
      beltlab_test::run_beltlab("check stability --case nope --scenes " + beltlab_test::scenes);
  CHECK(bad.code == 2);
  CHECK_THAT(bad.output, Catch::Contains("unknown stability case"));
}
