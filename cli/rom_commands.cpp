#include "rom_commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "beltlab/version.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "rom/reduced_model.hpp"
#include "rom/training_runs.hpp"

namespace beltlab::cli {

void add_fit_command(CLI::App& app, FitArgs& args) {
  args.command = app.add_subcommand(
      "fit", "fit the reduced model to a training file; its error on runs it never saw");
  args.command->add_option("runs", args.runs, "training file (beltlab train --out)")->required();
  args.command->add_option("--out", args.out, "reduced model file (HDF5)")->required();
  args.command->add_option("--json", args.json, "JSON report (errors, coverage per output)");
  args.command->add_option("--folds", args.folds, "k of the k-fold cross-validation")
      ->check(CLI::Range(2, 1000));
  args.command->add_option("--seed", args.seed, "folds and the optimiser's starts");
  args.command->add_flag("--include-unbalanced", args.include_unbalanced,
                         "fit runs whose balances missed their tolerance too");
  args.command->add_option("--fine", args.fine,
                           "training file of the same variables at a higher fidelity: the model "
                           "predicts at that level (a constant factor per output, fitted on its "
                           "training runs, judged on its held-out runs; docs/rom.md)");
  args.command->add_flag("--overwrite", args.overwrite, "replace existing output files");
}

namespace {

toml::table validation_table(const rom::OutputValidation& v) {
  toml::array heldout;
  for (const auto& h : v.heldout)
    heldout.push_back(toml::table{{"run", h.index},
                                  {"observed", h.observed},
                                  {"predicted", h.predicted},
                                  {"lower_95", h.lower_95},
                                  {"upper_95", h.upper_95}});
  return toml::table{{"training_runs", v.training_runs},
                     {"heldout_runs", v.heldout_runs},
                     {"cv_rms_relative_error", v.cv_rms_relative_error},
                     {"cv_max_relative_error", v.cv_max_relative_error},
                     {"heldout_rms_relative_error", v.heldout_rms_relative_error},
                     {"heldout_max_relative_error", v.heldout_max_relative_error},
                     {"baseline_heldout_rms_relative_error", v.baseline_heldout_rms_relative_error},
                     {"baseline_cv_rms_relative_error", v.baseline_cv_rms_relative_error},
                     {"coverage_95", v.coverage_95},
                     {"coverage_n", v.coverage_n},
                     {"coverage_95_low", v.coverage_95_low},
                     {"coverage_95_high", v.coverage_95_high},
                     {"heldout_coverage_95", v.heldout_coverage_95},
                     {"rms_standardised_residual", v.rms_standardised_residual},
                     {"interval_scale", v.interval_scale},
                     {"coverage_95_unscaled", v.coverage_95_unscaled},
                     {"fit", v.fit_report},
                     {"heldout", std::move(heldout)}};
}

/// The two flexure-resistance estimators over the training runs: their relative difference
/// (drive power against dissipation), the model uncertainty of the choice of estimator.
toml::table estimator_difference(const rom::TrainingRuns& runs) {
  size_t drive = 0, energy = 0;
  try {
    drive = runs.output_column("bulk_flexure_resistance_N");
    energy = runs.output_column("bulk_flexure_resistance_energy_N");
  } catch (const InputError&) {
    return {};
  }
  double s = 0, s2 = 0;
  int n = 0;
  for (const auto& r : runs.runs) {
    if (r.failed || !r.balanced) continue;
    const double a = r.value[drive], b = r.value[energy];
    if (!(std::isfinite(a) && std::isfinite(b) && b > 0)) continue;
    const double d = (a - b) / b;
    s += d;
    s2 += d * d;
    ++n;
  }
  if (n == 0) return {};
  const double mean = s / n, rms = std::sqrt(s2 / n);
  return toml::table{{"runs", n},
                     {"mean_relative_difference", mean},
                     {"rms_relative_difference", rms},
                     {"note",
                      "(drive power - dissipation) / dissipation of the bulk flexure resistance "
                      "over the balanced runs; the model fits the dissipation estimator, whose "
                      "window error is the smaller"}};
}

}  // namespace

int run_fit(const FitArgs& args, const std::string& command_line) {
  io::check_output_path(args.out, args.overwrite, "--out");
  if (!args.json.empty()) io::check_output_path(args.json, args.overwrite, "--json");
  const auto t0 = std::chrono::steady_clock::now();
  const rom::TrainingRuns runs = rom::read_training_runs(args.runs);
  rom::ReducedModelOptions o;
  o.folds = args.folds;
  o.seed = args.seed;
  o.include_unbalanced = args.include_unbalanced;
  rom::ReducedModel model = rom::ReducedModel::fit(runs, o);
  if (!args.fine.empty())
    model.set_fidelity_correction(
        rom::fit_fidelity_correction(model, rom::read_training_runs(args.fine)));
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  model.write(args.out);
  std::printf("fit %s: %zu outputs of plan %s, %.1f s\n", args.runs.c_str(), model.outputs().size(),
              model.plan_name().c_str(), fit_s);
  // The baseline's error and the held-out columns are on the held-out runs; "-" without any.
  std::printf("  %-32s %5s %8s %8s %8s %8s %8s %7s %8s %6s\n", "output", "runs", "cv rms",
              "base cv", "held rms", "held max", "base held", "cover95", "held cov", "scale");
  toml::table outputs;
  for (const auto& om : model.outputs()) {
    const auto& v = om.validation;
    // A held-out figure, or "-" without held-out runs.
    const auto held = [&](const char* format, double x) {
      char b[32];
      if (v.heldout_runs == 0) return std::string("-");
      std::snprintf(b, sizeof b, format, x);
      return std::string(b);
    };
    const auto percent = [&](double x) { return held("%.2f%%", 100 * x); };
    std::printf("  %-32s %5d %7.2f%% %7.2f%% %8s %8s %8s %7.2f %8s %6.2f\n", om.output.name.c_str(),
                v.training_runs, 100 * v.cv_rms_relative_error,
                100 * v.baseline_cv_rms_relative_error,
                percent(v.heldout_rms_relative_error).c_str(),
                percent(v.heldout_max_relative_error).c_str(),
                percent(v.baseline_heldout_rms_relative_error).c_str(), v.coverage_95,
                held("%.2f", v.heldout_coverage_95).c_str(), v.interval_scale);
    toml::table t = validation_table(v);
    t.insert("unit", om.output.unit);
    t.insert("baseline", rom::baseline_name(om.output.baseline));
    outputs.insert(om.output.name, std::move(t));
  }
  const rom::FidelityCorrection& fc = model.fidelity_correction();
  toml::table fidelity;
  if (!fc.empty()) {
    std::printf(
        "  corrected to plan %s (%s): per output exp(c), s, held-out RMS corrected / "
        "uncorrected, held-out coverage\n",
        fc.plan_name.c_str(), args.fine.c_str());
    for (std::size_t j = 0; j < fc.outputs.size(); ++j) {
      const auto& c = fc.outputs[j];
      const std::string& name = model.outputs()[j].output.name;
      std::printf("  %-32s %2d runs  x %.4f  s %.4f  held %d: %6.2f%% / %6.2f%%  cov %.2f\n",
                  name.c_str(), c.runs, std::exp(c.log_factor), c.log_sd, c.heldout_runs,
                  100 * c.heldout_rms_relative_error,
                  100 * c.heldout_rms_relative_error_uncorrected, c.heldout_coverage_95);
      fidelity.insert(name,
                      toml::table{{"runs", c.runs},
                                  {"factor", std::exp(c.log_factor)},
                                  {"log_factor", c.log_factor},
                                  {"log_sd", c.log_sd},
                                  {"heldout_runs", c.heldout_runs},
                                  {"heldout_rms_relative_error", c.heldout_rms_relative_error},
                                  {"heldout_max_relative_error", c.heldout_max_relative_error},
                                  {"heldout_rms_relative_error_uncorrected",
                                   c.heldout_rms_relative_error_uncorrected},
                                  {"heldout_coverage_95", c.heldout_coverage_95}});
    }
  }
  if (!args.json.empty()) {
    toml::table report{{"command", "fit"},
                       {"code_version", std::string(kGitVersion)},
                       {"command_line", command_line},
                       {"created_utc", io::utc_now_iso8601()},
                       {"runs_file", args.runs},
                       {"plan", model.plan_name()},
                       {"fit_time_s", fit_s},
                       {"outputs", std::move(outputs)},
                       {"flexure_estimator_difference", estimator_difference(runs)}};
    if (!fc.empty()) {
      report.insert("fidelity_correction",
                    toml::table{{"plan", fc.plan_name},
                                {"runs_file", args.fine},
                                {"model",
                                 "log y_high = log y_model + c + e, e ~ N(0, s^2): c and s over "
                                 "the higher level's training runs; predictions add c and "
                                 "s^2 (1 + 1/n) (rom/fidelity_correction.hpp)"},
                                {"outputs", std::move(fidelity)}});
    }
    io::write_text_atomically(args.json, io::to_json(report));
  }
  return 0;
}

void add_predict_command(CLI::App& app, PredictArgs& args) {
  args.command = app.add_subcommand(
      "predict", "the reduced model's outputs with their 95 % intervals at one design");
  args.command->add_option("rom", args.rom, "reduced model file (beltlab fit --out)")->required();
  args.command->add_option("--set", args.sets,
                           "a design variable: --set trough.idler_spacing=1.2 (repeatable; the "
                           "others stay at the plan's base design)");
  args.command->add_option("--json", args.json, "JSON report");
  args.command->add_flag("--strict", args.strict,
                         "refuse a design outside the training ranges (default: warn)");
  args.command->add_flag("--overwrite", args.overwrite, "replace an existing JSON report");
}

int run_predict(const PredictArgs& args, const std::string& command_line) {
  if (!args.json.empty()) io::check_output_path(args.json, args.overwrite, "--json");
  const rom::ReducedModel model = rom::ReducedModel::read(args.rom);
  // The plan's base design's values of the variables, then the --set ones.
  std::vector<double> x = model.base_point();
  for (const auto& s : args.sets) {
    const io::Override o = io::parse_override(s);
    size_t i = 0;
    while (i < model.variables().size() && model.variables()[i] != o.key) ++i;
    if (i == model.variables().size()) {
      throw InputError("--set " + o.key + ": not a variable of the reduced model; its variables: " +
                       known_names(model.variables()));
    }
    try {
      x[i] = std::stod(o.value);
    } catch (...) {
      throw InputError("--set " + s + ": the value is not a number");
    }
  }
  const auto outside = model.outside_training_range(x);
  for (const auto& w : outside) std::fprintf(stderr, "beltlab: warning: %s\n", w.c_str());
  if (!outside.empty() && args.strict)
    throw InputError("--strict: the design lies outside the training ranges (" + outside[0] + ")");
  const auto t0 = std::chrono::steady_clock::now();
  const auto p = model.predict(x);
  const double predict_us =
      1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The level the predictions are at: the training's, or the corrected-to plan's.
  const std::string fidelity = model.fidelity_correction().empty()
                                   ? "the training plan's (" + model.plan_name() + ")"
                                   : "plan " + model.fidelity_correction().plan_name +
                                         "'s (corrected from " + model.plan_name() + ")";
  std::printf("reduced model %s (plan %s, fidelity %s) at:\n", args.rom.c_str(),
              model.plan_name().c_str(), fidelity.c_str());
  for (size_t i = 0; i < x.size(); ++i)
    std::printf("  %s = %g %s\n", model.variables()[i].c_str(), x[i],
                model.variable_units()[i].c_str());
  std::printf("  %-28s %12s %25s %12s\n", "output", "value", "95 % interval", "baseline");
  toml::table outputs;
  const double lT = model.design_at(x).station.idler_spacing_m;
  for (size_t j = 0; j < p.size(); ++j) {
    const auto& o = model.outputs()[j].output;
    if (o.name == "sag_max_m")  // the sag ratio is the sag over lT exactly
      outputs.insert("sag_ratio", toml::table{{"value", p[j].value / lT},
                                              {"lower_95", p[j].lower_95 / lT},
                                              {"upper_95", p[j].upper_95 / lT},
                                              {"baseline", p[j].baseline / lT},
                                              {"unit", "-"}});
    std::printf("  %-28s %12.5g  [%10.5g, %10.5g] %12.5g %s\n", o.name.c_str(), p[j].value,
                p[j].lower_95, p[j].upper_95, p[j].baseline, o.unit.c_str());
    outputs.insert(o.name, toml::table{{"value", p[j].value},
                                       {"lower_95", p[j].lower_95},
                                       {"upper_95", p[j].upper_95},
                                       {"baseline", p[j].baseline},
                                       {"unit", o.unit}});
  }
  if (!args.json.empty()) {
    toml::table xs;
    for (size_t i = 0; i < x.size(); ++i) xs.insert(model.variables()[i], x[i]);
    toml::array warnings;
    for (const auto& w : outside) warnings.push_back(w);
    toml::table report{{"command", "predict"},           {"code_version", std::string(kGitVersion)},
                       {"command_line", command_line},   {"rom", args.rom},
                       {"fidelity", fidelity},           {"x", std::move(xs)},
                       {"outputs", std::move(outputs)},  {"predict_time_us", predict_us},
                       {"warnings", std::move(warnings)}};
    io::write_text_atomically(args.json, io::to_json(report));
  }
  return 0;
}

}  // namespace beltlab::cli
