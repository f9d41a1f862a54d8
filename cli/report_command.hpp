#pragma once
// `beltlab report KIND ...`: the reduced model's reports (rom/rom_reports.hpp, docs/rom.md),
// a table on standard output, JSON (--json) and a PNG (--png, scripts/plot_rom_report.py):
//   beltlab report error-vs-time --reference FINE.runs.h5 --level NAME=RUNS.h5... --rom ROM.h5
//   beltlab report learning-curve RUNS.h5 [--sizes 8,16,32,64] [--adaptive-base K]
//   beltlab report multi-fidelity --fine RUNS.h5 --coarse RUNS.h5 [--budgets 8,16,32]
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace beltlab::cli {

struct ReportArgs {
  CLI::App* command = nullptr;
  CLI::App *error_vs_time = nullptr, *learning_curve = nullptr, *multi_fidelity = nullptr;
  std::string reference, rom, runs, fine, coarse, json, png;
  std::vector<std::string> levels;  // NAME=FILE
  std::vector<int> sizes{8, 16, 32, 64}, budgets{8, 16, 32};
  int adaptive_base = 16, adaptive_step = 4, folds = 5;
  unsigned long long seed = 1;
  bool overwrite = false;
};
void add_report_command(CLI::App& app, ReportArgs& args);
int run_report(const ReportArgs& args, const std::string& command_line);

}  // namespace beltlab::cli
