#include "rom/fidelity_correction.hpp"

#include <cmath>
#include <tuple>

#include "core/error.hpp"
#include "rom/reduced_model.hpp"
#include "rom/training_runs.hpp"
#include "rom/validation.hpp"

namespace beltlab::rom {

FidelityCorrection fit_fidelity_correction(const ReducedModel& model, const TrainingRuns& higher) {
  const std::string what = "the higher fidelity's runs (plan '" + higher.plan_name + "')";
  if (!model.fidelity_correction().empty())
    throw InputError("the reduced model carries a fidelity correction already (plan '" +
                     model.fidelity_correction().plan_name + "')");
  if (higher.plan_fingerprint == model.plan_fingerprint())
    throw InputError(what +
                     " are of the reduced model's own plan: a correction needs another "
                     "fidelity");
  if (higher.variables != model.variables() || higher.variable_units != model.variable_units())
    throw InputError(what + " vary other variables (or units) than the reduced model's");

  // The reduced model's predictions at the higher level's usable runs.
  struct Run {
    const TrainingRun* run;
    std::vector<OutputPrediction> predicted;
  };
  std::vector<Run> train, heldout;
  for (const auto& r : higher.runs) {
    if (r.failed || !r.balanced) continue;
    (r.kind == "heldout" ? heldout : train).push_back({&r, model.predict(r.x)});
  }

  FidelityCorrection c;
  c.plan_name = higher.plan_name;
  c.plan_fingerprint = higher.plan_fingerprint;
  c.plan_text = higher.plan_text;
  const auto& outputs = model.outputs();
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    const std::string& name = outputs[j].output.name;
    const std::size_t col = higher.output_column(name);  // InputError naming it if absent
    const auto usable = [col](const TrainingRun& r) {
      return std::isfinite(r.value[col]) && r.value[col] > 0;
    };
    OutputFidelityCorrection o;
    std::vector<double> d;
    for (const auto& t : train)
      if (usable(*t.run)) d.push_back(std::log(t.run->value[col] / t.predicted[j].value));
    if (d.size() < 3)
      throw InputError(what + ": " + std::to_string(d.size()) + " usable training runs of '" +
                       name + "'; a correction needs at least 3");
    o.runs = static_cast<int>(d.size());
    for (double v : d) o.log_factor += v / o.runs;
    for (double v : d) o.log_sd += (v - o.log_factor) * (v - o.log_factor) / (o.runs - 1);
    o.log_sd = std::sqrt(o.log_sd);

    // The held-out runs: relative errors with and without the correction, and the coverage of
    // the corrected 95 % interval of the observed value (the run's own noise included), in log.
    std::vector<double> observed, corrected, alone, log_observed, log_corrected, variance;
    for (const auto& h : heldout) {
      if (!usable(*h.run)) continue;
      const double y = h.run->value[col];
      const OutputPrediction& p = h.predicted[j];
      observed.push_back(y);
      alone.push_back(p.value);
      corrected.push_back(p.value * std::exp(o.log_factor));
      log_observed.push_back(std::log(y));
      log_corrected.push_back(std::log(corrected.back()));
      const double noise = std::isfinite(h.run->std_error[col]) ? h.run->std_error[col] / y : 0.0;
      variance.push_back(p.log_sd * p.log_sd + o.added_log_variance() + noise * noise);
    }
    o.heldout_runs = static_cast<int>(observed.size());
    if (o.heldout_runs > 0) {
      std::tie(o.heldout_rms_relative_error, o.heldout_max_relative_error) =
          relative_errors(corrected, observed);
      o.heldout_rms_relative_error_uncorrected = relative_errors(alone, observed).first;
      const auto eigen = [](const std::vector<double>& v) {
        return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
      };
      o.heldout_coverage_95 =
          validation_metrics(eigen(log_observed), eigen(log_corrected), eigen(variance))
              .coverage_95;
    }
    c.outputs.push_back(o);
  }
  return c;
}

}  // namespace beltlab::rom
