// Restart files (docs/restart.md): a run killed by SIGKILL and resumed gives, bit for bit, the
// results of an unbroken run with the same thread count; what cannot be combined says so.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace beltlab;

namespace {

using beltlab_test::fresh_dir;
using beltlab_test::scenes;
using beltlab_test::text_of;

int shell(const std::string& args, const fs::path& log) {
  const auto r = beltlab_test::run_beltlab(args);
  std::ofstream(log) << r.output;
  return r.code;
}

// Every dataset under /results, /time_series and /fields equal to the last bit (bytes), except
// wall-clock figures and the memory statistic (vector capacities depend on the history of
// allocations); prints the first difference.
const char* kCompareH5 = R"(
import h5py, sys
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
clock = ('wall_time', 'cpu_time', 'insertion_time', 'steps_per_s', 'steps_per_cpu_s',
         'memory_bytes', 'factorise_time', 'analyse_time', 'time_share')
def walk(g, path, out):
    for k in g:
        p = path + '/' + k
        if isinstance(g[k], h5py.Group): walk(g[k], p, out)
        elif not any(c in k for c in clock): out[p] = g[k][()]
def raw(v):  # strings are object arrays: compare their values, not their pointers
    if getattr(v, 'dtype', None) is not None and v.dtype.kind == 'O': return repr(v.tolist()).encode()
    return v.tobytes() if hasattr(v, 'tobytes') else repr(v).encode()
for top in ('results', 'time_series', 'fields'):
    da, db = {}, {}
    walk(a[top], top, da); walk(b[top], top, db)
    if sorted(da) != sorted(db): sys.exit('datasets differ: %s' % sorted(set(da) ^ set(db)))
    for k in da:
        if raw(da[k]) != raw(db[k]): sys.exit('differs: ' + k)
if a['stats'].attrs['steps'] != b['stats'].attrs['steps']: sys.exit('steps differ')
print('identical:', len(a['fields/final/particles/position']), 'particles')
)";

bool same_hdf5(const fs::path& a, const fs::path& b, const fs::path& dir) {
  std::ofstream(dir / "compare.py") << kCompareH5;
  const std::string cmd =
      "/usr/bin/python3 " + (dir / "compare.py").string() + " " + a.string() + " " + b.string();
  return std::system(cmd.c_str()) == 0;
}

// Starts `beltlab ARGS` without a shell (ARGS split at spaces, no quoting needed for values like
// [0.04]) and returns its process id.
pid_t start_beltlab(const std::string& args) {
  std::vector<std::string> words{BELTLAB_BINARY};
  std::istringstream ws(args);
  for (std::string w; ws >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, BELTLAB_BINARY, nullptr, nullptr, argv.data(), environ) == 0);
  return pid;
}

// Runs `beltlab ARGS` (as start_beltlab) and kills it by SIGKILL as soon as the restart file
// `restart` exists.
void kill_at_first_restart_file(const std::string& args, const fs::path& restart) {
  const pid_t pid = start_beltlab(args);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(restart) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  REQUIRE(kill(pid, SIGKILL) == 0);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
}
}  // namespace

TEST_CASE("a run killed by SIGKILL and resumed gives the unbroken run's results bitwise",
          "[restart][cli]") {
  const fs::path dir = fresh_dir("beltlab_restart_kill");
  // A small heap: fill 0.04 s, lift 0.5 s at 0.1 m/s, heap up to 0.2 s; about 4 s per run.
  const std::string run =
      "run " + scenes +
      "repose.toml --set repose.particles=300 --set repose.cylinder_radius=0.012 "
      "--set repose.cylinder_height=0.05 --set repose.settle_time=0.04 "
      "--set repose.lift_speed=0.1 --set repose.heap_settle_time=0.2 "
      "--set output.series_every=50 --threads 2 --seed 7 --quiet";
  const fs::path full = dir / "full.h5", resumed = dir / "resumed.h5", ckpt = dir / "run.restart";
  REQUIRE(shell(run + " --out " + full.string(), dir / "full.log") == 0);

  // The same run with restart files, killed as soon as the first one exists.
  kill_at_first_restart_file(run + " --out " + resumed.string() + " --checkpoint-every 2000 " +
                                 "--checkpoint " + ckpt.string(),
                             ckpt);
  REQUIRE(!fs::exists(resumed));  // killed mid-run: no results yet
  const auto restart = fullmodel::load_restart(ckpt);
  INFO("killed at step " << restart.options.resume->step_count << ", phase "
                         << restart.options.resume->cursor.phase);
  CHECK(restart.options.resume->cursor.phase >= 1);  // past the fill: a phase was skipped

  // Resumed from the file alone: scene, seed, threads and --out come from it.
  REQUIRE(shell("run --resume " + ckpt.string() + " --quiet", dir / "resume.log") == 0);
  REQUIRE(fs::exists(resumed));
  CHECK(same_hdf5(full, resumed, dir));
}

namespace {
// Runs `scene` with restart files, then resumes from the last one and compares the records.
// clock_keys: the scene's wall-clock results, left out of the comparison with packing's.
// Returns the phase of the restart file it resumed from.
int check_resume_from_last_checkpoint(const std::string& file,
                                      const std::vector<io::Override>& overrides, long long every,
                                      const std::string& dir_name, int threads = 2,
                                      const std::vector<std::string>& clock_keys = {}) {
  const fs::path dir = fresh_dir(dir_name);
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
          "[restart]") {
  check_resume_from_last_checkpoint("wall_friction.toml",
                                    {{"wall_friction.particles", "300"},
                                     {"wall_friction.settle_time", "0.06"},
                                     {"wall_friction.load_time", "0.03"},
                                     {"wall_friction.shear_time", "0.06"},
                                     {"wall_friction.batches", "2"}},
                                    3000, "beltlab_restart_wall_friction");
}

TEST_CASE("shear_cell resumes bitwise (layers, dead-load lid, load ramp and samples restored)",
          "[restart][shear_cell]") {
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

TEST_CASE("packing resumes bitwise", "[restart]") {
  check_resume_from_last_checkpoint("packing.toml",
                                    {{"packing.particles", "300"},
                                     {"packing.box_size", "[0.04, 0.04, 0.1]"},
                                     {"packing.fill_top", "0.08"},
                                     {"packing.settle_time", "0.03"},
                                     {"packing.measure_time", "0.01"}},
                                    1000, "beltlab_restart_packing");
}

TEST_CASE("VTK output with restart files (--vtk, --checkpoint-every) is refused before the run",
          "[restart][cli]") {
  // Every scene resumes; what stays refused is the VTK output, whose .pvd frame lists are not in
  // the restart file.
  const fs::path dir = fresh_dir("beltlab_restart_refuse");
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

TEST_CASE("a truncated or foreign restart file is refused with the reason", "[restart]") {
  const fs::path dir = fresh_dir("beltlab_restart_bad");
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
// Full Newton in the coupled steps: the modified Newton's held factorisation is not in the
// restart file (a resumed run refactorises, docs/restart.md), so only full Newton resumes bitwise.
const std::vector<io::Override> kFullNewton = {{"coupling.reuse_factorisation", "false"},
                                               {"coupling.symmetric_iteration_matrix", "false"}};
const std::vector<std::string> kTroughClock = {"wall_time_s",    "factorise_time_s",
                                               "analyse_time_s", "time_share_fem",
                                               "time_share_dem", "time_share_transfer"};
}  // namespace

namespace {
// An unbroken run (one thread, seed 3) writing a restart file every `every` solver steps, and the
// run resumed from its last one, for the tests that compare them within a tolerance.
struct ResumedPair {
  io::RunRecord full, again;
  std::string checkpoint;  // the restart file
};
ResumedPair run_and_resume_last_checkpoint(const std::string& scene_file,
                                           const std::vector<io::Override>& overrides,
                                           long long every, const std::string& dir_name) {
  const fs::path dir = fresh_dir(dir_name);
  auto scene = fullmodel::load_scene(scenes + scene_file, overrides);
  fullmodel::RunOptions opt{.threads = 1, .seed = 3};
  opt.checkpoint_every = every;
  opt.checkpoint_file = (dir / "run.restart").string();
  ResumedPair p{fullmodel::run_scene(scene, opt), {}, opt.checkpoint_file};
  auto r = fullmodel::load_restart(opt.checkpoint_file);
  p.again = fullmodel::run_scene(r.scene, r.options);
  REQUIRE(p.again.stats.steps == p.full.stats.steps);
  return p;
}
}  // namespace

TEST_CASE("trough resumes bitwise in its transport and in its window (full Newton)",
          "[restart][trough]") {
  // Every 45 coupled steps: the last file is in the transport (loading skipped); every 30: in
  // the window (two phases skipped, window statistics restored).
  CHECK(check_resume_from_last_checkpoint("trough.toml", tiny_trough(kFullNewton), 45,
                                          "beltlab_restart_trough_transport", 1,
                                          kTroughClock) == 1);
  CHECK(check_resume_from_last_checkpoint("trough.toml", tiny_trough(kFullNewton), 30,
                                          "beltlab_restart_trough_window", 1, kTroughClock) == 2);
}

TEST_CASE("trough with modified Newton resumes within the Newton tolerance", "[restart][trough]") {
  // The default coupled solver reuses factorisations over steps; a resumed run starts with a
  // new one, so its iterates differ from the unbroken run's within the Newton tolerance (1e-9 of
  // the force scale) and the bulk carries the difference on. Measured here: 4e-9 relative in the
  // load ratio, 6e-9 in the roll reaction sum (one Newton iteration fewer, one CHOLMOD
  // factorisation more); 1e-5 leaves room for the bulk's growth of it, deterministic here.
  // The coupled steps run at a Newton tolerance of 1e-9 here: at the default 1e-6 the two runs
  // part by 4e-5 to 8e-5 in these figures (the bulk grows the difference), which tells less.
  const auto [full, again, checkpoint] = run_and_resume_last_checkpoint(
      "trough.toml", tiny_trough({{"coupling.newton_tolerance", "1e-9"}}), 30,
      "beltlab_restart_trough_modified");
  for (const char* k : {"load_ratio", "roll_reaction_sum_N", "sag_max_m", "bulk_weight_on_belt_N"})
    CHECK_THAT(again.real(k), Catch::WithinRel(full.real(k), 1e-5));

  // A file from another version: a missing variable is named; a cut solver state is refused.
  const fs::path dir = fs::path(checkpoint).parent_path();
  io::RestartFile bad = io::read_restart_file(checkpoint);
  bad.variables.erase("x_window");
  io::write_restart_file(bad, dir / "old.restart");
  auto old = fullmodel::load_restart(dir / "old.restart");
  CHECK_THROWS_WITH(fullmodel::run_scene(old.scene, old.options),
                    Catch::Contains("variable 'x_window' of scene 'trough' is missing"));
  bad = io::read_restart_file(checkpoint);
  bad.solver_state.resize(100);  // inside the belt state
  io::write_restart_file(bad, dir / "cut.restart");
  auto cut = fullmodel::load_restart(dir / "cut.restart");
  CHECK_THROWS_WITH(fullmodel::run_scene(cut.scene, cut.options),
                    Catch::Contains("coupled belt state: file is truncated"));
}

TEST_CASE("a restart file of another scene is refused, naming both", "[restart][trough]") {
  const fs::path dir = fresh_dir("beltlab_restart_foreign_scene");
  const auto resume =
      fullmodel::load_restart(tiny_packing_restart(dir / "packing.restart")).options;
  auto trough = fullmodel::load_scene(scenes + "trough.toml", tiny_trough({}));
  CHECK_THROWS_WITH(fullmodel::run_scene(trough, resume),
                    Catch::Contains("restart file of scene 'packing' given for scene 'trough'"));
}

TEST_CASE("impact resumes bitwise inside a contact (contact recorder restored)",
          "[restart][impact]") {
  // 1200 steps of 0.1 us: the head-on pair touches from step 500 to 823, the bead the plate
  // from 707 to 1045 (contact durations 32 and 34 us); the one restart file, at step 900, has
  // one contact ended and one under way.
  check_resume_from_last_checkpoint("impact.toml", {{"impact.duration", "1.2e-4"}}, 900,
                                    "beltlab_restart_impact", 1);
}

TEST_CASE("slice resumes bitwise in its transport (bins and balances restored)",
          "[restart][slice]") {
  const fs::path dir = fresh_dir("beltlab_restart_slice_belt");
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
      {"run.series_every", "2"}};
  if (full_newton) o.insert(o.end(), kFullNewton.begin(), kFullNewton.end());
  return o;
}
}  // namespace

TEST_CASE("pipe resumes bitwise in its coupling and in its window (full Newton)",
          "[restart][pipe]") {
  // Every 25 coupled steps: the one file is in the coupling (step 25); every 35: in the window
  // (step 35, window statistics restored, balances not reset again).
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_pipe(), 25,
                                          "beltlab_restart_pipe_couple", 1, kTroughClock) == 0);
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_pipe(), 35,
                                          "beltlab_restart_pipe_window", 1, kTroughClock) == 1);
}

namespace {
// The pipe with `overrides`, one thread: an unbroken run, then the same with a restart file every
// `every` solver steps, killed by SIGKILL at the first; resumed from it, the HDF5 files compared.
// Returns the phase of the file.
int check_pipe_killed_and_resumed(const std::vector<io::Override>& overrides, long long every,
                                  const std::string& dir_name) {
  const fs::path dir = fresh_dir(dir_name);
  std::string run = "run " + scenes + "pipe.toml --threads 1 --quiet";
  for (const auto& o : overrides) run += " --set " + o.key + "=" + o.value;
  const fs::path full = dir / "full.h5", resumed = dir / "resumed.h5", ckpt = dir / "run.restart";
  int status = 0;
  waitpid(start_beltlab(run + " --out " + full.string()), &status, 0);
  REQUIRE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  kill_at_first_restart_file(run + " --out " + resumed.string() + " --checkpoint-every " +
                                 std::to_string(every) + " --checkpoint " + ckpt.string(),
                             ckpt);
  REQUIRE(!fs::exists(resumed));
  const int phase = fullmodel::load_restart(ckpt).options.resume->cursor.phase;
  REQUIRE(shell("run --resume " + ckpt.string() + " --quiet", dir / "resume.log") == 0);
  CHECK(same_hdf5(full, resumed, dir));
  return phase;
}
}  // namespace

TEST_CASE(
    "a pipe run killed by SIGKILL in its coupled steps and resumed gives the unbroken run's "
    "HDF5 file bitwise",
    "[restart][pipe][cli]") {
  // Killed in the coupling, at or after its 25th coupled step (of 40).
  CHECK(check_pipe_killed_and_resumed(tiny_pipe(), 25, "beltlab_restart_kill_pipe") == 0);
}

TEST_CASE("pipe with modified Newton resumes within the Newton tolerance", "[restart][pipe]") {
  // As the trough's: the resumed run refactorises at its first coupled step (the held
  // factorisation is not in the restart file), its iterates differ from the unbroken run's
  // within the Newton tolerance (1e-9 of the force scale) and the bulk carries the difference
  // on. Measured here, resumed in the window at step 35 of 40: 4e-10 relative in the vertical
  // roll reaction sum, 1.4e-10 in the middle panel's sum, 1.7e-9 in the dissipated energy;
  // 1e-5 leaves room for the bulk's growth of it, as the trough's test. The lateral sum is
  // near zero: compared against the vertical one.
  const auto [full, again, checkpoint] = run_and_resume_last_checkpoint(
      "pipe.toml", tiny_pipe(false), 35, "beltlab_restart_pipe_modified");
  for (const char* k :
       {"roll_reaction_sum_z_N", "middle_panel_normal_sum_N", "energy_dissipated_J"})
    CHECK_THAT(again.real(k), Catch::WithinRel(full.real(k), 1e-5));
  CHECK_THAT(again.real("roll_reaction_sum_y_N"),
             Catch::WithinAbs(full.real("roll_reaction_sum_y_N"),
                              1e-5 * full.real("roll_reaction_sum_z_N")));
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
                                                   "analyse_time_s"};
}  // namespace

// Its DEM steps (dt 0.124 ms): the settling rounds 1-405 and 406-810 (neither bed at rest, each
// its 0.05 s), then two static coupling rounds of a bed-forces phase of two 81-step windows
// (10 ms each) and a re-settling phase of 81 steps: 811-972 (windows 811-891, 892-972),
// 973-1053, 1054-1215, 1216-1296. A run writes a file every N steps: its last is the one resumed.
TEST_CASE("a filled pipe without coupled steps resumes bitwise in its settling rounds",
          "[restart][pipe]") {
  // The file at step 700, in the second round, after its insertion (particles and RNG from the
  // file, the round's start and the last insertion's unplaced count bound).
  CHECK(check_resume_from_last_checkpoint("pipe.toml", tiny_static_pipe(), 700,
                                          "beltlab_restart_pipe_settling", 1,
                                          kStaticPipeClock) == 1);
}

TEST_CASE("a filled pipe without coupled steps resumes bitwise in its static coupling",
          "[restart][pipe]") {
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
    "[restart][pipe][cli]") {
  // The one file at DEM step 1100 (of 1296), inside the second static coupling round.
  CHECK(check_pipe_killed_and_resumed(tiny_static_pipe(), 1100,
                                      "beltlab_restart_kill_static_pipe") == 4);
}
