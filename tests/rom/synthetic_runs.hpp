#pragma once
// Synthetic training files whose truth is known, for the reduced model's tests: every modelled
// output is its physics baseline times a smooth known factor, observed with a known relative
// noise (its standard error stored with the run).
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "conveyor/design_keys.hpp"
#include "rom/output_baselines.hpp"
#include "rom/training_runs.hpp"
#include "sampling/sobol.hpp"

namespace beltlab_test {

using namespace beltlab;

/// Every modelled output's name and unit into t.outputs, t.output_units.
inline void add_modelled_outputs(rom::TrainingRuns& t) {
  for (const auto& o : rom::modelled_outputs()) {
    t.outputs.push_back(o.name);
    t.output_units.push_back(o.unit);
  }
}

/// Run r's outputs at design d: output j's mean is mean_of(j, its baseline's value), observed as
/// mean x (1 + rel_se e) with e from `noise` (standard normal) and stored with its standard error
/// rel_se x mean.
template <class MeanOf>
void observe_outputs(rom::TrainingRun& r, const conveyor::ConveyorDesign& d, double rel_se,
                     std::mt19937_64& rng, std::normal_distribution<double>& noise,
                     const MeanOf& mean_of) {
  const std::vector<double> b = rom::baseline_values(d);
  for (size_t j = 0; j < rom::modelled_outputs().size(); ++j) {
    const double mean = mean_of(j, b[static_cast<int>(rom::modelled_outputs()[j].baseline)]);
    r.value.push_back(mean * (1 + rel_se * noise(rng)));
    r.std_error.push_back(rel_se * mean);
  }
}

/// The truth of every modelled output at unit-cube point u: its baseline times a smooth factor
/// (a power-law-like trend and a bump), so that the model has something to learn beyond the
/// baseline.
inline double truth_factor(size_t output, double u0, double u1) {
  return std::exp(0.15 * (u0 - 0.5) - 0.1 * u1 + 0.05 * std::sin(3.0 * u0 + output) * u1);
}

/// A training file over (trough.pretension, trough.idler_spacing): n training runs and m
/// held-out ones at Sobol' points, each output = baseline x truth_factor x (1 + bias) x
/// (1 + noise e), e normal with relative standard error `rel_se` (stored with the run); every
/// run took `wall_time_s`. The same seed gives the same points (a coarse and a fine file of one
/// plan share them).
inline rom::TrainingRuns synthetic_runs(int n, int m, double rel_se, std::uint64_t seed,
                                        double bias = 0.0, double wall_time_s = 1.0) {
  rom::TrainingRuns t;
  t.plan_name = "synthetic";
  t.plan_fingerprint = "0";
  t.plan_text = "plan = \"synthetic\"";
  t.variables = {"trough.pretension", "trough.idler_spacing"};
  t.variable_units = {"N", "m"};
  t.variable_min = {5000, 0.8};
  t.variable_max = {30000, 2.0};
  t.variable_log = {0, 0};
  for (const auto& k : conveyor::design_keys()) {
    t.design_keys.push_back(k.spec.path);
    conveyor::ConveyorDesign d;
    d.operation.belt_speed_m_s = 2.0;
    t.design_values.push_back(conveyor::design_value(d, k.spec.path));
  }
  add_modelled_outputs(t);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  // Training and held-out points from two scrambles, as a plan makes them: a file with more
  // training runs starts with the same ones, and its held-out set is the same.
  sampling::SobolOptions so;
  so.seed = seed;
  Eigen::MatrixXd pts(n + m, 2);
  pts.topRows(n) = sampling::sobol_points(n, 2, so);
  so.seed = seed ^ 0x9e3779b97f4a7c15ull;
  pts.bottomRows(m) = sampling::sobol_points(m, 2, so);
  for (int i = 0; i < n + m; ++i) {
    rom::TrainingRun r;
    r.index = i;
    r.kind = i < n ? "train" : "heldout";
    r.x = {5000 + 25000 * pts(i, 0), 0.8 + 1.2 * pts(i, 1)};
    conveyor::ConveyorDesign d;
    d.operation.belt_speed_m_s = 2.0;
    d.operation.pretension_N = r.x[0];
    d.station.idler_spacing_m = r.x[1];
    observe_outputs(r, d, rel_se, rng, noise, [&](size_t j, double baseline) {
      return baseline * truth_factor(j, pts(i, 0), pts(i, 1)) * (1 + bias);
    });
    r.balanced = true;
    r.wall_time_s = wall_time_s;
    t.runs.push_back(r);
  }
  return t;
}

}  // namespace beltlab_test
