#pragma once
// `beltlab study NAME|FILE.toml --out DIR [--quick] [--set key=value]... [--threads N] [--seed N]
// [--overwrite] [--no-plots] [--quiet]`: a built-in parameter study of the seed papers
// (studies/study_definition.hpp: seed001, seed000) or a user's study file
// (studies/study_file.hpp, docs/studies.md). Under mpirun the points are spread over the
// ranks (docs/cluster.md). Exit codes as `run`; 5 when points failed or the plots could not be
// made (the data are written).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace beltlab::cli {

struct StudyArgs {
  std::string name, out, data_dir;
  std::vector<std::string> sets, only;
  int threads = 0;
  unsigned long long seed = 1;
  bool quick = false, overwrite = false, no_plots = false, quiet = false;
  CLI::App* command = nullptr;
};

/// Registers the subcommand; `args` must outlive app.parse().
void add_study_command(CLI::App& app, StudyArgs& args);
/// Runs it (rank 0 under MPI; main() lets the other ranks serve).
int run_study_command(const StudyArgs& args, const std::string& command_line);

}  // namespace beltlab::cli
