#pragma once
// What the restart and stop tests share: running beltlab with its output in a log, comparing two
// results files dataset by dataset, killing a run at a given restart file and resuming it.
#include <signal.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../cli/cli_test_support.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/restart_file.hpp"

namespace beltlab_test {

namespace fs = std::filesystem;
namespace io = beltlab::io;
namespace fullmodel = beltlab::fullmodel;

/// `beltlab run` of a small heap: 300 beads at 5 MPa, fill 0.04 s, lift at 0.1 m/s, heap up to
/// 0.2 s; a few seconds at two threads. Its restart files at every 2000 steps are about 0.15 MB.
inline const std::string kSmallHeapRun =
    "run " + scenes +
    "repose.toml --set repose.particles=300 --set materials.grit.youngs_modulus=5.0e6 "
    "--set repose.cylinder_radius=0.012 "
    "--set repose.cylinder_height=0.05 --set repose.settle_time=0.04 "
    "--set repose.lift_speed=0.1 --set repose.heap_settle_time=0.2 --threads 2 --quiet";

/// Runs `beltlab ARGS`, its output into `log`; returns the exit code.
inline int shell(const std::string& args, const fs::path& log) {
  const auto r = beltlab_test::run_beltlab(args);
  std::ofstream(log) << r.output;
  return r.code;
}

// Every dataset under /results, /time_series and /fields equal to the last bit (bytes), except
// wall-clock figures and the memory statistic (vector capacities depend on the history of
// allocations); prints the first difference.
inline const char* const kCompareH5 = R"(
import h5py, sys
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
clock = ('wall_time', 'cpu_time', 'insertion_time', 'steps_per_s', 'steps_per_cpu_s',
         'memory_bytes', 'factorise_time', 'analyse_time', 'assemble_time', 'solve_time',
         'time_share')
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

inline bool same_hdf5(const fs::path& a, const fs::path& b, const fs::path& dir) {
  std::ofstream(dir / "compare.py") << kCompareH5;
  const std::string cmd =
      "/usr/bin/python3 " + (dir / "compare.py").string() + " " + a.string() + " " + b.string();
  return std::system(cmd.c_str()) == 0;
}

// Runs `beltlab ARGS` (beltlab_test::start_beltlab, its output into `log`) and kills it by
// SIGKILL as soon as its restart file `restart` is at phase `phase` (or later) and solver step
// `step` (or later); phase 0 and step 0: as soon as the file exists.
inline void kill_at_restart_file(const std::string& args, const fs::path& restart,
                                 const fs::path& log, int phase = 0, long long step = 0) {
  const pid_t pid = beltlab_test::start_beltlab(args, log);
  REQUIRE(pid > 0);
  const bool reached = beltlab_test::wait_for([&] {
    if (!fs::exists(restart)) return false;
    // Renamed into place whole: every file seen is complete.
    const io::RestartFile r = io::read_restart_file(restart);
    return r.cursor.phase >= phase && r.step_count >= step;
  });
  kill(pid, SIGKILL);
  INFO(text_of(log));
  REQUIRE(reached);
  REQUIRE(beltlab_test::wait_exit_code(pid) == 128 + SIGKILL);  // killed, not ended
}

// `scene_file` with `overrides` at `threads` threads: an unbroken run, then the same with a
// restart file every `every` solver steps, killed by SIGKILL once its file is at phase `phase`
// and step `step` or later (kill_at_restart_file); resumed from it, the HDF5 files compared.
// Returns the phase of the file.
inline int check_killed_and_resumed(const std::string& scene_file,
                                    const std::vector<io::Override>& overrides, int threads,
                                    long long every, const std::string& dir_name, int phase = 0,
                                    long long step = 0) {
  const ScratchDir scratch(dir_name);
  const fs::path& dir = scratch.path;
  std::string run =
      "run " + scenes + scene_file + " --threads " + std::to_string(threads) + " --quiet";
  for (const auto& o : overrides) run += " --set " + o.key + "=" + o.value;
  const fs::path full = dir / "full.h5", resumed = dir / "resumed.h5", ckpt = dir / "run.restart";
  REQUIRE(shell(run + " --out " + full.string(), dir / "full.log") == 0);
  kill_at_restart_file(run + " --out " + resumed.string() + " --checkpoint-every " +
                           std::to_string(every) + " --checkpoint " + ckpt.string(),
                       ckpt, dir / "killed.log", phase, step);
  REQUIRE(!fs::exists(resumed));
  const auto r = fullmodel::load_restart(ckpt).options.resume;
  INFO("killed with its restart file at solver step " << r->step_count << ", phase "
                                                      << r->cursor.phase);
  REQUIRE(shell("run --resume " + ckpt.string() + " --quiet", dir / "resume.log") == 0);
  CHECK(same_hdf5(full, resumed, dir));
  return r->cursor.phase;
}

}  // namespace beltlab_test
