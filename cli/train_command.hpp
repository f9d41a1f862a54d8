#pragma once
// `beltlab train PLAN.toml --out runs.h5 [--overwrite] [--threads N] [--quiet]`: the training
// runs of the reduced model (rom/trainer.hpp, docs/rom.md). Resumes a killed training from its
// file; under mpirun the runs spread over the ranks.
#include <CLI/CLI.hpp>
#include <string>

namespace beltlab::cli {

struct TrainArgs {
  std::string plan, out;
  std::string reuse;  // another training file whose runs at this plan's points are taken
  int threads = 0;
  int adaptive = 0, adaptive_base = 0;
  bool overwrite = false, quiet = false;
  bool retry_failed = false;  // run the stored failed runs again
  bool list = false;          // print the plan's design points and stop
  CLI::App* command = nullptr;
};

void add_train_command(CLI::App& app, TrainArgs& args);
/// Exit status: 0 every run done, 5 some runs stopped unstable (flagged in the file).
int run_train(const TrainArgs& args);

}  // namespace beltlab::cli
