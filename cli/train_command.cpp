#include "train_command.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "core/stop_request.hpp"
#include "fullmodel/io/output_lock.hpp"
#include "rom/trainer.hpp"
#include "rom/training_plan.hpp"

namespace beltlab::cli {

void add_train_command(CLI::App& app, TrainArgs& args) {
  args.command = app.add_subcommand(
      "train", "training runs of the reduced model from a plan (docs/rom.md), resumable");
  args.command
      ->add_option("plan", args.plan,
                   "training plan (TOML), e.g. "
                   "data/rom/hettler_trough.plan.toml")
      ->required();
  args.command->add_option("--out", args.out, "training file (HDF5), appended run by run");
  args.command->add_flag("--list", args.list,
                         "print the plan's variables and design points, run nothing");
  args.command
      ->add_option("--threads", args.threads, "OpenMP threads per run (default: the plan's)")
      ->check(CLI::Range(1, 1024));
  args.command
      ->add_option("--adaptive", args.adaptive,
                   "after the plan's runs, N more one at a time where the fitted model is least "
                   "certain (docs/rom.md); stops early once its errors meet their goals")
      ->check(CLI::Range(0, 100000));
  args.command
      ->add_option("--adaptive-base", args.adaptive_base,
                   "the adaptive runs start from the first K training runs of the plan (default: "
                   "all)")
      ->check(CLI::Range(0, 100000));
  args.command->add_option("--reuse", args.reuse,
                           "another training file of the same template and fidelity: its runs at "
                           "this plan's points (and seeds) are taken, not run again");
  args.command->add_flag("--retry-failed", args.retry_failed,
                         "run again the runs stored as failed (unstable), e.g. after a fix of the "
                         "full model");
  args.command->add_flag("--overwrite", args.overwrite,
                         "start the training file anew (default: resume it)");
  args.command->add_flag("--quiet", args.quiet, "no progress lines");
}

int run_train(const TrainArgs& args) {
  const rom::TrainingPlan plan = rom::read_training_plan(args.plan);
  if (args.list) {
    std::printf("plan %s: %d training and %d held-out runs over %zu variables\n", plan.name.c_str(),
                plan.runs, plan.heldout_runs, plan.variables.size());
    for (const auto& v : plan.variables)
      std::printf("  %s [%g, %g] %s%s\n", v.key.c_str(), v.min, v.max, v.unit.c_str(),
                  v.log_scale ? " (log)" : "");
    const auto print = [&](const char* kind, const std::vector<std::vector<double>>& points) {
      for (size_t i = 0; i < points.size(); ++i) {
        std::printf("  %s %3zu:", kind, i);
        for (double x : points[i]) std::printf(" %12.6g", x);
        std::printf("\n");
      }
    };
    print("train", plan.training_points());
    print("heldout", plan.heldout_points());
    return 0;
  }
  if (args.out.empty()) throw InputError("train: --out FILE is required (the training file)");
  rom::TrainOptions o;
  o.out = args.out;
  o.overwrite = args.overwrite;
  o.reuse = args.reuse;
  o.retry_failed = args.retry_failed;
  o.threads = args.threads;
  o.adaptive = args.adaptive;
  o.adaptive_base = args.adaptive_base;
  if (!args.quiet)
    o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  // One training per runs file at a time: two would rewrite each other's runs.
  const io::OutputLock lock(args.out, "--out");
  rom::TrainSummary s;
  try {
    s = rom::train(plan, o);
  } catch (const RunStopped&) {
    // The runs file holds every run that finished (it is rewritten after each); the stopped
    // run is not stored, and the same command continues with it.
    throw RunStopped("training stopped by " + std::string(stop_signal_name()) +
                         ": the runs that finished are stored in " + args.out +
                         " (the run under way is not); the same command continues from them",
                     true);
  }
  std::printf(
      "train %s: %d runs in %s (%d stored before, %d run now; in all %d failed, %d with balances "
      "off); "
      "%s; runs %.0f s, command %.0f s\n",
      plan.name.c_str(), s.planned, args.out.c_str(), s.reused, s.ran, s.failed, s.unbalanced,
      s.termination_text().c_str(), s.run_wall_time_s, s.wall_time_s);
  return s.termination == rom::TrainSummary::Termination::kAllRunsDone ? 0 : 5;
}

}  // namespace beltlab::cli
