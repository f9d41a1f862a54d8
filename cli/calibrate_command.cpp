#include "calibrate_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "beltlab/version.hpp"
#include "calibration/calibrated_material.hpp"
#include "calibration/calibration_report.hpp"
#include "calibration/calibrator.hpp"
#include "calibration/dem_simulator.hpp"
#include "cli/flag_checks.hpp"
#include "core/error.hpp"
#include "core/stop_request.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/output_lock.hpp"

namespace beltlab::cli {

namespace fs = std::filesystem;
using namespace beltlab::calibration;

namespace {

/// The summary on stdout: status, each parameter, each target, the runs.
void print_summary(const CalibrationSummary& s, const std::string& json) {
  std::printf("calibration %s: %s\n", termination_name(s.termination), s.message.c_str());
  for (const auto& p : s.parameters) {
    std::printf("  %s = %.4g", p.name.c_str(), p.value);
    if (p.std_error)
      std::printf(" +- %.2g%s", *p.std_error,
                  p.caveat.empty() ? "" : " (targets not met: not a confidence interval)");
    if (p.trade_off_range)
      std::printf("  (not identifiable; trade-off range %.3g ... %.3g)", p.trade_off_range->first,
                  p.trade_off_range->second);
    if (p.fixed) std::printf("  (fixed)");
    std::printf("\n");
  }
  for (const auto& t : s.targets) {
    std::printf("  %s: target %.3g +- %.2g, ", t.name.c_str(), t.value, t.uncertainty);
    if (t.verified)
      std::printf("DEM %.3g (%s)\n", t.verified->dem_mean, t.verified->met ? "met" : "not met");
    else  // no verification run of the reported point ran through: say so, not "DEM nan"
      std::printf("not verified by a DEM run (surrogate %.3g)\n", t.surrogate);
  }
  std::printf("  DEM runs %d (%d new, %d reused), wall time %.1f s; report %s\n", s.dem_runs,
              s.dem_runs_new, s.dem_runs_reused, s.wall_time_s, json.c_str());
}

}  // namespace

void add_calibrate_command(CLI::App& app, CalibrateArgs& args) {
  args.command = app.add_subcommand(
      "calibrate", "calibrate DEM friction parameters against angle of repose and wall friction");
  auto* c = args.command;
  c->add_option("config", args.config, "calibration config (TOML)")->required();
  c->add_option("--json", args.json, "JSON report file")->required();
  c->add_option("--runs", args.runs,
                "HDF5 file of all DEM runs (default: <json stem>_runs.h5); reused on restart");
  c->add_option("--threads", args.threads, "OpenMP threads per DEM run")
      ->check(whole_number(1, kMaxThreads));
  args.seed_option = c->add_option("--seed", args.seed, "random seed (design and DEM)")
                         ->check(whole_number(0, kMaxSeed));
  args.budget_option =
      c->add_option("--budget", args.budget, "DEM run budget (overrides the config's)")
          ->check(whole_number(1, 1000000));
  c->add_option("--material-out", args.material_out,
                "write the calibrated material (TOML material file: the particle material, the "
                "calibrated pairs, provenance and uncertainty) for scenes' material_files");
  c->add_flag("--overwrite", args.overwrite, "replace an existing JSON report (and material file)");
  c->add_flag("--fresh", args.fresh, "ignore runs stored in the runs file");
  c->add_flag("--quiet", args.quiet, "no progress lines");
}

int run_calibrate_command(const CalibrateArgs& args, const std::string& command_line) {
  CalibrationConfig cfg = read_calibration_config(args.config);
  if (args.threads > 0) cfg.threads = args.threads;
  if (args.seed_option && args.seed_option->count() > 0) cfg.seed = args.seed;
  if (args.budget_option && args.budget_option->count() > 0) {
    cfg.budget = args.budget;
    cfg.raw["calibration"].as_table()->insert_or_assign("budget",
                                                        static_cast<long long>(args.budget));
    if (std::string why; !cfg.IsValid(&why))
      throw InputError(args.config + ": " + why + " (--budget)");
  }
  if (args.json.empty()) throw InputError("--json: the report file is required");
  const fs::path json = args.json;
  io::check_output_path(json, args.overwrite, "--json");
  if (!args.material_out.empty()) {
    io::check_output_path(args.material_out, args.overwrite, "--material-out");
    check_calibrated_material(cfg);
  }
  fs::path runs = args.runs;
  if (runs.empty()) runs = json.parent_path() / (json.stem().string() + "_runs.h5");
  const fs::path runs_dir = runs.parent_path() / (runs.stem().string());
  // Every output checked before the first DEM run (the runs file is reused: it may exist), and
  // one calibration per report and runs file at a time: two would rewrite each other's runs.
  io::check_output_path(runs, true, "--runs");
  io::check_output_folder(runs_dir, "--runs (its folder of run files)");
  const io::OutputLock json_lock(json, "--json"), runs_lock(runs, "--runs");
  if (fs::exists(runs) && !args.fresh && !args.quiet)
    std::cerr << "beltlab calibrate: resuming from the runs stored in " << runs.string() << "\n";
  std::vector<std::string> names;
  for (const auto& p : cfg.parameters) names.push_back(p.name);
  RunStore store(runs, names, args.fresh);
  DemSimulator simulator(cfg, runs_dir, cfg.threads, true);
  CalibrationOptions options;
  if (!args.quiet) options.log = [](const std::string& s) { std::cerr << "  " << s << "\n"; };
  CalibrationSummary summary;
  try {
    summary = calibrate(cfg, simulator, store, options);
  } catch (const RunStopped&) {
    throw RunStopped("calibration stopped by " + std::string(stop_signal_name()) + ": the " +
                         std::to_string(store.runs().size()) + " DEM runs done are stored in " +
                         runs.string() +
                         " (the runs under way are not); the same command continues from them",
                     true);
  }
  toml::table report = calibration_report(summary);
  toml::table inputs;
  inputs.insert("config_file", args.config);
  inputs.insert("config", cfg.raw);
  if (cfg.material.given) {
    inputs.insert("material_file", cfg.material.file.string());
    inputs.insert("material", io::read_toml_file(cfg.material.file));
  }
  inputs.insert("seed", static_cast<long long>(cfg.seed));
  inputs.insert("threads", cfg.threads);
  inputs.insert("runs_file", runs.string());
  inputs.insert("command_line", command_line);
  report.insert("inputs", inputs);
  report.insert("created_utc", io::utc_now_iso8601());
  io::write_text_atomically(json, io::to_json(report));
  if (!args.quiet) print_summary(summary, json.string());
  if (!args.material_out.empty()) {
    const toml::table material = calibrated_material(cfg, summary, command_line, kGitVersion,
                                                     report["created_utc"].value_or(std::string()));
    io::write_text_atomically(args.material_out, calibrated_material_text(material));
    if (!args.quiet)
      std::printf("  calibrated material: %s (status %s)\n", args.material_out.c_str(),
                  termination_name(summary.termination));
  }
  return summary.converged() ? 0 : 5;
}

}  // namespace beltlab::cli
