#include "report_command.hpp"

#include <cstdio>
#include <cstdlib>

#include "beltlab/version.hpp"
#include "core/error.hpp"
#include "fullmodel/io/output_files.hpp"
#include "rom/reduced_model.hpp"
#include "rom/rom_reports.hpp"
#include "rom/training_runs.hpp"

#ifndef BELTLAB_PLOT_ROM_SCRIPT
#define BELTLAB_PLOT_ROM_SCRIPT "scripts/plot_rom_report.py"
#endif

namespace beltlab::cli {

void add_report_command(CLI::App& app, ReportArgs& a) {
  a.command = app.add_subcommand("report", "the reduced model's reports (docs/rom.md)");
  a.command->require_subcommand(1);
  const auto common = [&](CLI::App* c) {
    c->add_option("--json", a.json, "JSON report");
    c->add_option("--png", a.png, "plot (PNG)");
    c->add_option("--folds", a.folds, "k of the k-fold cross-validation")->check(CLI::Range(2, 100));
    c->add_option("--seed", a.seed, "folds and the optimiser's starts");
    c->add_flag("--overwrite", a.overwrite, "replace existing output files");
  };
  a.error_vs_time = a.command->add_subcommand(
      "error-vs-time", "every model level's error against the finest, and its time per evaluation");
  a.error_vs_time->add_option("--reference", a.reference, "finest training file (held-out runs)")
      ->required();
  a.error_vs_time->add_option("--level", a.levels, "NAME=FILE, another fidelity (repeatable)");
  a.error_vs_time->add_option("--rom", a.rom, "reduced model file")->required();
  common(a.error_vs_time);
  a.learning_curve = a.command->add_subcommand(
      "learning-curve", "held-out error against runs: space-filling and adaptive designs");
  a.learning_curve->add_option("runs", a.runs, "training file")->required();
  a.learning_curve->add_option("--sizes", a.sizes, "space-filling sizes (first k runs)")
      ->delimiter(',');
  a.learning_curve->add_option("--adaptive-base", a.adaptive_base,
                               "the adaptive runs' base: the first K training runs");
  a.learning_curve->add_option("--adaptive-step", a.adaptive_step, "adaptive runs between points");
  common(a.learning_curve);
  a.multi_fidelity = a.command->add_subcommand(
      "multi-fidelity", "fine-only against co-kriging of fine on coarse runs at equal run time");
  a.multi_fidelity->add_option("--fine", a.fine, "fine training file")->required();
  a.multi_fidelity->add_option("--coarse", a.coarse, "coarse training file")->required();
  a.multi_fidelity->add_option("--budgets", a.budgets, "budgets in fine runs")->delimiter(',');
  common(a.multi_fidelity);
}

namespace {

/// The first output's key in a row's "outputs" (for the printed table's columns).
void print_levels(const toml::array& rows) {
  std::printf("  %-28s %14s", "level", "s / evaluation");
  const auto* first = rows.empty() ? nullptr : rows[0].as_table();
  std::vector<std::string> names;
  if (first)
    for (auto&& [k, v] : *(*first)["outputs"].as_table()) names.push_back(std::string(k.str()));
  for (const auto& n : names) std::printf(" %14.14s", n.c_str());
  std::printf("\n");
  for (const auto& row : rows) {
    const auto& t = *row.as_table();
    std::printf("  %-28s %14.3g", t["level"].value_or(std::string()).c_str(),
                t["wall_time_per_evaluation_s"].value_or(0.0));
    for (const auto& n : names) {
      const auto* o = t["outputs"][n].as_table();
      const double e = o ? (*o)["rms_relative_error"].value_or(
                               (*o)["rms_relative_std_error"].value_or(0.0))
                         : 0.0;
      std::printf(" %13.2f%%", 100 * e);
    }
    std::printf("\n");
  }
}

void print_curve(const char* title, const toml::array& points) {
  std::printf("  %s:\n", title);
  for (const auto& p : points) {
    const auto& t = *p.as_table();
    std::printf("    %4lld runs:", static_cast<long long>(t["runs"].value_or(0)));
    for (auto&& [k, v] : *t["outputs"].as_table())
      std::printf(" %s %.2f%%", std::string(k.str()).c_str(),
                  100 * (*v.as_table())["heldout_rms_relative_error"].value_or(0.0));
    std::printf("\n");
  }
}

}  // namespace

int run_report(const ReportArgs& a, const std::string& command_line) {
  if (!a.json.empty()) io::check_output_path(a.json, a.overwrite, "--json");
  if (!a.png.empty()) io::check_output_path(a.png, a.overwrite, "--png");
  rom::ReducedModelOptions o;
  o.folds = a.folds;
  o.seed = a.seed;
  toml::table report{{"code_version", std::string(kGitVersion)},
                     {"command_line", command_line},
                     {"created_utc", io::utc_now_iso8601()}};
  if (*a.error_vs_time) {
    const rom::FidelityLevel reference{"reference", rom::read_training_runs(a.reference)};
    std::vector<rom::FidelityLevel> levels;
    for (const auto& l : a.levels) {
      const auto eq = l.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--level " + l + ": give NAME=FILE (e.g. coarse=coarse.runs.h5)");
      levels.push_back({l.substr(0, eq), rom::read_training_runs(l.substr(eq + 1))});
    }
    const rom::ReducedModel model = rom::ReducedModel::read(a.rom);
    toml::table t = rom::error_vs_time(reference, levels, model);
    std::printf("error against run time on %lld held-out designs (reference %s):\n",
                static_cast<long long>(t["designs"].value_or(0)), a.reference.c_str());
    print_levels(*t["levels"].as_array());
    report.insert("report", "error-vs-time");
    report.insert("error_vs_time", std::move(t));
  } else if (*a.learning_curve) {
    const rom::TrainingRuns runs = rom::read_training_runs(a.runs);
    toml::table t = rom::learning_curve(runs, a.sizes, a.adaptive_base, a.adaptive_step, o);
    std::printf("held-out error against full-model runs (%s):\n", a.runs.c_str());
    print_curve("space-filling", *t["space_filling"].as_array());
    print_curve("adaptive", *t["adaptive"].as_array());
    report.insert("report", "learning-curve");
    report.insert("learning_curve", std::move(t));
  } else if (*a.multi_fidelity) {
    const rom::TrainingRuns fine = rom::read_training_runs(a.fine);
    const rom::TrainingRuns coarse = rom::read_training_runs(a.coarse);
    toml::table t = rom::multi_fidelity(fine, coarse, a.budgets, o);
    std::printf("multi-fidelity at equal run time (fine run %.1f s, coarse run %.1f s):\n",
                t["fine_run_s"].value_or(0.0), t["coarse_run_s"].value_or(0.0));
    for (const auto& b : *t["budgets"].as_array()) {
      const auto& bt = *b.as_table();
      std::printf("  budget %lld fine runs (%lld fine + %lld coarse):\n",
                  static_cast<long long>(bt["budget_fine_runs"].value_or(0)),
                  static_cast<long long>(bt["multi_fidelity_fine_runs"].value_or(0)),
                  static_cast<long long>(bt["multi_fidelity_coarse_runs"].value_or(0)));
      for (auto&& [k, v] : *bt["multi_fidelity"].as_table()) {
        const auto* f = bt["fine_only"][k].as_table();
        std::printf("    %-28s fine only %6.2f%%   co-kriging %6.2f%%\n",
                    std::string(k.str()).c_str(),
                    100 * (f ? (*f)["heldout_rms_relative_error"].value_or(0.0) : 0.0),
                    100 * (*v.as_table())["rms_relative_error"].value_or(0.0));
      }
    }
    report.insert("report", "multi-fidelity");
    report.insert("multi_fidelity", std::move(t));
  }
  if (!a.json.empty()) io::write_text_atomically(a.json, io::to_json(report));
  if (!a.png.empty()) {
    if (a.json.empty()) throw InputError("--png needs --json (the plot is made from the JSON)");
    const std::string cmd = std::string("/usr/bin/python3 ") + BELTLAB_PLOT_ROM_SCRIPT + " '" +
                            a.json + "' '" + a.png + "'";
    if (std::system(cmd.c_str()) != 0)
      throw OutputError("--png: the plot script failed (" + cmd + ")");
  }
  return 0;
}

}  // namespace beltlab::cli
