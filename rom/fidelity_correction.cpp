#include "rom/fidelity_correction.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/normal_quantile.hpp"
#include "rom/reduced_model.hpp"
#include "rom/training_runs.hpp"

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
    // the corrected 95 % interval of the observed value (the run's own noise included).
    double se2 = 0, se2_alone = 0;
    int inside = 0;
    for (const auto& h : heldout) {
      if (!usable(*h.run)) continue;
      const double y = h.run->value[col];
      const OutputPrediction& p = h.predicted[j];
      const double corrected = p.value * std::exp(o.log_factor);
      const double e = corrected / y - 1, e_alone = p.value / y - 1;
      se2 += e * e;
      se2_alone += e_alone * e_alone;
      o.heldout_max_relative_error = std::max(o.heldout_max_relative_error, std::abs(e));
      const double noise = std::isfinite(h.run->std_error[col]) ? h.run->std_error[col] / y : 0.0;
      const double sd = std::sqrt(p.log_sd * p.log_sd + o.added_log_variance() + noise * noise);
      if (std::abs(std::log(y / corrected)) <= kZ95 * sd) ++inside;
      ++o.heldout_runs;
    }
    if (o.heldout_runs > 0) {
      o.heldout_rms_relative_error = std::sqrt(se2 / o.heldout_runs);
      o.heldout_rms_relative_error_uncorrected = std::sqrt(se2_alone / o.heldout_runs);
      o.heldout_coverage_95 = static_cast<double>(inside) / o.heldout_runs;
    }
    c.outputs.push_back(o);
  }
  return c;
}

}  // namespace beltlab::rom
