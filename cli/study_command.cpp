#include "cli/study_command.hpp"

#include <cstdio>

#include "cli/flag_checks.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "studies/study_file.hpp"
#include "studies/study_runner.hpp"

namespace beltlab::cli {

void add_study_command(CLI::App& app, StudyArgs& a) {
  const std::string names = known_names(studies::study_names());
  a.command = app.add_subcommand("study", "run a parameter study (built-in: " + names +
                                              "; or a study file, docs/studies.md): HDF5, JSON "
                                              "table, PNG plots");
  a.command->add_option("name", a.name, "the study: " + names + ", or a study file FILE.toml")
      ->required();
  a.command->add_option("--out", a.out,
                        "output folder (default: study_NAME; a file study: its name)");
  a.command->add_option("--set", a.sets, "override a scene key on every point (repeatable)");
  a.command->add_option("--only", a.only, "run only this point (its label; repeatable)");
  a.command->add_flag("--quick", a.quick,
                      "coarse variant (larger particles, shorter phases, fewer angles)");
  a.command->add_option("--threads", a.threads, "OpenMP threads per run")
      ->check(whole_number(1, kMaxThreads));
  a.command->add_option("--seed", a.seed, "base random seed of the points")
      ->check(whole_number(0, kMaxSeed));
  a.command->add_option("--data", a.data_dir,
                        "folder with scenes/ (default: the source tree's data/)");
  a.command->add_flag("--overwrite", a.overwrite, "replace existing study files and points");
  a.command->add_flag("--no-plots", a.no_plots, "write HDF5 and JSON only");
  a.command->add_flag("--quiet", a.quiet, "no progress lines");
}

int run_study_command(const StudyArgs& a, const std::string& command_line) {
  const std::filesystem::path data = a.data_dir.empty() ? BELTLAB_DATA_DIR : a.data_dir;
  const bool file = studies::is_study_file(a.name);
  // A study file states its own fidelity; --quick is the built-in studies' coarse variant.
  if (file && a.quick)
    throw InputError("study " + a.name +
                     ": --quick applies to the built-in studies only; set "
                     "coarse values in the file's [fixed] table");
  const auto study = file ? studies::load_study_file(a.name, data)
                          : studies::study_definition(a.name, data, {.quick = a.quick});
  studies::StudyOptions o;
  o.out_dir = a.out.empty() ? "study_" + study.name : a.out;
  for (const auto& s : a.sets) o.overrides.push_back(io::parse_override(s));
  o.threads = a.threads;
  o.seed = a.seed;
  o.overwrite = a.overwrite;
  o.quiet = a.quiet;
  o.plots = !a.no_plots;
  o.plot_script = BELTLAB_PLOT_STUDY_SCRIPT;
  o.command_line = command_line;
  o.variant = a.quick ? "quick" : "full";
  o.only = a.only;
  const auto s = studies::run_study(study, o);
  std::printf("study %s (%s): %zu points, wall time %.1f s\n", study.name.c_str(),
              o.variant.c_str(), s.points.size(), s.wall_time_s);
  for (const auto& p : s.points)
    std::printf("  %-14s %s\n", p.label.c_str(),
                !p.error.empty() ? ("failed: " + p.error).c_str()
                : p.reused       ? ("stored, " + std::to_string(p.wall_time_s) + " s").c_str()
                                 : (std::to_string(p.wall_time_s) + " s").c_str());
  std::printf("  table %s, results %s\n", s.json_file.c_str(), s.hdf5_file.c_str());
  if (s.termination != studies::StudySummary::Termination::kAllPointsRan) {
    std::fprintf(stderr, "beltlab: study: %s\n", s.message.c_str());
    return 5;
  }
  return 0;
}

}  // namespace beltlab::cli
