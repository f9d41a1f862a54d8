#pragma once
// The designer's optimisation on a model (the ROM or the analytic baselines): every belt the
// design may carry is optimised over the continuous variables (idler spacing, pretension, and a
// continuous belt's stiffnesses), the best feasible optimum kept; the base design of the file is
// evaluated beside it; and the Pareto front of main resistance against idler stations per 100 m
// is swept by epsilon constraints on 100 / lT for the best belt (lT held at each value). The
// full-model check of the optimum is full_model_check.hpp's.
#include <string>
#include <vector>

#include "designer/design_problem.hpp"
#include "designer/optimizer.hpp"

namespace beltlab::designer {

struct DesignOptions {
  OptimizerOptions optimizer;
  int pareto_points = 6;  // 0: no Pareto front
  bool IsValid(std::string* why) const;
};

/// One belt's optimum.
struct BeltOptimum {
  BeltOption belt;
  // false: the belt lies outside the model's validity in a property the optimiser cannot change
  // (a catalogue belt's stiffness outside the ROM's training range); why names it.
  bool considered = true;
  std::vector<std::string> excluded_because;
  OptimizerSummary summary;
  DesignPoint point;  // at summary.x (the least violating point when infeasible)
  std::vector<std::string> outside_validity;  // of the optimum, all properties
};

/// One point of the sweep: the least main resistance at epsilon idler stations per 100 m.
struct ParetoRow {
  double epsilon = 0;
  bool feasible = false;
  bool pareto_optimal = false;  // no other point has fewer stations and less resistance
  std::string termination;
  double stations_per_100m = 0;
  double main_resistance_N_per_m = 0;
  std::vector<double> x;
  MainResistanceParts parts;
};

struct DesignSummary {
  std::string model;  // the model's description
  bool model_has_own_sag = false;
  DesignPoint base;  // the design file's own design (its belt) under the model
  std::vector<std::string> base_outside_validity;
  std::vector<BeltOptimum> belts;
  int best = -1;                  // index of the best feasible optimum in belts; -1: none feasible
  std::vector<ParetoRow> pareto;  // of the best belt (main resistance, whatever the objective)
  std::string pareto_note;        // why there is no front, where there is none
  int evaluations = 0;            // model evaluations, all stages
  double design_time_s = 0;       // the optimisation and the front
  bool feasible() const { return best >= 0; }
  const BeltOptimum& optimum() const { return belts.at(static_cast<std::size_t>(best)); }
};

/// Optimises the design for every belt on the model. base_belt is the design file's belt (the
/// base design's); belts the options to choose from (base_belt alone for a continuous belt).
/// Throws InputError for invalid settings or options.
DesignSummary optimise_design(const DesignSettings& settings, const BeltOption& base_belt,
                              const std::vector<BeltOption>& belts, const ConveyorModel& model,
                              const DesignOptions& options);

/// The design keys of the free variables of settings (the optimiser's).
std::vector<std::string> free_keys(const DesignSettings& settings);

}  // namespace beltlab::designer
