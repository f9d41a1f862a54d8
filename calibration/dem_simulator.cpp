#include "dem_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/toml_arrays.hpp"

namespace beltlab::calibration {

namespace fs = std::filesystem;

namespace {

std::string fnv1a_hex(const std::string& s) {
  unsigned long long h = 1469598103934665603ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

bool binds(const PairBinding& b, const std::string& a0, const std::string& a1) {
  return (a0 == b.material_a && a1 == b.material_b) || (a0 == b.material_b && a1 == b.material_a);
}

/// The two material names of a [[pairs]] entry, or false if it has none.
bool pair_materials(const toml::node& entry, std::string& a0, std::string& a1) {
  const auto* pt = entry.as_table();
  const auto* m = pt ? (*pt)["materials"].as_array() : nullptr;
  if (!m || m->size() != 2) return false;
  a0 = (*m)[0].value_or(std::string());
  a1 = (*m)[1].value_or(std::string());
  return true;
}

/// The material file's grit in a scene template: density, stiffness, the restitution of its
/// pairs and, where the scene takes them, its size classes.
void apply_material(const MaterialSpec& m, const TargetSpec& target, toml::table& t) {
  const std::string scene = t["scene"].value_or(std::string());
  auto* mats = t["materials"].as_table();
  auto* mt = mats ? (*mats)[m.name].as_table() : nullptr;
  if (!mt)
    throw InputError("scene '" + target.scene.string() + "' has no [materials." + m.name +
                     "] (the material file's material.name)");
  mt->insert_or_assign("density", m.density_kg_m3);
  mt->insert_or_assign("youngs_modulus", m.youngs_modulus_Pa);
  mt->insert_or_assign("poisson_ratio", m.poisson_ratio);
  if (auto* pairs = t["pairs"].as_array())
    for (auto& e : *pairs) {
      std::string a0, a1;
      if (pair_materials(e, a0, a1) && (a0 == m.name || a1 == m.name))
        e.as_table()->insert_or_assign("restitution", m.restitution);
    }
  if (m.diameters_m.empty()) return;
  const auto& schema = fullmodel::scene_schema(scene);
  if (!schema.find(scene + ".diameters") || !schema.find(scene + ".mass_fractions")) return;
  auto* st = t[scene].as_table();
  if (!st) {
    t.insert(scene, toml::table{});
    st = t[scene].as_table();
  }
  st->insert_or_assign("diameters", io::number_array(m.diameters_m));
  st->insert_or_assign("mass_fractions", io::number_array(m.mass_fractions));
}

}  // namespace

DemSimulator::DemSimulator(const CalibrationConfig& config, fs::path runs_dir, int threads,
                           bool quiet)
    : cfg_(config), runs_dir_(std::move(runs_dir)) {
  evaluation::EvaluatorOptions options;
  options.threads = threads;
  options.quiet = quiet;
  options.keep_records = !runs_dir_.empty();
  const auto where = cfg_.source.string() + ": ";
  // bound[i][b]: binding b of parameter i reaches a [[pairs]] entry of some target's scene.
  std::vector<std::vector<bool>> bound;
  for (const auto& p : cfg_.parameters) bound.emplace_back(p.applies_to.size(), false);
  for (const auto& target : cfg_.targets) {
    toml::table tab = io::read_scene_file(target.scene);
    const std::string source = target.scene.string();
    try {
      if (cfg_.material.given) apply_material(cfg_.material, target, tab);
      io::apply_overrides(tab, target.overrides);
    } catch (const InputError& e) {
      throw InputError(where + "targets." + target.name + ": " + e.what());
    }
    // Each parameter sets its keys of every [[pairs]] entry it binds; the last parameter that
    // binds a key sets it.
    TargetModel model;
    std::vector<evaluation::KeyParameter> keyed;
    if (const auto* pairs = tab["pairs"].as_array())
      for (size_t i = 0; i < cfg_.parameters.size(); ++i) {
        evaluation::KeyParameter kp{cfg_.parameters[i].name, {}};
        for (size_t e = 0; e < pairs->size(); ++e) {
          std::string a0, a1;
          if (!pair_materials((*pairs)[e], a0, a1)) continue;
          const auto& bindings = cfg_.parameters[i].applies_to;
          for (size_t b = 0; b < bindings.size(); ++b)
            if (binds(bindings[b], a0, a1)) {
              kp.keys.push_back("pairs." + std::to_string(e) + "." + bindings[b].key);
              bound[i][b] = true;
            }
        }
        if (kp.keys.empty()) continue;
        model.parameters.push_back(static_cast<int>(i));
        keyed.push_back(std::move(kp));
      }
    try {
      model.evaluator = std::make_unique<evaluation::KeyEvaluator>(
          std::move(tab), source, std::move(keyed), std::vector<std::string>{target.result},
          options);
    } catch (const InputError& e) {
      throw InputError(where + "targets." + target.name + ": " + e.what());
    }
    targets_.push_back(std::move(model));
  }
  for (size_t i = 0; i < cfg_.parameters.size(); ++i)
    for (size_t b = 0; b < bound[i].size(); ++b)
      if (!bound[i][b]) {
        const auto& binding = cfg_.parameters[i].applies_to[b];
        throw InputError(where + "parameters." + cfg_.parameters[i].name +
                         ".applies_to: no target scene has a [[pairs]] entry for materials '" +
                         binding.material_a + "' and '" + binding.material_b + "'");
      }
  // Every target's scene must be valid with the parameters at their lower bounds.
  std::vector<double> lower;
  for (const auto& p : cfg_.parameters) lower.push_back(p.fixed ? *p.fixed : p.lower);
  for (size_t t = 0; t < cfg_.targets.size(); ++t) {
    try {
      scene_text(static_cast<int>(t), lower);
    } catch (const InputError& e) {
      throw InputError(where + "targets." + cfg_.targets[t].name + ": " + e.what());
    }
  }
  if (!runs_dir_.empty()) fs::create_directories(runs_dir_);
}

bool DemSimulator::affects(int target, int parameter) const {
  const auto& p = targets_[target].parameters;
  return std::find(p.begin(), p.end(), parameter) != p.end();
}

std::vector<double> DemSimulator::evaluator_values(int target,
                                                   const std::vector<double>& parameters) const {
  if (parameters.size() != cfg_.parameters.size())
    throw InputError(cfg_.source.string() + ": " + std::to_string(parameters.size()) +
                     " parameter values given, " + std::to_string(cfg_.parameters.size()) +
                     " expected");
  std::vector<double> values;
  for (int i : targets_[target].parameters) values.push_back(parameters[i]);
  return values;
}

toml::table DemSimulator::scene_table(int target, const std::vector<double>& parameters) const {
  return targets_[target].evaluator->scene_table(evaluator_values(target, parameters));
}

std::string DemSimulator::scene_text(int target, const std::vector<double>& parameters) const {
  // Which file a material or pair came from (its `source`, set where a scene takes a material
  // file) is a note, not an input of the run: a template that takes its grit from the material
  // file instead of repeating its numbers makes the same runs, and must find them stored.
  toml::table t = scene_table(target, parameters);
  if (auto* mats = t["materials"].as_table())
    for (auto& [name, m] : *mats)
      if (auto* mt = m.as_table()) mt->erase("source");
  if (auto* pairs = t["pairs"].as_array())
    for (auto& e : *pairs)
      if (auto* pt = e.as_table()) pt->erase("source");
  return fullmodel::make_scene(std::move(t), {}, cfg_.targets[target].scene.string())->to_toml();
}

std::string DemSimulator::key(int target, const std::vector<double>& parameters,
                              unsigned long long seed) const {
  return cfg_.targets[target].name + ":" + fnv1a_hex(scene_text(target, parameters)) + ":" +
         std::to_string(seed);
}

fs::path DemSimulator::run_stem(int target, const std::vector<double>& parameters,
                                unsigned long long seed) const {
  if (runs_dir_.empty()) return {};
  std::string name = "run_" + key(target, parameters, seed);
  std::replace(name.begin(), name.end(), ':', '_');
  return runs_dir_ / name;
}

RunResult DemSimulator::run(int target, const std::vector<double>& parameters,
                            unsigned long long seed) {
  const fs::path stem = run_stem(target, parameters, seed);
  return accept(
      target,
      targets_[target].evaluator->evaluate(evaluator_values(target, parameters), seed, stem), stem);
}

void DemSimulator::run_all(const std::vector<RunRequest>& runs, const RunDone& done) {
  std::vector<evaluation::BatchRequest> requests;
  for (const auto& r : runs)
    requests.push_back({targets_[r.target].evaluator.get(),
                        evaluator_values(r.target, r.parameters), r.seed,
                        run_stem(r.target, r.parameters, r.seed)});
  evaluation::evaluate_batch(
      requests, [&](size_t index, evaluation::Evaluation&& e, std::exception_ptr error) {
        const RunRequest& r = runs[index];
        RunResult result;
        if (!error) {
          try {
            result = accept(r.target, e, requests[index].failure_state_stem);
          } catch (...) {
            error = std::current_exception();
          }
        }
        done(index, result, error);
      });
}

RunResult DemSimulator::accept(int target, const evaluation::Evaluation& evaluation,
                               const fs::path& stem) const {
  const auto& ts = cfg_.targets[target];
  const evaluation::OutputValue& out = evaluation.output(ts.result);
  RunResult r;
  r.value = out.value;
  r.std_error = std::isnan(out.std_error) ? 0.0 : out.std_error;
  r.wall_time_s = evaluation.wall_time_s;
  r.warnings = evaluation.warnings;
  if (!runs_dir_.empty())
    io::write_hdf5(evaluation.record,
                   {"beltlab calibrate " + cfg_.source.string(), io::utc_now_iso8601()},
                   stem.string() + ".h5");
  return r;
}

}  // namespace beltlab::calibration
