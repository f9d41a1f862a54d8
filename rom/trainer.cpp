#include "trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "adaptive_training.hpp"
#include "batch/job.hpp"
#include "beltlab/version.hpp"
#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "evaluation/evaluator.hpp"
#include "fullmodel/fullmodel.hpp"

namespace beltlab::rom {

namespace fs = std::filesystem;

bool TrainOptions::IsValid(std::string* why) const {
  if (out.empty()) {
    if (why) *why = "--out: a training file is required";
    return false;
  }
  if (threads < 0) {
    if (why) *why = "--threads = " + std::to_string(threads) + ": allowed >= 1";
    return false;
  }
  if (adaptive < 0 || adaptive_base < 0 || adaptive_candidates < 1) {
    if (why) *why = "--adaptive and --adaptive-base: allowed >= 0";
    return false;
  }
  return true;
}

std::string TrainSummary::termination_text() const {
  switch (termination) {
    case Termination::kAllRunsDone:
      return "all runs done";
    case Termination::kSomeRunsFailed:
      return std::to_string(failed) + " run(s) stopped unstable (flagged failed in the file)";
  }
  return "";
}

std::vector<std::string> training_outputs() {
  std::vector<std::string> out;
  for (const auto& r : fullmodel::scene_results("trough").results())
    if (r.key.find("_std_error") == std::string::npos) out.push_back(r.key);
  return out;
}

namespace {

TrainingRuns new_runs_file(const TrainingPlan& plan, const std::vector<std::string>& outputs) {
  TrainingRuns t;
  t.plan_name = plan.name;
  t.plan_fingerprint = plan.fingerprint();
  t.plan_text = plan.text;
  t.code_version = kGitVersion;
  for (const auto& v : plan.variables) {
    t.variables.push_back(v.key);
    t.variable_units.push_back(v.unit);
    t.variable_min.push_back(v.min);
    t.variable_max.push_back(v.max);
    t.variable_log.push_back(v.log_scale ? 1 : 0);
  }
  for (const auto& k : conveyor::design_keys()) {
    t.design_keys.push_back(k.spec.path);
    t.design_values.push_back(conveyor::design_value(plan.base, k.spec.path));
  }
  t.design_keys.push_back(kGravityKey);  // not a design key: the scene's |loads.gravity|
  t.design_values.push_back(plan.base.operation.gravity_m_s2);
  const io::ResultSchema& declared = fullmodel::scene_results("trough");
  for (const auto& o : outputs) {
    t.outputs.push_back(o);
    t.output_units.push_back(declared.find(o)->unit);
  }
  return t;
}

std::string point_text(const TrainingPlan& plan, const std::vector<double>& x) {
  std::ostringstream os;
  os.precision(4);
  for (size_t i = 0; i < x.size(); ++i)
    os << (i ? " " : "") << plan.variables[i].key << "=" << x[i];
  return os.str();
}

/// Where run `index` of a training into `out` saves its state if it stops unstable: beside the
/// runs file, named after it and the run (out.runs.h5 -> out.runs_run12_dem_state.csv), so that
/// a failed run's state can be found from the runs file's FAILED line and no run's overwrites
/// another's.
std::filesystem::path failure_state_stem(const std::filesystem::path& out, long long index) {
  return out.parent_path() / (out.stem().string() + "_run" + std::to_string(index));
}

}  // namespace

TrainSummary train(const TrainingPlan& plan, const TrainOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (std::string why; !plan.IsValid(&why)) throw InputError(why);
  if (std::string why; !options.IsValid(&why)) throw InputError(why);
  const auto log = [&](const std::string& line) {
    if (options.log) options.log(line);
  };
  std::vector<std::string> outputs = training_outputs();
  TrainingRuns file = new_runs_file(plan, outputs);
  if (fs::exists(options.out) && !options.overwrite) {
    TrainingRuns stored = read_training_runs(options.out);
    if (stored.plan_fingerprint != file.plan_fingerprint)
      throw InputError("--out '" + options.out.string() + "' holds the runs of plan '" +
                       stored.plan_name + "' (fingerprint " + stored.plan_fingerprint +
                       "), not of " + plan.source.string() + " (fingerprint " +
                       file.plan_fingerprint +
                       "): another plan, or its template was edited; give another --out, or "
                       "--overwrite to start it anew");
    // A file of an older beltlab whose trough declared fewer results resumes with its own
    // outputs (the newer results are not stored); one whose outputs the trough no longer
    // declares, or declares in another unit, cannot.
    const io::ResultSchema& declared = fullmodel::scene_results("trough");
    for (size_t j = 0; j < stored.outputs.size(); ++j) {
      const io::ResultSpec* spec = declared.find(stored.outputs[j]);
      if (!spec || spec->unit != stored.output_units[j])
        throw InputError(
            "--out '" + options.out.string() + "' holds the output '" + stored.outputs[j] +
            "', which this beltlab's trough scene does not declare in " + stored.output_units[j] +
            "; give another --out, or --overwrite to start it anew");
    }
    outputs = stored.outputs;
    file.outputs = stored.outputs;
    file.output_units = stored.output_units;
    file.runs = std::move(stored.runs);
    if (options.retry_failed)
      std::erase_if(file.runs, [](const TrainingRun& r) { return r.failed; });
  }

  // The plan's points: the training set, then the held-out set; each run's seed depends on its
  // index only, so a resumed or distributed training runs the same runs.
  struct Point {
    long long index;
    std::string kind;
    std::vector<double> x;
  };
  std::vector<Point> points;
  for (const auto& x : plan.training_points())
    points.push_back({static_cast<long long>(points.size()), "train", x});
  for (const auto& x : plan.heldout_points())
    points.push_back({static_cast<long long>(points.size()), "heldout", x});

  std::vector<std::string> keys;
  for (const auto& v : plan.variables) keys.push_back(v.key);
  evaluation::EvaluatorOptions eo;
  eo.threads = options.threads > 0 ? options.threads : plan.threads;
  eo.keep_records = false;
  const evaluation::DesignEvaluator evaluator(plan.base, plan.scene, plan.template_file.string(),
                                              keys, outputs, eo);

  TrainSummary sum;
  sum.planned = static_cast<int>(points.size());
  if (!options.reuse.empty()) {
    const TrainingRuns other = read_training_runs(options.reuse);
    const std::string what = "--reuse '" + options.reuse.string() + "'";
    const TrainingPlan made_by = read_training_plan_text(other.plan_text, what, plan.template_file);
    const auto same_scene = [](const toml::table& a, const toml::table& b) {
      std::ostringstream x, y;
      x << toml::toml_formatter{a};
      y << toml::toml_formatter{b};
      return x.str() == y.str();
    };
    std::vector<std::string> other_keys;
    for (const auto& v : made_by.variables) other_keys.push_back(v.key);
    if (made_by.fingerprint() != other.plan_fingerprint)
      throw InputError(what + ": its plan's template " + plan.template_file.string() +
                       " was edited since its runs were made");
    if (!same_scene(made_by.scene, plan.scene) || other_keys != keys ||
        made_by.threads != eo.threads)
      throw InputError(what + " holds runs of plan '" + other.plan_name +
                       "', whose runs are not this plan's: another template or fidelity, other "
                       "variables or threads");
    // Its outputs by name; one it does not hold (made by a beltlab whose trough declared fewer
    // results) is absent from the reused runs (NaN), as from a run that gives none.
    constexpr size_t kAbsent = static_cast<size_t>(-1);
    std::vector<size_t> column(file.outputs.size(), kAbsent);
    for (size_t j = 0; j < file.outputs.size(); ++j) {
      const auto at = std::find(other.outputs.begin(), other.outputs.end(), file.outputs[j]);
      if (at != other.outputs.end()) column[j] = static_cast<size_t>(at - other.outputs.begin());
    }
    for (const auto& p : points) {
      if (file.find(p.index)) continue;
      const unsigned long long seed = batch::job_seed(plan.seed, static_cast<size_t>(p.index));
      for (const TrainingRun& r : other.runs) {
        if (r.x != p.x || r.seed != seed || (r.failed && options.retry_failed)) continue;
        TrainingRun copy = r;
        copy.index = p.index;
        copy.kind = p.kind;
        copy.value.assign(column.size(), NAN);
        copy.std_error.assign(column.size(), NAN);
        for (size_t j = 0; j < column.size(); ++j)
          if (column[j] != kAbsent) {
            copy.value[j] = r.value[column[j]];
            copy.std_error[j] = r.std_error[column[j]];
          }
        file.runs.push_back(std::move(copy));
        ++sum.reused_from_other;
        break;
      }
    }
    std::sort(file.runs.begin(), file.runs.end(),
              [](const TrainingRun& a, const TrainingRun& b) { return a.index < b.index; });
  }
  std::vector<evaluation::Request> requests;
  std::vector<const Point*> requested;
  for (const auto& p : points) {
    if (const TrainingRun* r = file.find(p.index)) {
      if (r->x != p.x)
        throw InputError("--out '" + options.out.string() + "': run " + std::to_string(p.index) +
                         " is at another design point than the plan's");
      ++sum.reused;
      continue;
    }
    requests.push_back({p.x, batch::job_seed(plan.seed, static_cast<size_t>(p.index)),
                        failure_state_stem(options.out, p.index)});
    requested.push_back(&p);
  }
  log("train " + plan.name + ": " + std::to_string(points.size()) + " runs (" +
      std::to_string(plan.runs) + " training, " + std::to_string(plan.heldout_runs) +
      " held out), " + std::to_string(sum.reused) + " in " + options.out.string() +
      (sum.reused_from_other > 0 ? " (" + std::to_string(sum.reused_from_other) + " of them from " +
                                       options.reuse.string() + ")"
                                 : std::string()) +
      ", " + std::to_string(requests.size()) + " to run");
  if (sum.reused == 0 || options.overwrite || sum.reused_from_other > 0)
    write_training_runs(file, options.out);

  // One finished run into the file (rewritten atomically), and its progress line.
  size_t done = 0, to_do = requests.size() + static_cast<size_t>(std::max(0, options.adaptive));
  const auto store = [&](const Point& p, unsigned long long seed, evaluation::Evaluation&& e,
                         std::exception_ptr error) {
    TrainingRun r;
    r.index = p.index;
    r.kind = p.kind;
    r.seed = seed;
    r.x = p.x;
    r.value.assign(outputs.size(), NAN);
    r.std_error.assign(outputs.size(), NAN);
    if (error) {
      try {
        std::rethrow_exception(error);
      } catch (const InstabilityError& ex) {
        // The run went unstable at this design: kept, flagged, never fitted.
        r.failed = true;
        r.error = ex.what();
      }  // an InputError is the plan's fault: it leaves train() (the file keeps the runs so far)
    } else {
      for (size_t j = 0; j < outputs.size(); ++j)
        if (e.has(outputs[j])) {
          r.value[j] = e.output(outputs[j]).value;
          r.std_error[j] = e.output(outputs[j]).std_error;
        }
      r.wall_time_s = e.wall_time_s;
      r.balanced =
          e.has("balances_within_tolerance") && e.output("balances_within_tolerance").value == 1;
      r.warnings = e.warnings;
      sum.run_wall_time_s += e.wall_time_s;
    }
    ++sum.ran;
    file.put(std::move(r));
    write_training_runs(file, options.out);
    char line[160];
    std::snprintf(line, sizeof line, "[%zu/%zu] run %lld (%s): ", ++done, to_do, p.index,
                  p.kind.c_str());
    const TrainingRun& stored = *file.find(p.index);
    log(std::string(line) + point_text(plan, p.x) + ": " +
        (stored.failed ? "FAILED: " + stored.error
                       : std::to_string(static_cast<int>(std::lround(stored.wall_time_s))) + " s" +
                             (stored.balanced ? "" : ", balances OFF (not fitted)")));
  };
  evaluator.evaluate_all(requests,
                         [&](size_t i, evaluation::Evaluation&& e, std::exception_ptr error) {
                           store(*requested[i], requests[i].seed, std::move(e), error);
                         });

  // Adaptive runs, one at a time where the model refitted to the file so far is least certain
  // (adaptive_training.hpp); the choice depends on the file alone, so a resumed adaptive
  // training chooses the same points.
  if (options.adaptive > 0) {
    ReducedModelOptions ro;
    ro.validate = false;
    ro.seed = plan.seed;
    ro.training_runs_limit = options.adaptive_base;
    int have = 0;
    for (const auto& r : file.runs) have += r.kind == "adaptive" ? 1 : 0;
    for (int j = have; j < options.adaptive; ++j) {
      // Every fourth step: stop once the k-fold errors meet their goals.
      if (j > have && j % 4 == 0) {
        ReducedModelOptions check = ro;
        check.validate = true;
        if (accuracy_goals_met(ReducedModel::fit(file, check))) {
          log("adaptive: every output's k-fold error meets its goal after " + std::to_string(j) +
              " adaptive runs; stopping");
          break;
        }
      }
      const ReducedModel model = ReducedModel::fit(file, ro);
      const AdaptivePoint next =
          next_adaptive_point(model, options.adaptive_candidates, plan.seed + 7919ull * (j + 1));
      const Point p{static_cast<long long>(points.size()) + j, "adaptive", next.x};
      log("adaptive " + std::to_string(j + 1) + "/" + std::to_string(options.adaptive) +
          ": largest weighted variance " + std::to_string(next.score) + " (" + next.output + ")");
      const unsigned long long seed = batch::job_seed(plan.seed, static_cast<size_t>(p.index));
      evaluation::Evaluation e;
      std::exception_ptr error;
      try {
        e = evaluator.evaluate(p.x, seed, failure_state_stem(options.out, p.index));
      } catch (const InstabilityError&) {
        error = std::current_exception();
      }
      store(p, seed, std::move(e), error);
    }
  }
  // The file's totals, stored runs included.
  sum.failed = sum.unbalanced = 0;
  for (const auto& r : file.runs) {
    if (r.failed)
      ++sum.failed;
    else if (!r.balanced)
      ++sum.unbalanced;
  }
  sum.termination = sum.failed > 0 ? TrainSummary::Termination::kSomeRunsFailed
                                   : TrainSummary::Termination::kAllRunsDone;
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace beltlab::rom
