#include "designer/full_model_check.hpp"

#include <cmath>
#include <sstream>

#include "batch/job.hpp"
#include "core/error.hpp"
#include "rom/trainer.hpp"

namespace beltlab::designer {

namespace {

// The truth's design point and its constraint verdicts.
void judge_truth(const DesignProblem& problem, const std::vector<double>& x, const TruthResult& t,
                 FullModelCheck& c) {
  c.truth_point = problem.evaluate(problem.design_at(x), truth_as_outputs(t));
  c.truth_feasible = true;
  for (std::size_t i = 0; i < problem.constraints().size(); ++i) {
    const auto& k = problem.constraints()[i];
    if ((c.truth_point.constraint_values[i] - k.limit) / k.scale > 1e-8) {
      c.truth_feasible = false;
      c.violated_on_truth.push_back(k.name);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- the full model

FullModelTruth::FullModelTruth(const DesignProblem& problem, toml::table scene, std::string source,
                               int threads, unsigned long long seed,
                               std::filesystem::path failure_state_dir)
    : problem_(problem),
      scene_(std::move(scene)),
      source_(std::move(source)),
      threads_(threads),
      seed_(seed),
      failure_state_dir_(std::move(failure_state_dir)) {}

const FullModelTruth::Run* FullModelTruth::find(const std::vector<double>& x) const {
  for (const auto& r : runs_)
    if (r.x == x) return &r;
  return nullptr;
}

TruthResult FullModelTruth::evaluate(const std::vector<double>& x) {
  // A design is run once: the verification's run is the trust region's first.
  if (const Run* r = find(x)) return truth_of(*r);
  // The design itself is the evaluator's base design; no keys vary on top of it.
  evaluation::EvaluatorOptions eo;
  eo.threads = threads_;
  eo.keep_records = false;
  const evaluation::DesignEvaluator evaluator(problem_.design_at(x), scene_, source_, {},
                                              rom::training_outputs(), eo);
  const std::filesystem::path state =
      failure_state_dir_.empty()
          ? std::filesystem::path()
          : failure_state_dir_ / ("full_model_run" + std::to_string(runs_.size()));
  runs_.push_back(Run{x, evaluator.evaluate({}, batch::job_seed(seed_, runs_.size()), state)});
  return truth_of(runs_.back());
}

TruthResult FullModelTruth::truth_of(const Run& run) {
  TruthResult t;
  for (const auto& name : conveyor_output_names()) {
    if (!run.evaluation.has(name))
      throw InputError(source_ + ": the full-model run gave no '" + name +
                       "' (the designer needs it; a belt at rest gives no flexure resistance)");
    const auto& o = run.evaluation.output(name);
    t.value.push_back(o.value);
    if (std::isfinite(o.std_error)) {
      t.standard_error.push_back(o.std_error);
    } else {
      t.standard_error.push_back(0.0);
      bool known = false;
      for (const auto& m : missing_) known = known || m == name;
      if (!known) missing_.push_back(name);
    }
  }
  return t;
}

// ---------------------------------------------------------------- the ROM as a surrogate

RomSurrogate::RomSurrogate(
    const DesignProblem& problem, ReducedConveyorModel& model, rom::TrainingRuns runs,
    std::filesystem::path file, rom::ReducedModelOptions fit_options,
    std::function<std::optional<rom::TrainingRun>(const std::vector<double>&)> full_run)
    : problem_(problem),
      model_(model),
      runs_(std::move(runs)),
      file_(std::move(file)),
      fit_options_(std::move(fit_options)),
      full_run_(std::move(full_run)) {
  if (runs_.plan_fingerprint != model_.reduced_model().plan_fingerprint())
    throw InputError("the training runs are of plan '" + runs_.plan_name + "' (fingerprint " +
                     runs_.plan_fingerprint + "), the reduced model of plan '" +
                     model_.reduced_model().plan_name() + "' (fingerprint " +
                     model_.reduced_model().plan_fingerprint() + ")");
}

ModelOutputs RomSurrogate::predict(const std::vector<double>& x) const {
  return model_.predict(problem_.design_at(x));
}

void RomSurrogate::add_training_point(const std::vector<double>& x, const TruthResult& truth) {
  const conveyor::ConveyorDesign d = problem_.design_at(x);
  if (!model_.is_training_design(d))
    throw InputError("the design of belt '" + problem_.belt().name +
                     "' is not a design of the training plan (it differs from the base design in "
                     "more than the variables): its full-model run cannot join the training set");
  rom::TrainingRun r;
  if (full_run_)
    if (auto full = full_run_(x)) r = std::move(*full);
  if (r.value.empty()) {
    // The designer's outputs only: the others stay NaN (the fit leaves the run out of them).
    r.value.assign(runs_.outputs.size(), NAN);
    r.std_error.assign(runs_.outputs.size(), NAN);
    for (std::size_t i = 0; i < conveyor_output_names().size(); ++i) {
      const std::size_t col = runs_.output_column(conveyor_output_names()[i]);
      r.value[col] = truth.value[i];
      r.std_error[col] = truth.standard_error[i];
    }
    r.balanced = true;
  }
  r.index = runs_.runs.empty() ? 0 : runs_.runs.back().index + 1;
  r.kind = "adaptive";
  r.x = model_.reduced_model().point_of(d);
  runs_.put(std::move(r));
  ++added_;
  if (!file_.empty()) rom::write_training_runs(runs_, file_);
}

void RomSurrogate::refit() {
  model_.replace(rom::ReducedModel::fit(runs_, fit_options_));
}

// ---------------------------------------------------------------- the check

std::vector<OutputCheck> compare_outputs(const ModelOutputs& y, const TruthResult& t) {
  std::vector<OutputCheck> out;
  for (std::size_t i = 0; i < conveyor_output_names().size(); ++i) {
    OutputCheck o;
    o.name = conveyor_output_names()[i];
    o.unit = conveyor_output_units()[i];
    o.predicted = y.mean[i];
    o.lower95 = y.lower95[i];
    o.upper95 = y.upper95[i];
    o.full_model = t.value[i];
    o.std_error = t.standard_error[i];
    const double w = kZ95 * o.std_error;
    o.inside = o.full_model >= o.lower95 - w && o.full_model <= o.upper95 + w;
    out.push_back(o);
  }
  return out;
}

FullModelCheck verify_design(const DesignProblem& problem, const ConveyorModel& model,
                             const std::vector<double>& x, TruthModel& truth) {
  FullModelCheck c;
  c.mode = "verification";
  c.x = x;
  const conveyor::ConveyorDesign d = problem.design_at(x);
  const ModelOutputs y = model.predict(d);
  c.model_point = problem.evaluate(d, y);
  const TruthResult t = truth.evaluate(x);
  c.truth_runs = 1;
  c.outputs = compare_outputs(y, t);
  c.inside_interval = true;
  for (const auto& o : c.outputs) c.inside_interval = c.inside_interval && o.inside;
  judge_truth(problem, x, t, c);
  return c;
}

FullModelCheck manage_design(const DesignProblem& problem, Surrogate& surrogate,
                             const std::vector<double>& x, TruthModel& truth,
                             const TrustRegionOptions& options) {
  ManagedProblem mp = problem.managed_problem();
  for (std::size_t j = 0; j < mp.variables.size(); ++j)
    if (!mp.variables[j].fixed) mp.variables[j].start = x[j];
  const TrustRegionSummary s = manage_model(mp, surrogate, truth, options);
  FullModelCheck c;
  c.mode = "trust region";
  c.x = s.x;
  c.rounds = s.rounds;
  c.trust_region_report = s.BriefReport();
  c.truth_runs = s.truth_evaluations;
  c.refits = s.refits;
  const ModelOutputs y = surrogate.predict(s.x);  // the refitted or corrected model
  c.model_point = problem.evaluate(problem.design_at(s.x), y);
  c.outputs = compare_outputs(y, s.truth);
  c.inside_interval = true;
  for (const auto& o : c.outputs) c.inside_interval = c.inside_interval && o.inside;
  judge_truth(problem, s.x, s.truth, c);
  if (!s.feasible)
    c.notes.push_back("the trust region ended without a design the full model finds feasible (" +
                      std::string(to_string(s.termination)) + ")");
  return c;
}

}  // namespace beltlab::designer
