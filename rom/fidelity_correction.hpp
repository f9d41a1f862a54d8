#pragma once
// A reduced model fitted at one fidelity, carried to a higher one by a few runs there
// (docs/rom.md, "Fidelity correction"). Over the fidelities the training used (coarse, medium,
// fine trough runs) each output's ratio between two levels varies little over the design space
// (medium/fine over 20 paired designs: bulk flexure 1.195 +- 0.045, sag 1.031 +- 0.007), so the
// higher level is modelled as the reduced model times a constant per output: the autoregressive
// two-level model of Kennedy & O'Hagan (Biometrika 87, 2000) with rho fixed to 1 in log space
// and a constant discrepancy,
//   log y_high(x) = log y_model(x) + c + e,   e ~ N(0, s^2),
// c the mean and s the sample standard deviation of log(y_high / y_model) over the higher
// level's training runs (y_model the reduced model's prediction at their designs). A prediction
// adds c to the log value and s^2 (1 + 1/n) to its variance (a new design's ratio, and the
// uncertainty of the mean of n). The higher level's held-out runs judge it: their relative error
// and interval coverage, with and without the correction.
#include <string>
#include <vector>

namespace beltlab::rom {

struct TrainingRuns;
class ReducedModel;

/// One output's correction and how it did on the higher level's held-out runs.
struct OutputFidelityCorrection {
  int runs = 0;           // training runs of the higher level used
  double log_factor = 0;  // c
  double log_sd = 0;      // s
  int heldout_runs = 0;
  double heldout_rms_relative_error = 0, heldout_max_relative_error = 0;
  double heldout_rms_relative_error_uncorrected = 0;  // the reduced model alone
  double heldout_coverage_95 = 0;                     // of the corrected interval
  /// The variance a prediction adds to log(value): s^2 (1 + 1/n).
  double added_log_variance() const {
    return runs > 0 ? log_sd * log_sd * (1.0 + 1.0 / runs) : 0.0;
  }
};

/// The higher level: which plan, and the correction of every output of the model (in its order).
struct FidelityCorrection {
  std::string plan_name, plan_fingerprint, plan_text;
  std::vector<OutputFidelityCorrection> outputs;
  bool empty() const { return outputs.empty(); }
};

/// The correction of `model` to the level of `higher` (a training file of the same variables at
/// another fidelity). InputError naming what differs: other variables or units, the model's own
/// plan, an output the file lacks, fewer than 3 usable training runs of an output.
FidelityCorrection fit_fidelity_correction(const ReducedModel& model, const TrainingRuns& higher);

}  // namespace beltlab::rom
