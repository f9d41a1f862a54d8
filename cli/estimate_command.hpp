#pragma once
// `beltlab estimate RIG.toml [--rom ROM.h5] [--set key=value]... [--json FILE] [--overwrite]`: the
// analytic baselines for a troughed rig (baselines/): Krause-Hettler idler loads, DIN 22101 sag
// and Hettler's flexure resistance over a grid of pretensions and belt speeds, CEMA idler load;
// with --rom, the reduced model's prediction with its 95 % interval beside each output's
// baseline at the rig's design point, and where the design lies against the training ranges.
// The rig file's keys, units and ranges: docs/baselines.md; an example: data/rigs/hettler_rig.toml.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace beltlab::cli {

struct EstimateArgs {
  std::string config;
  std::string json;
  std::string rom;  // reduced model file (beltlab fit --out); empty: the baselines only
  std::vector<std::string> sets;
  bool overwrite = false;
  CLI::App* command = nullptr;  // the subcommand, to test whether it was chosen
};

/// Registers the subcommand; `args` must outlive app.parse().
void add_estimate_command(CLI::App& app, EstimateArgs& args);

/// Runs it: prints the estimates, writes the JSON report if asked. Bad input throws InputError,
/// an existing --json file without --overwrite OutputError (main maps them to exit codes 2, 3).
int run_estimate(const EstimateArgs& args, const std::string& command_line);

}  // namespace beltlab::cli
