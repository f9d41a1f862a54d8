#pragma once
// The reduced model's reports (docs/rom.md), each a table of held-out errors:
//   error_vs_time    every model level on the same held-out designs, against the finest:
//                    the analytic baselines, the reduced model, the full model at each fidelity;
//                    the relative error per output against the wall time per evaluation;
//   learning_curve   the held-out error against the number of full-model runs, for the
//                    space-filling design (its first k runs) and the adaptive one (a base of the
//                    first K runs and the adaptive runs after it);
//   multi_fidelity   at equal total run time, the fine held-out error of a model of fine runs
//                    only and of the co-kriging of fewer fine runs on coarse ones.
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "reduced_model.hpp"
#include "training_runs.hpp"

namespace beltlab::rom {

/// A full-model level of error_vs_time: a name and its training file (held-out runs at the
/// reference's design points).
struct FidelityLevel {
  std::string name;
  TrainingRuns runs;
};

/// `reference`: the finest level (its held-out runs are the truth); `levels`: the others; the
/// reduced model and the baselines are evaluated at the reference's held-out designs.
toml::table error_vs_time(const FidelityLevel& reference, const std::vector<FidelityLevel>& levels,
                          const ReducedModel& model);

/// The space-filling sizes `sizes` (first k training runs) and the adaptive runs after a base of
/// `adaptive_base` training runs, every `adaptive_step` runs; options as for the shipped fit.
toml::table learning_curve(const TrainingRuns& runs, const std::vector<int>& sizes,
                           int adaptive_base, int adaptive_step,
                           const ReducedModelOptions& options);

/// Budgets of `budgets` fine runs' mean wall time each: the fine-only model of that many fine
/// runs, and the co-kriging of half as many fine runs on the coarse runs the other half of the
/// budget buys (the first ones of the coarse file's design, which starts with the fine file's
/// points: the same plan seed and variables). Errors on the fine file's held-out runs.
toml::table multi_fidelity(const TrainingRuns& fine, const TrainingRuns& coarse,
                           const std::vector<int>& budgets, const ReducedModelOptions& options);

}  // namespace beltlab::rom
