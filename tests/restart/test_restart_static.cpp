// Restart files of the static belt scenes (docs/restart.md, "The static scenes"): belt_span,
// trough_empty and pipe_empty resumed from a restart file written inside a later forming stage,
// mid-ramp, give the unbroken run's results bit for bit (one thread); a file whose ramp or
// friction history is altered does not (the comparison can fail).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>

#include "../cli/cli_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"
#include "fullmodel/fullmodel.hpp"

namespace fs = std::filesystem;
using namespace beltlab;

namespace {

using beltlab_test::fresh_dir;
using beltlab_test::scenes;

// Wall-clock results of the belt scenes, left out of the comparison.
toml::table deterministic(toml::table t) {
  for (const char* k : {"wall_time_s", "factorise_time_s", "analyse_time_s"}) t.erase(k);
  return t;
}

// Everything a run records but its wall clock: results, fields (the HDF5 file's), series,
// warnings, solver steps; doubles compared exactly.
bool same_record(const io::RunRecord& a, const io::RunRecord& b) {
  if (a.stats.steps != b.stats.steps || a.fields.size() != b.fields.size()) return false;
  for (size_t f = 0; f < a.fields.size(); ++f)
    if (a.fields[f].path != b.fields[f].path || a.fields[f].data != b.fields[f].data) return false;
  if (a.series.size() != b.series.size()) return false;
  for (size_t s = 0; s < a.series.size(); ++s)
    if (a.series[s].data() != b.series[s].data()) return false;
  return deterministic(a.results) == deterministic(b.results) && a.warnings == b.warnings;
}

struct StaticRun {
  std::shared_ptr<const beltlab_test::ScratchDir> dir;  // the run's folder, removed with the run
  io::RunRecord full;                                   // unbroken, with restart files
  fs::path restart;                                     // the last one
  io::RestartFile file;                                 // what it holds
};

StaticRun run_with_restart_files(const std::string& scene_file,
                                 const std::vector<io::Override>& overrides, long long every,
                                 const std::string& dir_name) {
  auto scratch = std::make_shared<const beltlab_test::ScratchDir>(dir_name);
  const std::filesystem::path& dir = scratch->path;
  auto scene = fullmodel::load_scene(scenes + scene_file, overrides);
  // One thread: the belt assembly adds in loop order (deterministic).
  fullmodel::RunOptions opt{.threads = 1};
  opt.checkpoint_every = every;
  opt.checkpoint_file = (dir / "run.restart").string();
  StaticRun r{scratch, fullmodel::run_scene(scene, opt), opt.checkpoint_file, {}};
  REQUIRE(fs::exists(r.restart));
  r.file = io::read_restart_file(r.restart);
  return r;
}

io::RunRecord resume(const fs::path& restart) {
  auto r = fullmodel::load_restart(restart);
  return fullmodel::run_scene(r.scene, r.options);
}

// Resumes the last restart file and checks the record against the unbroken run's; returns the
// run (the file's cursor: stage, increments done in it).
StaticRun check_static_resume(const std::string& scene_file,
                              const std::vector<io::Override>& overrides, long long every,
                              const std::string& dir_name) {
  const auto run = run_with_restart_files(scene_file, overrides, every, dir_name);
  INFO("restart file at increment " << run.file.step_count << " of " << run.full.stats.steps
                                    << ", stage " << run.file.cursor.phase << ", increment "
                                    << run.file.cursor.step << " in it; "
                                    << fs::file_size(run.restart) << " bytes");
  REQUIRE(run.file.step_count < run.full.stats.steps);
  const auto again = resume(run.restart);
  INFO("unbroken:\n" << run.full.results << "\nresumed:\n" << again.results);
  CHECK(same_record(again, run.full));
  // Newton's and the linear solver's counts cover both parts.
  CHECK(again.real("newton_iterations") == run.full.real("newton_iterations"));
  return run;
}

// The trough tiny: 2 stations held at the ends, 0.1 m elements, 4 increments per stage.
const std::vector<io::Override> kTinyTrough = {
    {"trough.stations", "2"},        {"trough.periodic", "false"},  {"trough.idler_spacing", "0.5"},
    {"mesh.element_length", "0.05"}, {"mesh.element_width", "0.1"}, {"solver.load_steps", "4"}};
// The pipe tiny: one panel, 2 increments per ramp (stages 2, 8, 1, 2 increments).
const std::vector<io::Override> kTinyPipe = {{"pipe.panels", "1"}, {"mesh.element_width", "0.035"}};
// Without the scene's Newton increment limit: its first loading increment fails and is halved,
// the ramp state the restart must carry.
const std::vector<io::Override> kTinySpan = {{"span.spans", "2"},
                                             {"mesh.element_width", "0.2"},
                                             {"solver.load_steps", "3"},
                                             {"solver.max_increment", "0"}};

}  // namespace

namespace {
// The static belt's solver state (StaticStages): magic, increments, x (length, doubles), then
// the ramp; the offset of the ramp.
size_t ramp_offset(const std::string& state) {
  uint64_t dofs = 0;
  std::memcpy(&dofs, state.data() + 16, sizeof dofs);
  return 24 + 8 * dofs;
}
fem::LoadRamp ramp_of(const io::RestartFile& file) {
  fem::LoadRamp r;
  std::memcpy(&r, file.solver_state.data() + ramp_offset(file.solver_state), sizeof r);
  return r;
}
}  // namespace

TEST_CASE("belt_span resumes bitwise after halved increments of its loading ramp",
          "[restart][fem]") {
  // Increments 1-3 pretension; the weight and load's first increment of 1/3 fails (40 Newton
  // iterations) and is halved, twice: 12 increments of 1/12. The file at 8 is the loading's 5th.
  const auto run = run_with_restart_files("belt_span.toml", kTinySpan, 8, "beltlab_rstat_span");
  CHECK(run.full.stats.steps == 15);
  CHECK(run.file.cursor.phase == 1);
  CHECK(run.file.cursor.step == 5);
  const fem::LoadRamp ramp = ramp_of(run.file);
  CHECK(ramp.recovered);
  CHECK(ramp.increment == fem::LoadRamp::start(0.0, 3).increment / 4);
  const auto again = resume(run.restart);
  INFO("unbroken:\n" << run.full.results << "\nresumed:\n" << again.results);
  CHECK(same_record(again, run.full));

  // The controls: the comparison fails where the resumed run does not continue the unbroken
  // one. A load factor off by one ulp, the halving lost, the rolls' friction history not
  // restored (zeroed):
  auto altered = [&](const std::string& name, auto&& change) {
    io::RestartFile f = run.file;
    change(f.solver_state);
    const fs::path p = run.restart.parent_path() / (name + ".restart");
    io::write_restart_file(f, p);
    return resume(p);
  };
  const size_t at = ramp_offset(run.file.solver_state);
  auto edit_ramp = [at](std::string& state, auto&& change) {
    fem::LoadRamp r;
    std::memcpy(&r, state.data() + at, sizeof r);
    change(r);
    std::memcpy(state.data() + at, &r, sizeof r);
  };
  CHECK_FALSE(same_record(altered("lambda",
                                  [&](std::string& s) {
                                    edit_ramp(s, [](fem::LoadRamp& r) {
                                      r.load_factor = std::nextafter(r.load_factor, 0.0);
                                    });
                                  }),
                          run.full));
  CHECK_FALSE(same_record(
      altered("unhalved",
              [&](std::string& s) { edit_ramp(s, [](fem::LoadRamp& r) { r.increment *= 4; }); }),
      run.full));
  CHECK_FALSE(same_record(altered("no_friction_history",
                                  [&](std::string& s) {
                                    uint64_t n = 0;
                                    const size_t slip = at + sizeof(fem::LoadRamp);
                                    std::memcpy(&n, s.data() + slip, sizeof n);
                                    std::fill(s.begin() + slip + 8, s.begin() + slip + 8 + 8 * n,
                                              '\0');
                                  }),
                          run.full));
}

TEST_CASE("trough_empty resumes bitwise inside its pretension ramp", "[restart][fem]") {
  // Increments 1-8 weight (steps a-c: the first of the 4 increments fails and the ramp goes on
  // at 1/8; 32 increments of 1/32 without solver.max_increment), 9-12 pretension (step d): the
  // file at 10 is inside step d, with a halved ramp behind it.
  const auto run =
      check_static_resume("trough_empty.toml", kTinyTrough, 10, "beltlab_rstat_trough");
  CHECK(run.file.cursor.phase == 1);
  CHECK(run.file.cursor.step == 2);

  // A cut or foreign solver state is refused with the reason.
  const fs::path dir = run.restart.parent_path();
  io::RestartFile bad = run.file;
  bad.solver_state.resize(100);  // inside x
  io::write_restart_file(bad, dir / "cut.restart");
  CHECK_THROWS_WITH(resume(dir / "cut.restart"),
                    Catch::Contains("restart file: solver state: file is truncated"));
  bad.solver_state = "BELTCPL1";
  io::write_restart_file(bad, dir / "foreign.restart");
  CHECK_THROWS_WITH(resume(dir / "foreign.restart"),
                    Catch::Contains("not a static belt's (bad magic)"));
}

TEST_CASE("pipe_empty resumes bitwise inside the release and inside the weight ramp",
          "[restart][fem]") {
  // Increments 1-2 pretension, 3-10 release of the closing moments, 11 the rolls take the belt,
  // 12-13 weight: the file at 7 is inside the release (moments' rotations restored), the one at
  // 12 inside the weight ramp (three stages skipped, their supports and moments set up again).
  auto at = check_static_resume("pipe_empty.toml", kTinyPipe, 7, "beltlab_rstat_pipe_release")
                .file.cursor;
  CHECK(at.phase == 1);
  CHECK(at.step == 5);
  at = check_static_resume("pipe_empty.toml", kTinyPipe, 12, "beltlab_rstat_pipe_weight")
           .file.cursor;
  CHECK(at.phase == 3);
  CHECK(at.step == 1);
}

TEST_CASE("pipe case ZG resumes bitwise: the empty pipe's stages", "[restart][fem][pipe]") {
  // The `pipe` scene's empty cases run pipe_empty's stages (no DEM): the same restart files.
  // Without gravity there is no weight ramp: pretension 1-2, release 3-10, the rolls 11.
  std::vector<io::Override> o = kTinyPipe;
  o.push_back({"pipe.case", "\"ZG\""});
  const auto at = check_static_resume("pipe.toml", o, 7, "beltlab_rstat_pipe_zg").file.cursor;
  CHECK(at.phase == 1);
  CHECK(at.step == 5);
}
