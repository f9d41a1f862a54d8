// Restart files (docs/restart.md): a run killed by SIGKILL and resumed gives, bit for bit, the
// results of an unbroken run with the same thread count; what cannot be combined says so.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "restart_test_support.hpp"

namespace fs = std::filesystem;
using namespace beltlab;

namespace {

using beltlab_test::check_killed_and_resumed;
using beltlab_test::same_hdf5;
using beltlab_test::scenes;
using beltlab_test::ScratchDir;
using beltlab_test::shell;
using beltlab_test::text_of;

int check_pipe_killed_and_resumed(const std::vector<io::Override>& overrides, long long every,
                                  const std::string& dir_name) {
  return check_killed_and_resumed("pipe.toml", overrides, 1, every, dir_name);
}
}  // namespace

TEST_CASE("a run killed by SIGKILL and resumed gives the unbroken run's results bitwise",
          "[restart][cli][two_cores]") {
  // A small heap: fill 0.04 s, lift 0.5 s at 0.1 m/s, heap up to 0.2 s; about 4 s per run.
  // Killed as soon as its first restart file (step 2000) exists: past the fill, a phase skipped.
  // The beads at 5 MPa (the fill's 0.04 s is 1630 steps; at the shipped file's 10 MPa, 2311).
  CHECK(check_killed_and_resumed("repose.toml",
                                 {{"repose.particles", "300"},
                                  {"materials.grit.youngs_modulus", "5.0e6"},
                                  {"repose.cylinder_radius", "0.012"},
                                  {"repose.cylinder_height", "0.05"},
                                  {"repose.settle_time", "0.04"},
                                  {"repose.lift_speed", "0.1"},
                                  {"repose.heap_settle_time", "0.2"},
                                  {"output.series_every", "50"}},
                                 2, 2000, "beltlab_restart_kill") >= 1);
}

namespace {
// Runs `scene` with restart files, then resumes from the last one and compares the records.
// clock_keys: the scene's wall-clock results, left out of the comparison with packing's.
// Returns the phase of the restart file it resumed from.
int check_resume_from_last_checkpoint(const std::string& file,
                                      const std::vector<io::Override>& overrides, long long every,
                                      const std::string& dir_name, int threads = 2,
                                      const std::vector<std::string>& clock_keys = {}) {
  const ScratchDir scratch(dir_name);
  const fs::path& dir = scratch.path;
  auto scene = fullmodel::load_scene(scenes + file, overrides);
  fullmodel::RunOptions opt{.threads = threads, .seed = 3};
  opt.checkpoint_every = every;
  opt.checkpoint_file = (dir / "run.restart").string();
  const auto full = fullmodel::run_scene(scene, opt);
  REQUIRE(fs::exists(opt.checkpoint_file));

  auto r = fullmodel::load_restart(opt.checkpoint_file);
  INFO("resumed at step " << r.options.resume->step_count << " of " << full.stats.steps
                          << ", phase " << r.options.resume->cursor.phase);
  REQUIRE(r.options.resume->step_count < full.stats.steps);
  const auto again = fullmodel::run_scene(r.scene, r.options);
  REQUIRE(again.stats.steps == full.stats.steps);
  REQUIRE(again.fields.size() == full.fields.size());
  for (size_t f = 0; f < full.fields.size(); ++f) {
    INFO(full.fields[f].path);
    CHECK(again.fields[f].data == full.fields[f].data);  // doubles compared exactly
  }
  // Results compared as tables, without the throughput figures of packing's measuring phase
  // (wall clock over the part of the phase the resumed process ran).
  auto deterministic = [&clock_keys](toml::table t) {
    for (const char* k :
         {"memory_bytes_per_particle", "measure_steps", "measure_wall_time_s", "measure_cpu_time_s",
          "settled_particle_steps_per_s", "settled_particle_steps_per_cpu_s"})
      t.erase(k);
    for (const auto& k : clock_keys) t.erase(k);
    return t;
  };
  INFO("unbroken:\n" << full.results << "\nresumed:\n" << again.results);
  CHECK(deterministic(again.results) == deterministic(full.results));
  REQUIRE(again.series.size() == full.series.size());
  for (size_t s = 0; s < full.series.size(); ++s)
    CHECK(again.series[s].data() == full.series[s].data());
  CHECK(again.warnings == full.warnings);
  return r.options.resume->cursor.phase;
}
}  // namespace

TEST_CASE("wall_friction resumes inside its shear phase bitwise (lid and servo restored)",
          "[restart][two_cores]") {
  check_resume_from_last_checkpoint("wall_friction.toml",
                                    {{"wall_friction.particles", "300"},
                                     {"wall_friction.settle_time", "0.06"},
                                     {"wall_friction.load_time", "0.03"},
                                     {"wall_friction.shear_time", "0.06"},
                                     {"wall_friction.batches", "2"}},
                                    3000, "beltlab_restart_wall_friction");
}

TEST_CASE("shear_cell resumes bitwise (layers, dead-load lid, load ramp and samples restored)",
          "[restart][shear_cell][two_cores]") {
  // A small cell of 4 mm grains through every kind of phase: compression, pre-shears, unloads
  // and shears to failure; the last restart file lies in one of the later phases.
  check_resume_from_last_checkpoint("shear_cell.toml",
                                    {{"shear_cell.particles", "300"},
                                     {"shear_cell.diameters", "[0.004]"},
                                     {"shear_cell.mass_fractions", "[1.0]"},
                                     {"shear_cell.cell_size", "0.02"},
                                     {"shear_cell.fill_solid_fraction", "0.2"},
                                     {"shear_cell.shear_normal_stresses", "[400.0, 800.0]"},
                                     {"shear_cell.inertial_number", "0.02"},
                                     {"shear_cell.preshear_strain", "0.05"},
                                     {"shear_cell.repeat_preshear_strain", "0.03"},
                                     {"shear_cell.shear_strain", "0.03"},
                                     {"shear_cell.unload_time", "0.01"},
                                     {"shear_cell.batches", "2"}},
                                    2000, "beltlab_restart_shear_cell");
}

TEST_CASE("packing resumes bitwise", "[restart][two_cores]") {
  check_resume_from_last_checkpoint("packing.toml",
                                    {{"packing.particles", "300"},
                                     {"packing.box_size", "[0.04, 0.04, 0.1]"},
                                     {"packing.fill_top", "0.08"},
                                     {"packing.settle_time", "0.03"},
                                     {"packing.measure_time", "0.01"}},
                                    1000, "beltlab_restart_packing");
}

TEST_CASE("VTK output with restart files (--vtk, --checkpoint-every) is refused before the run",
          "[restart][cli][two_cores]") {
  // Every scene resumes; what stays refused is the VTK output, whose .pvd frame lists are not in
  // the restart file.
  const ScratchDir scratch("beltlab_restart_refuse");
  const fs::path& dir = scratch.path;
  CHECK(shell("run " + scenes + "packing.toml --quiet --checkpoint-every 10 --checkpoint " +
                  (dir / "x.restart").string() + " --vtk " + (dir / "vtk").string(),
              dir / "log") == 2);
  CHECK_THAT(text_of(dir / "log"),
             Catch::Contains("--vtk cannot be combined with --checkpoint-every"));
  CHECK(!fs::exists(dir / "x.restart"));
}

namespace {
// A restart file of a 50-particle packing (20 steps), for the tests of refused files.
fs::path tiny_packing_restart(const fs::path& file) {
  auto scene = fullmodel::load_scene(scenes + "packing.toml", {{"packing.particles", "50"},
                                                               {"packing.settle_time", "0.002"},
                                                               {"packing.measure_time", "0"}});
  fullmodel::RunOptions opt{.threads = 1};
  opt.checkpoint_every = 20;
  opt.checkpoint_file = file.string();
  fullmodel::run_scene(scene, opt);
  return file;
}
}  // namespace

TEST_CASE("a truncated or foreign restart file is refused with the reason",
          "[restart][two_cores]") {
  const ScratchDir scratch("beltlab_restart_bad");
  const fs::path& dir = scratch.path;
  const std::string bytes = text_of(tiny_packing_restart(dir / "r.restart"));
  std::ofstream(dir / "cut.restart", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  CHECK_THROWS_WITH(fullmodel::load_restart(dir / "cut.restart"),
                    Catch::Contains("truncated or damaged"));
  std::ofstream(dir / "junk.restart") << "scene = 'repose'\n";
  CHECK_THROWS_WITH(fullmodel::load_restart(dir / "junk.restart"),
                    Catch::Contains("not a beltlab restart file"));
  CHECK(shell("run --resume " + (dir / "cut.restart").string(), dir / "log") == 2);
  CHECK_THAT(text_of(dir / "log"), Catch::Contains("cut.restart"));
}

namespace {
// The coupled trough made tiny (about 2.5 s a run on one core): one idler spacing of 0.5 m
// (2 stations), 40 mm particles at 30 % of the DIN cross section (130 particles), FEM step
// 0.5 ms; loading 40 steps, transport 30 steps of which the last 20 are the window. Roll
// friction stays on (0.3), so the rolls' friction history and UMFPACK solves are exercised.
// One thread: the FEM assembly's atomics then add in loop order, so the run is deterministic.
std::vector<io::Override> tiny_trough(std::vector<io::Override> extra) {
  std::vector<io::Override> o = {{"trough.stations", "2"},     {"trough.idler_spacing", "0.5"},
                                 {"bulk.diameters", "[0.04]"}, {"bulk.mass_fractions", "[1.0]"},
                                 {"bulk.fill", "0.3"},         {"coupling.fem_dt", "5e-4"},
                                 {"run.settle_time", "0.02"},  {"run.transport_time", "0.015"},
                                 {"run.measure_time", "0.01"}, {"run.series_every", "2"}};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}
// Full Newton in the coupled steps (the default is the modified Newton, whose held factorisation
// the restart file carries: both resume bitwise, docs/restart.md).
const std::vector<io::Override> kFullNewton = {{"coupling.reuse_factorisation", "false"},
                                               {"coupling.symmetric_iteration_matrix", "false"}};
const std::vector<std::string> kTroughClock = {
    "wall_time_s",    "factorise_time_s",    "analyse_time_s",      "time_share_fem",
    "time_share_dem", "time_share_transfer", "fem_assemble_time_s", "fem_linear_solve_time_s"};
}  // namespace

TEST_CASE("trough resumes bitwise in its transport and in its window (full Newton)",
          "[restart][trough][two_cores]") {
  // Every 45 coupled steps: the last file is in the transport (loading skipped); every 30: in
  // the window (two phases skipped, window statistics restored).
  CHECK(check_resume_from_last_checkpoint("trough.toml", tiny_trough(kFullNewton), 45,
                                          "beltlab_restart_trough_transport", 1,
                                          kTroughClock) == 1);
  CHECK(check_resume_from_last_checkpoint("trough.toml", tiny_trough(kFullNewton), 30,
                                          "beltlab_restart_trough_window", 1, kTroughClock) == 2);
}

TEST_CASE(
    "trough with the default modified Newton resumes bitwise in its transport and in its window "
    "at two threads",
    "[restart][trough][two_cores]") {
  // The held factorisation is in the restart file (its matrix, factorised again on resuming),
  // so the resumed run's Newton iterates, factorisation counts and everything the bulk does
  // with them are the unbroken run's. Two threads: the belt's assembly and the DEM's force loops
  // give the same bits at any thread count, so the run is deterministic there too.
  CHECK(check_resume_from_last_checkpoint("trough.toml", tiny_trough({}), 45,
                                          "beltlab_restart_trough_modified_transport", 2,
                                          kTroughClock) == 1);
  CHECK(check_resume_from_last_checkpoint("trough.toml", tiny_trough({}), 30,
                                          "beltlab_restart_trough_modified_window", 2,
                                          kTroughClock) == 2);
}

TEST_CASE("a trough restart file of another layout is refused with what does not fit",
          "[restart][trough][two_cores]") {
  const ScratchDir dir("beltlab_restart_trough_layout");
  auto scene = fullmodel::load_scene(scenes + "trough.toml", tiny_trough({}));
  fullmodel::RunOptions opt{.threads = 1, .seed = 3};
  opt.checkpoint_every = 30;
  opt.checkpoint_file = (dir / "run.restart").string();
  fullmodel::run_scene(scene, opt);
  const auto refused = [&](const io::RestartFile& file) {
    io::write_restart_file(file, dir / "bad.restart");
    auto r = fullmodel::load_restart(dir / "bad.restart");
    return [r] { fullmodel::run_scene(r.scene, r.options); };
  };
  // A missing variable is named.
  io::RestartFile bad = io::read_restart_file(opt.checkpoint_file);
  bad.variables.erase("x_window");
  CHECK_THROWS_WITH(refused(bad)(),
                    Catch::Contains("variable 'x_window' of scene 'trough' is missing"));
  // A cut solver state.
  bad = io::read_restart_file(opt.checkpoint_file);
  bad.solver_state.resize(100);  // inside the belt state
  CHECK_THROWS_WITH(refused(bad)(), Catch::Contains("coupled belt state: file is truncated"));
  // The coupled belt's layout before the held factorisation was saved (BELTCPL3).
  bad = io::read_restart_file(opt.checkpoint_file);
  REQUIRE(bad.solver_state.substr(0, 8) == "BELTCPL4");
  bad.solver_state[7] = '3';
  CHECK_THROWS_WITH(refused(bad)(), Catch::Contains("coupled belt state has layout BELTCPL3") &&
                                        Catch::Contains("reads BELTCPL4"));
}

TEST_CASE(
    "a trough with the default solver killed by SIGKILL in its transport and in its window and "
    "resumed gives the unbroken run's HDF5 file bitwise",
    "[restart][trough][cli][two_cores]") {
  // The tiny trough with a longer transport (loading: coupled steps 1-40, transport 41-140,
  // window 141-240), two threads and the default coupled solver (modified Newton); a restart
  // file every 10 steps, the run killed once the file is past step 60 (transport) or 160
  // (window): every result, series and field compared byte for byte.
  const auto o = tiny_trough({{"run.transport_time", "0.1"}, {"run.measure_time", "0.05"}});
  CHECK(check_killed_and_resumed("trough.toml", o, 2, 10, "beltlab_restart_kill_trough_transport",
                                 1, 60) == 1);
  CHECK(check_killed_and_resumed("trough.toml", o, 2, 10, "beltlab_restart_kill_trough_window", 2,
                                 160) == 2);
}

TEST_CASE("a restart file of another scene is refused, naming both",
          "[restart][trough][two_cores]") {
  const ScratchDir scratch("beltlab_restart_foreign_scene");
  const fs::path& dir = scratch.path;
  const auto resume =
      fullmodel::load_restart(tiny_packing_restart(dir / "packing.restart")).options;
  auto trough = fullmodel::load_scene(scenes + "trough.toml", tiny_trough({}));
  CHECK_THROWS_WITH(fullmodel::run_scene(trough, resume),
                    Catch::Contains("restart file of scene 'packing' given for scene 'trough'"));
}

TEST_CASE("impact resumes bitwise inside a contact (contact recorder restored)",
          "[restart][impact][two_cores]") {
  // 1200 steps of 0.1 us: the head-on pair touches from step 500 to 823, the bead the plate
  // from 707 to 1045 (contact durations 32 and 34 us); the one restart file, at step 900, has
  // one contact ended and one under way.
  check_resume_from_last_checkpoint("impact.toml", {{"impact.duration", "1.2e-4"}}, 900,
                                    "beltlab_restart_impact", 1);
}

TEST_CASE("slice resumes bitwise in its transport (bins and balances restored)",
          "[restart][slice][two_cores]") {
  const ScratchDir scratch("beltlab_restart_slice_belt");
  const fs::path& dir = scratch.path;
  // The belt: trough_empty at 50 mm elements and 4 m/s, a few seconds (as tests/scenes/test_slice).
  REQUIRE(shell("run " + scenes +
                    "trough_empty.toml --set mesh.element_length=0.05 "
                    "--set mesh.element_width=0.05 --set belt.speed=4 --threads 1 --quiet --out " +
                    (dir / "belt.h5").string(),
                dir / "belt.log") == 0);
  CHECK(check_resume_from_last_checkpoint(
            "slice.toml",
            {{"slice.belt_file", "\"" + (dir / "belt.h5").string() + "\""},
             {"bulk.diameters", "[0.02]"},
             {"bulk.mass_fractions", "[1.0]"},
             {"slice.run_in", "0.05"},
             {"slice.settle_time", "0.06"}},
            1500, "beltlab_restart_slice", 1, {"wall_time_s"}) == 1);
}

namespace {
// The pipe made tiny (about 8 s a run on one core), one thread and full Newton (kFullNewton):
// deterministic.
std::vector<io::Override> tiny_pipe(bool full_newton = true) {
  std::vector<io::Override> o = {
      {"pipe.panels", "1"},             // the bulk over the one panel's pitch
      {"mesh.element_width", "0.035"},  // 35 mm elements across
      {"bulk.diameters", "[0.04]"},     // 40 mm particles, 143 at VF 40 %
      {"bulk.mass_fractions", "[1.0]"},
      {"run.insertion_rounds", "1"},  // one round, settled for at most 0.1 s
      {"run.settle_time", "0.1"},
      {"run.static_iterations", "1"},  // one static coupling round over 10 ms windows
      {"run.preload_window", "0.01"},
      {"coupling.fem_dt", "5e-4"},  // 30 coupled steps, then a window of 10
      {"run.couple_time", "0.015"},
      {"run.measure_time", "0.005"},
      {"run.series_every", "2"},
      // The grit and its pairs (from the scene's material file) pinned to fixed values: the tests
      // below name the steps where phases end, which a new calibration of the shipped
      // material would move.
      {"pairs.0.friction", "0.6"},
      {"pairs.0.rolling_friction", "0.1"},
      {"pairs.1.friction", "0.51"},
      {"pairs.1.rolling_friction", "0.1"},
      {"materials.grit.density", "2550.0"}};
  if (full_newton) o.insert(o.end(), kFullNewton.begin(), kFullNewton.end());
  return o;
}
}  // namespace

TEST_CASE("pipe resumes bitwise in its coupling and in its window (full Newton)",
          "[restart][pipe][two_cores]") {
  // Every 25 coupled steps: the one file is in the coupling (step 25); every 35: in the window
  // (step 35, window statistics restored, balances not reset again).
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_pipe(), 25,
                                          "beltlab_restart_pipe_couple", 1, kTroughClock) == 0);
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_pipe(), 35,
                                          "beltlab_restart_pipe_window", 1, kTroughClock) == 1);
}

TEST_CASE(
    "a pipe run killed by SIGKILL in its coupled steps and resumed gives the unbroken run's "
    "HDF5 file bitwise",
    "[restart][pipe][cli][two_cores]") {
  // Killed in the coupling, at or after its 25th coupled step (of 40).
  CHECK(check_pipe_killed_and_resumed(tiny_pipe(), 25, "beltlab_restart_kill_pipe") == 0);
}

TEST_CASE("pipe with the default modified Newton resumes bitwise in its window at two threads",
          "[restart][pipe][two_cores]") {
  // As the trough's: the held factorisation is in the restart file. Resumed in the window at
  // step 35 of 40.
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_pipe(false), 35,
                                          "beltlab_restart_pipe_modified", 2, kTroughClock) == 1);
}

namespace {
// The tiny pipe without coupled steps (run.measure_time = 0, as the shipped file): two insertion
// rounds, two static coupling rounds; its solver steps are the DEM steps of these phases. Each
// round's bed forces take two windows: a support tolerance no window meets (1e-6 of the bed's
// weight) and at most two windows, so that the phases' steps are known and a file can fall in a
// round's second window (the window's count and outcome restored).
std::vector<io::Override> tiny_static_pipe() {
  auto o = tiny_pipe(false);  // later overrides win: the coupled steps' keys go unused
  o.insert(o.end(), {{"run.insertion_rounds", "2"},
                     {"run.static_iterations", "2"},
                     {"run.measure_time", "0"},
                     {"run.static_support_tolerance", "1e-6"},
                     {"run.static_max_windows", "2"}});
  return o;
}
const std::vector<std::string> kStaticPipeClock = {"wall_time_s", "factorise_time_s",
                                                   "analyse_time_s", "fem_assemble_time_s",
                                                   "fem_linear_solve_time_s"};
}  // namespace

// Its DEM steps (dt 0.124 ms): the settling rounds 1-405 and 406-810 (neither bed at rest, each
// its 0.05 s), then two static coupling rounds of a bed-forces phase of two 81-step windows
// (10 ms each) and a re-settling phase of 81 steps: 811-972 (windows 811-891, 892-972),
// 973-1053, 1054-1215, 1216-1296. A run writes a file every N steps: its last is the one resumed.
TEST_CASE("a filled pipe without coupled steps resumes bitwise in its settling rounds",
          "[restart][pipe][two_cores]") {
  // The file at step 700, in the second round, after its insertion (particles and RNG from the
  // file, the round's start and the last insertion's unplaced count bound).
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_static_pipe(), 700,
                                          "beltlab_restart_pipe_settling", 1,
                                          kStaticPipeClock) == 1);
}

TEST_CASE("a filled pipe without coupled steps resumes bitwise in its static coupling",
          "[restart][pipe][two_cores]") {
  // At step 1100, inside the second round's bed forces: after the first static solve (belt x,
  // friction history, solver counts, the last roll forces restored), with the mean node forces
  // of its first window half summed. At step 900, in the first round's second window (the
  // first window's count and outcome restored). At step 972, the last of the first round's bed
  // forces: the resumed run enters the phase after its last step and does its static solve.
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_static_pipe(), 1100,
                                          "beltlab_restart_pipe_static", 1, kStaticPipeClock) == 4);
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_static_pipe(), 900,
                                          "beltlab_restart_pipe_static_window", 1,
                                          kStaticPipeClock) == 2);
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_static_pipe(), 972,
                                          "beltlab_restart_pipe_static_end", 1,
                                          kStaticPipeClock) == 2);
}

TEST_CASE(
    "a filled pipe without coupled steps killed by SIGKILL in its static coupling and resumed "
    "gives the unbroken run's HDF5 file bitwise",
    "[restart][pipe][cli][two_cores]") {
  // The one file at DEM step 1100 (of 1296), inside the second static coupling round.
  CHECK(check_pipe_killed_and_resumed(tiny_static_pipe(), 1100,
                                      "beltlab_restart_kill_static_pipe") == 4);
}
