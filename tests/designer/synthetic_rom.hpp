#pragma once
// A synthetic "full model" for the designer's tests, and reduced models fitted to it: every
// output is its physics baseline (rom/output_baselines.hpp) times a known factor of the design,
// so that the designer's optimum on a ROM fitted to it, and the truth's own optimum, can be found
// independently. The sag factor passes through the two figures the issue quotes for the full
// model's centre-line sag against DIN 22101's: 0.6 at lT = 1 m, 5 kN and 2.3 at lT = 0.8 m,
// 30 kN (factor 0.6 (F / 5 kN)^0.688 (lT / 1 m)^-0.5: 0.6 x 6^0.688 x 0.8^-0.5 = 2.30).
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "conveyor/design_keys.hpp"
#include "designer/conveyor_model.hpp"
#include "designer/full_model_check.hpp"
#include "rom/output_baselines.hpp"
#include "rom/reduced_model.hpp"
#include "rom/training_runs.hpp"
#include "sampling/sobol.hpp"
#include "tests/rom/synthetic_runs.hpp"

namespace beltlab::designer_test {

/// The design of Hettler's rig as data/designs/hettler_rig.toml states it (and the trough scene).
inline conveyor::ConveyorDesign hettler_rig() {
  conveyor::ConveyorDesign d;
  d.operation.belt_speed_m_s = 2.0;
  d.belt.kelvin_voigt_time_s = 0.002;
  return d;
}

/// factor(output index of rom::modelled_outputs(), design): value = baseline x factor.
using Factor = std::function<double(std::size_t, const conveyor::ConveyorDesign&)>;

/// The synthetic full model's factors (see the file comment): sag as quoted, roll loads a little
/// above Krause-Hettler (seed 001: 3-11 % on the middle roll), the flexure parts below Hettler's
/// eq. (4), each varying smoothly with the pretension.
inline double synthetic_factor(std::size_t output, const conveyor::ConveyorDesign& d) {
  const double F = d.operation.pretension_N, lT = d.station.idler_spacing_m;
  const std::string& name = rom::modelled_outputs()[output].name;
  if (name == "sag_max_m") return 0.6 * std::pow(F / 5000, 0.688) * std::pow(lT, -0.5);
  if (name == "middle_normal_N") return 1.07 - 0.02 * (lT - 1);
  if (name == "side_normal_N") return 0.95 + 0.01 * F / 1e4;
  if (name == "bulk_flexure_resistance_energy_N") return 0.8 * std::pow(F / 1e4, 0.1);
  if (name == "belt_flexure_resistance_N") return 0.7;
  return 1.0 + 0.02 * (lT - 1);
}

struct SyntheticVariable {
  std::string key;
  double min, max;
  bool log = false;
};

/// A training file of n training and m held-out runs at scrambled Sobol' points of `variables`
/// around `base`, every output baseline x factor x (1 + rel_se e), e standard normal, its
/// standard error rel_se x mean stored with it.
inline rom::TrainingRuns synthetic_training(const conveyor::ConveyorDesign& base,
                                            const std::vector<SyntheticVariable>& variables, int n,
                                            int m, double rel_se, std::uint64_t seed,
                                            const Factor& factor = synthetic_factor) {
  rom::TrainingRuns t;
  t.plan_name = "synthetic";
  t.plan_fingerprint = "synthetic-" + std::to_string(seed);
  t.plan_text = "plan = \"synthetic\"";
  for (const auto& v : variables) {
    t.variables.push_back(v.key);
    t.variable_units.push_back(conveyor::design_key(v.key).spec.unit);
    t.variable_min.push_back(v.min);
    t.variable_max.push_back(v.max);
    t.variable_log.push_back(v.log ? 1 : 0);
  }
  for (const auto& k : conveyor::design_keys()) {
    t.design_keys.push_back(k.spec.path);
    t.design_values.push_back(conveyor::design_value(base, k.spec.path));
  }
  t.design_keys.push_back(rom::kGravityKey);
  t.design_values.push_back(base.operation.gravity_m_s2);
  beltlab_test::add_modelled_outputs(t);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  sampling::SobolOptions so;
  so.seed = seed;
  const Eigen::MatrixXd pts = sampling::sobol_points(n + m, static_cast<int>(variables.size()), so);
  for (int i = 0; i < n + m; ++i) {
    rom::TrainingRun r;
    r.index = i;
    r.kind = i < n ? "train" : "heldout";
    conveyor::ConveyorDesign d = base;
    for (std::size_t k = 0; k < variables.size(); ++k) {
      const auto& v = variables[k];
      const double u = pts(i, static_cast<Eigen::Index>(k));
      const double x = v.log ? v.min * std::pow(v.max / v.min, u) : v.min + u * (v.max - v.min);
      r.x.push_back(x);
      conveyor::set_design_value(d, v.key, x);
    }
    beltlab_test::observe_outputs(r, d, rel_se, rng, noise, [&](std::size_t j, double baseline) {
      return baseline * factor(j, d);
    });
    r.balanced = true;
    t.runs.push_back(r);
  }
  return t;
}

/// A reduced model of a training file, fitted with few optimiser starts (the tests' speed).
inline rom::ReducedModel fit_rom(const rom::TrainingRuns& runs) {
  rom::ReducedModelOptions o;
  o.gp.starts = 2;
  o.folds = 2;
  return rom::ReducedModel::fit(runs, o);
}

/// The synthetic full model as a conveyor model: its exact values, with value -+ 1.96 rel_se as
/// its bounds (a full-model run's window noise, so that a constraint on its upper bound is the
/// one the trust region judges the truth by).
class SyntheticModel final : public designer::ConveyorModel {
 public:
  explicit SyntheticModel(double rel_se, Factor factor = synthetic_factor)
      : rel_se_(rel_se), factor_(std::move(factor)) {}
  std::string description() const override { return "synthetic full model"; }
  designer::ModelOutputs predict(const conveyor::ConveyorDesign& d) const override {
    const std::vector<double> b = rom::baseline_values(d);
    designer::ModelOutputs y;
    for (const auto& name : designer::conveyor_output_names())
      for (std::size_t j = 0; j < rom::modelled_outputs().size(); ++j)
        if (rom::modelled_outputs()[j].name == name) {
          const double v = b[static_cast<int>(rom::modelled_outputs()[j].baseline)] * factor_(j, d);
          y.mean.push_back(v);
          y.lower95.push_back(v * (1 - 1.959963984540054 * rel_se_));
          y.upper95.push_back(v * (1 + 1.959963984540054 * rel_se_));
        }
    return y;
  }
  bool has_own_sag() const override { return true; }
  std::vector<std::string> outside_validity(const conveyor::ConveyorDesign&,
                                            const std::vector<std::string>&) const override {
    return {};
  }

 private:
  double rel_se_;
  Factor factor_;
};

/// The synthetic full model as the truth of the model management (standard error rel_se).
class SyntheticTruth final : public designer::TruthModel {
 public:
  SyntheticTruth(const designer::DesignProblem& problem, double rel_se, Factor factor)
      : problem_(problem), model_(rel_se, std::move(factor)), rel_se_(rel_se) {}
  designer::TruthResult evaluate(const std::vector<double>& x) override {
    ++calls;
    const designer::ModelOutputs y = model_.predict(problem_.design_at(x));
    designer::TruthResult t;
    t.value = y.mean;
    for (double v : y.mean) t.standard_error.push_back(rel_se_ * v);
    return t;
  }
  int calls = 0;

 private:
  const designer::DesignProblem& problem_;
  SyntheticModel model_;
  double rel_se_;
};

}  // namespace beltlab::designer_test
