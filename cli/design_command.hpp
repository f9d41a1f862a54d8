#pragma once
// `beltlab design DESIGN.toml [--rom ROM.h5] [--json FILE] [--out DIR] [--runs RUNS.h5] [--quick]
// [--no-check] [--set key=value]... [--threads N] [--overwrite]`: the designer (designer/,
// docs/designer.md). Optimises idler spacing, pretension and the belt on the reduced model (or the
// analytic baselines without --rom), checks the optimum with the full model (a trust region with
// --runs), prints the summary, writes the JSON report and the plots.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace beltlab::cli {

struct DesignArgs {
  std::string design, rom, json, out, runs;
  std::vector<std::string> sets;
  int threads = 0;  // 0: the design file's check.threads
  bool quick = false, no_check = false, overwrite = false;
  CLI::App* command = nullptr;
};

void add_design_command(CLI::App& app, DesignArgs& args);
/// Exit status: 0 a feasible design, 5 none (the report names the constraints that cannot hold).
/// Bad input throws InputError (exit 2), an existing output without --overwrite OutputError (3).
int run_design(const DesignArgs& args, const std::string& command_line);

}  // namespace beltlab::cli
