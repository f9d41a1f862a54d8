#pragma once
// The reduced model's commands (rom/, docs/rom.md):
//   beltlab fit RUNS.h5 --out ROM.h5 [--json FILE] [--folds K] [--seed N] [--overwrite]
//       fits the reduced model to a training file and reports its error on runs it never saw;
//   beltlab predict ROM.h5 [--set key=value]... [--json FILE] [--strict]
//       evaluates it at one design (the training plan's base design with the keys set).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace beltlab::cli {

struct FitArgs {
  std::string runs, out, json, fine;
  int folds = 5;
  unsigned long long seed = 1;
  bool overwrite = false, include_unbalanced = false;
  CLI::App* command = nullptr;
};
void add_fit_command(CLI::App& app, FitArgs& args);
int run_fit(const FitArgs& args, const std::string& command_line);

struct PredictArgs {
  std::string rom, json;
  std::vector<std::string> sets;
  bool strict = false, overwrite = false;
  CLI::App* command = nullptr;
};
void add_predict_command(CLI::App& app, PredictArgs& args);
int run_predict(const PredictArgs& args, const std::string& command_line);

}  // namespace beltlab::cli
