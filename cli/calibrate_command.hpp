#pragma once
// `beltlab calibrate CONFIG.toml --json FILE [--runs FILE] [--threads N] [--seed N] [--budget N]
// [--overwrite] [--fresh] [--quiet]`: DEM micro-parameters from measured bulk tests
// (calibration/, docs/calibration.md): the JSON report and the HDF5 file of every DEM run
// (default <json stem>_runs.h5, reused on restart). Under mpirun the DEM runs are spread over
// the ranks (docs/cluster.md). Exit status 0 when every target is met, 5 when not (budget spent
// or not reachable; the report says which).
#include <CLI/CLI.hpp>
#include <string>

namespace beltlab::cli {

struct CalibrateArgs {
  std::string config, json, runs;  // runs empty: <json stem>_runs.h5
  std::string material_out;        // empty: no calibrated material file
  int threads = 0;                 // 0: the config's
  unsigned long long seed = 0;
  int budget = 0;
  bool overwrite = false, fresh = false, quiet = false;
  CLI::App* command = nullptr;
  CLI::Option* seed_option = nullptr;    // given: overrides the config's seed
  CLI::Option* budget_option = nullptr;  // given: overrides the config's budget
};

/// Registers the subcommand; `args` must outlive app.parse().
void add_calibrate_command(CLI::App& app, CalibrateArgs& args);
/// Runs it (rank 0 under MPI; main() lets the other ranks serve).
int run_calibrate_command(const CalibrateArgs& args, const std::string& command_line);

}  // namespace beltlab::cli
