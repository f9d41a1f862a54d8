#pragma once
// A training plan of the reduced model (docs/rom.md): a trough scene template (its design is the
// base design, its fidelity keys those of every run, with the plan's [fidelity] overrides), the
// design variables with their ranges and why, the space-filling design that samples them, and
// a held-out set the fit never sees.
//
//   plan = "hettler_trough"
//   template = "../scenes/trough.toml"
//   sampling = "sobol"             # or "lhs" (maximin Latin hypercube)
//   seed = 20261223
//   runs = 48
//   heldout_runs = 12
//   [fidelity]
//   "bulk.diameters" = [0.03, 0.035, 0.04]
//   [variables."trough.idler_spacing"]
//   min = 0.8
//   max = 2.0
//   why = "DIN 22101 carrying-side spacings of fabric belts"
#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "conveyor/conveyor_design.hpp"

namespace beltlab::rom {

struct PlanVariable {
  std::string key;  // a design key of the trough scene (conveyor/design_keys.hpp)
  std::string unit;
  double min = 0, max = 0;
  bool log_scale = false;  // sampled (and modelled) in log(value): ranges over decades
  std::string why;         // the justification of the range, echoed into the runs file
};

enum class Sampling { kSobol, kLatinHypercube };

struct TrainingPlan {
  std::filesystem::path source;  // the plan file
  std::string name, title;
  std::filesystem::path template_file;  // resolved
  toml::table scene;                    // the template with [fidelity] applied
  conveyor::ConveyorDesign base;        // the template's design
  std::vector<PlanVariable> variables;  // in the order of their keys (TOML tables are sorted)
  Sampling sampling = Sampling::kSobol;
  unsigned long long seed = 1;
  int runs = 0, heldout_runs = 0;
  int threads = 1;   // OpenMP threads per run
  std::string text;  // the plan file as read (stored in the runs file; its hash identifies it)

  /// False, and why, for a plan that cannot run: no variables, a reversed or empty range, a key
  /// that is not a trough design key, no runs.
  bool IsValid(std::string* why) const;
  /// A hash of the plan's content (its text and the template's), so that a runs file made from
  /// another plan, or from an edited template, is refused.
  std::string fingerprint() const;
  /// The design points of the training set (`runs`, kind "train") and of the held-out set
  /// (`heldout_runs`, kind "heldout", an independent space-filling set of another seed), in the
  /// variables' units, in plan order.
  std::vector<std::vector<double>> training_points() const;
  std::vector<std::vector<double>> heldout_points() const;
  /// The unit-cube coordinate of a value of variable i (log where log_scale), and back.
  double to_unit(size_t i, double value) const;
  double from_unit(size_t i, double u) const;
};

/// Reads and validates a plan file; InputError naming the file and the key.
TrainingPlan read_training_plan(const std::filesystem::path& file);
/// The plan of a stored plan text (TrainingRuns::plan_text, ReducedModel::plan_text) with its
/// template read from template_file instead of the plan's own (relative) template key; `what`
/// names it in messages. Its fingerprint() equals the stored one exactly when template_file holds
/// the template the plan was made with (the designer's full-model check relies on this).
TrainingPlan read_training_plan_text(const std::string& text, const std::string& what,
                                     const std::filesystem::path& template_file);

}  // namespace beltlab::rom
