#include "cli/design_command.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "beltlab/version.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "designer/bias_corrected_surrogate.hpp"
#include "designer/conveyor_designer.hpp"
#include "designer/design_file.hpp"
#include "designer/design_report.hpp"
#include "designer/full_model_check.hpp"
#include "fullmodel/io/output_files.hpp"
#include "rom/reduced_model.hpp"
#include "rom/trainer.hpp"
#include "rom/training_runs.hpp"

namespace beltlab::cli {

namespace fs = std::filesystem;

void add_design_command(CLI::App& app, DesignArgs& a) {
  a.command = app.add_subcommand(
      "design",
      "optimise idler spacing, pretension and belt on the reduced model (or the analytic "
      "baselines), check the optimum with the full model (docs/designer.md)");
  a.command
      ->add_option("design", a.design, "design file (TOML), e.g. data/designs/hettler_rig.toml")
      ->required();
  a.command->add_option("--rom", a.rom,
                        "reduced model (beltlab fit --out); without it: the analytic baselines");
  a.command->add_option("--json", a.json, "JSON report file");
  a.command->add_option("--out", a.out, "output folder: design.json, plots/, a refitted model");
  a.command->add_option("--runs", a.runs,
                        "the ROM's training file: full-model runs outside the ROM's interval "
                        "join it (kind adaptive), the ROM is refitted, the design repeated");
  a.command->add_flag("--quick", a.quick,
                      "the full-model check at the design file's [check.quick] fidelity");
  a.command->add_flag("--no-check", a.no_check, "no full-model check");
  a.command->add_option("--set", a.sets, "override a design file key (repeatable)");
  a.command->add_option("--threads", a.threads, "OpenMP threads of a full-model run")
      ->check(CLI::Range(1, 1024));
  a.command->add_flag("--overwrite", a.overwrite, "replace existing output files");
}

int run_design(const DesignArgs& a, const std::string& command_line) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  // Nothing is overwritten without --overwrite; refused before any work.
  const fs::path out = a.out;
  const fs::path out_json = out.empty() ? fs::path() : out / "design.json";
  const fs::path refitted = out.empty() ? fs::path() : out / "refitted.rom.h5";
  if (!a.json.empty()) io::check_output_path(a.json, a.overwrite, "--json");
  if (!out.empty()) {
    if (fs::exists(out) && !fs::is_directory(out))
      throw OutputError("--out " + out.string() + ": a file, not a folder");
    fs::create_directories(out / "plots");
    io::check_output_path(out_json, a.overwrite, "--out");
    for (const char* png : {"plots/pareto.png", "plots/breakdown.png"})
      io::check_output_path(out / png, a.overwrite, "--out");
    if (!a.runs.empty()) io::check_output_path(refitted, a.overwrite, "--out");
  }
  if (!a.runs.empty()) {
    if (a.rom.empty())
      throw InputError("--runs adds runs to a reduced model's training: give --rom");
    if (a.quick)
      throw InputError(
          "--runs with --quick: the quick check runs at another fidelity than the training; its "
          "runs cannot join the training set");
    if (a.no_check) throw InputError("--runs needs the full-model check (no --no-check)");
    if (out.empty()) throw InputError("--runs refits the reduced model: give --out DIR for it");
    if (!fs::is_regular_file(a.runs))
      throw InputError("--runs " + a.runs + ": no such file (the reduced model's training file)");
  }

  std::vector<io::Override> overrides;
  for (const auto& s : a.sets) overrides.push_back(io::parse_override(s));
  const designer::DesignFile file = designer::read_design_file(a.design, overrides);

  // The model.
  std::unique_ptr<designer::ConveyorModel> model;
  designer::ReducedConveyorModel* rom = nullptr;
  if (!a.rom.empty()) {
    auto r =
        std::make_unique<designer::ReducedConveyorModel>(rom::ReducedModel::read(a.rom), a.rom);
    designer::check_against_rom(file, *r);
    rom = r.get();
    model = std::move(r);
  } else {
    model = std::make_unique<designer::BaselineConveyorModel>();
  }

  designer::DesignSummary summary =
      designer::optimise_design(file.settings, file.base_belt, file.belts, *model, file.options);

  designer::DesignReport report;
  report.file = &file;
  report.summary = &summary;
  report.model_source = a.rom.empty() ? "analytic baselines" : a.rom;
  report.command_line = command_line;
  report.code_version = kGitVersion;
  report.created_utc = io::utc_now_iso8601();
  if (!summary.base_outside_validity.empty())
    for (const auto& w : summary.base_outside_validity)
      report.warnings.push_back("the base design lies outside the model: " + w);

  // The full-model check.
  const auto t_check = std::chrono::steady_clock::now();
  std::unique_ptr<designer::DesignProblem> problem;
  if (summary.feasible()) {
    const designer::BeltOptimum& best = summary.optimum();
    problem =
        std::make_unique<designer::DesignProblem>(file.settings, best.belt, model->has_own_sag());
    for (const auto& w : best.outside_validity)
      report.warnings.push_back("the optimum lies outside the model: " + w);
    if (rom) report.extrapolated = rom->extrapolated_properties(best.point.design);
  }
  if (!summary.feasible()) {
    report.check_skipped = "no feasible design";
  } else if (a.no_check || !file.check.enabled) {
    report.check_skipped = a.no_check ? "not asked for (--no-check)" : "check.enabled = false";
  } else {
    const designer::CheckScene scene = designer::check_scene(file, rom, a.quick);
    report.check_fidelity = scene.fidelity;
    report.check_template = scene.source;
    const int threads = a.threads > 0 ? a.threads : file.check.threads;
    designer::FullModelTruth truth(*problem, scene.scene, scene.source, threads, file.check.seed,
                                   out);
    const std::vector<double>& x = summary.optimum().summary.x;
    std::printf("design: optimum found in %.1f s; full-model check at %s (%s) ...\n",
                summary.design_time_s, scene.source.c_str(), scene.fidelity.c_str());
    std::fflush(stdout);
    designer::TrustRegionOptions trust_region;
    trust_region.max_rounds = file.check.max_rounds;
    trust_region.optimizer = file.options.optimizer;
    const bool can_refit = !a.runs.empty() && scene.training_plan &&
                           rom->is_training_design(summary.optimum().point.design);
    if (!a.runs.empty() && !rom->reduced_model().fidelity_correction().empty())
      throw InputError("--runs: the reduced model " + a.rom + " is corrected to plan " +
                       rom->reduced_model().fidelity_correction().plan_name +
                       ", whose runs the check makes; they cannot join its training set (give "
                       "the model without --fine, or no --runs)");
    if (!a.runs.empty() && !scene.training_plan)
      throw InputError("--runs: the check's template " + scene.source +
                       " with the plan's fidelity is not the scene the reduced model was "
                       "trained on (another template file); its runs cannot join the training set");
    if (can_refit) {
      rom::TrainingRuns runs = rom::read_training_runs(a.runs);
      if (runs.outputs != rom::training_outputs())
        throw InputError("--runs " + a.runs +
                         ": its outputs are not this beltlab's trough results (another version)");
      const auto full_run = [&truth, names = runs.outputs](
                                const std::vector<double>& xr) -> std::optional<rom::TrainingRun> {
        const designer::FullModelTruth::Run* r = truth.find(xr);
        if (!r) return std::nullopt;
        rom::TrainingRun t;
        for (const auto& name : names) {
          const bool has = r->evaluation.has(name);
          t.value.push_back(has ? r->evaluation.output(name).value : NAN);
          t.std_error.push_back(has ? r->evaluation.output(name).std_error : NAN);
        }
        t.seed = r->evaluation.seed;
        t.wall_time_s = r->evaluation.wall_time_s;
        t.balanced = r->evaluation.has("balances_within_tolerance") &&
                     r->evaluation.output("balances_within_tolerance").value == 1;
        t.warnings = r->evaluation.warnings;
        return t;
      };
      rom::ReducedModelOptions fit;
      fit.seed = 1;  // beltlab fit's defaults
      designer::RomSurrogate surrogate(*problem, *rom, std::move(runs), a.runs, fit, full_run);
      report.check = designer::manage_design(*problem, surrogate, x, truth, trust_region);
      report.check->runs_added = surrogate.added();
      if (report.check->refits > 0) {
        rom->reduced_model().write(refitted);
        report.refitted_model = refitted.string();
      }
    } else {
      report.check = designer::verify_design(*problem, *model, x, truth);
      if (!a.runs.empty())
        report.check->notes.push_back(
            "belt '" + summary.optimum().belt.name +
            "' is not the training's base belt: its run cannot join the training set, the "
            "reduced model was not refitted");
      if (rom && !report.check->inside_interval && !a.quick) {
        // The run cannot join the training set: the trust region goes on with the reduced
        // model corrected by the full model's runs (the verification's run is its first).
        std::vector<std::string> outside_names;
        for (const auto& o : report.check->outputs)
          if (!o.inside) outside_names.push_back(o.name);
        const std::string outside = known_names(outside_names);
        std::printf(
            "design: the full model falls outside the reduced model's interval (%s); "
            "trust region on the model corrected by the full model's runs ...\n",
            outside.c_str());
        std::fflush(stdout);
        std::vector<std::string> notes = std::move(report.check->notes);
        designer::BiasCorrectedSurrogate corrected(*problem, *model);
        report.check = designer::manage_design(*problem, corrected, x, truth, trust_region);
        report.check->mode = "trust region (bias-corrected model)";
        report.check->bias_factors = corrected.factors();
        report.check->bias_log_std_errors = corrected.log_factor_std_errors();
        notes.push_back(
            "the verification run fell outside the reduced model's interval (" + outside +
            "); the design was repeated on the reduced model times the full model's ratios at " +
            std::to_string(corrected.runs()) + " run(s) (bias-corrected trust region)");
        report.check->notes = std::move(notes);
      }
      if (a.quick && rom)
        report.check->notes.push_back(
            "a quick check runs at another fidelity than the reduced model's training: a "
            "difference beyond the interval may be the fidelity's (bench/RESULTS.md, trough "
            "fidelities: coarse against fine roll loads -7 ... -8 %, sag -19 %, bulk flexure "
            "-30 %), not the reduced model's");
    }
    report.check->truth_runs = static_cast<int>(truth.runs().size());
    for (const auto& m : truth.missing_std_errors())
      report.check->notes.push_back("the run gave no standard error of " + m +
                                    " (taken as 0 in the interval test)");
    for (const auto& r : truth.runs())
      if (r.evaluation.has("balances_within_tolerance") &&
          r.evaluation.output("balances_within_tolerance").value != 1)
        report.check->notes.push_back(
            "a full-model run's balances missed their tolerance (run.support_tolerance, "
            "run.energy_tolerance): its values are less trustworthy");
  }
  report.check_time_s = seconds_since(t_check);
  report.wall_time_s = seconds_since(t0);

  // The report, the plots, the summary.
  std::string json = io::to_json(designer::design_report_table(report));
  if (!out.empty()) {
    io::write_text_atomically(out_json, json);
    const std::string cmd = std::string("/usr/bin/python3 \"") + BELTLAB_PLOT_DESIGN_SCRIPT +
                            "\" \"" + out_json.string() + "\" \"" + (out / "plots").string() +
                            "\" > /dev/null";
    if (std::system(cmd.c_str()) == 0) {
      for (const char* png : {"plots/pareto.png", "plots/breakdown.png"})
        if (fs::exists(out / png)) report.plots.push_back((out / png).string());
    } else {
      report.warnings.push_back("the plot script failed: " + cmd +
                                " (needs python3-matplotlib; the report is written)");
    }
    report.wall_time_s = seconds_since(t0);
    json = io::to_json(designer::design_report_table(report));
    io::write_text_atomically(out_json, json);
  }
  if (!a.json.empty()) io::write_text_atomically(a.json, json);
  std::fputs(designer::design_summary_text(report).c_str(), stdout);
  if (!out.empty()) std::printf("  report: %s\n", out_json.c_str());
  if (!a.json.empty()) std::printf("  report: %s\n", a.json.c_str());
  std::printf("  wall time %.1f s (design %.1f s, full-model check %.1f s)\n", report.wall_time_s,
              summary.design_time_s, report.check_time_s);
  return summary.feasible() ? 0 : 5;
}

}  // namespace beltlab::cli
