#include "calibrated_material.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "fullmodel/io/toml_arrays.hpp"

namespace beltlab::calibration {

void check_calibrated_material(const CalibrationConfig& config) {
  const MaterialSpec& m = config.material;
  if (!m.given)
    throw InputError("--material-out: the calibration config " + config.source.string() +
                     " names no material file ([calibration] material), so there is no particle "
                     "material to write");
  for (const ParameterSpec& p : config.parameters)
    for (const PairBinding& b : p.applies_to)
      if (b.material_a != m.name && b.material_b != m.name)
        throw InputError("--material-out: parameter " + p.name + " sets the pair " + b.material_a +
                         "-" + b.material_b + ", which does not involve the material '" + m.name +
                         "' of the material file");
}

toml::table calibrated_material(const CalibrationConfig& config, const CalibrationSummary& summary,
                                const std::string& command_line, const std::string& code_version,
                                const std::string& created_utc) {
  check_calibrated_material(config);
  const MaterialSpec& m = config.material;
  toml::table material{{"name", m.name},
                       {"doc", "calibrated by beltlab calibrate (see [calibration])"},
                       {"density", m.density_kg_m3},
                       {"youngs_modulus", m.youngs_modulus_Pa},
                       {"poisson_ratio", m.poisson_ratio},
                       {"restitution", m.restitution}};
  if (!m.diameters_m.empty()) material.insert("diameters", io::number_array(m.diameters_m));
  if (!m.mass_fractions.empty())
    material.insert("mass_fractions", io::number_array(m.mass_fractions));

  // The pairs the parameters set, in the order they first appear; each with the material's
  // restitution, as the calibration's scenes had it.
  std::vector<std::array<std::string, 2>> order;
  std::map<std::array<std::string, 2>, toml::table> pairs;
  for (size_t i = 0; i < config.parameters.size(); ++i) {
    const ParameterSpec& p = config.parameters[i];
    const double value = summary.parameters.at(i).value;
    for (const PairBinding& b : p.applies_to) {
      std::array<std::string, 2> key = {b.material_a, b.material_b};
      std::sort(key.begin(), key.end());
      if (!pairs.count(key)) {
        order.push_back(key);
        toml::array names;
        names.push_back(b.material_a);
        names.push_back(b.material_b);
        pairs[key] = toml::table{{"materials", names}, {"restitution", m.restitution}};
      }
      pairs[key].insert_or_assign(b.key, value);
    }
  }
  toml::array pair_tables;
  for (const auto& k : order) pair_tables.push_back(pairs[k]);

  // Provenance and uncertainty.
  toml::table parameters;
  for (const ParameterEstimate& e : summary.parameters) {
    toml::table t{{"value", e.value}, {"lower_bound", e.lower},         {"upper_bound", e.upper},
                  {"fixed", e.fixed}, {"identifiable", e.identifiable}, {"at_bound", e.at_bound}};
    if (e.std_error) t.insert("std_error", *e.std_error);
    if (e.trade_off_range) {
      t.insert("trade_off_range",
               io::number_array({e.trade_off_range->first, e.trade_off_range->second}));
    }
    if (!e.note.empty()) t.insert("note", e.note);
    if (!e.caveat.empty()) t.insert("caveat", e.caveat);
    parameters.insert(e.name, t);
  }
  toml::table targets;
  for (const TargetOutcome& o : summary.targets) {
    toml::table t{{"result", o.result},
                  {"measured", o.value},
                  {"uncertainty", o.uncertainty},
                  {"surrogate", o.surrogate}};
    if (o.verified) {
      t.insert("dem_mean", o.verified->dem_mean);
      t.insert("dem_std_error", o.verified->dem_std_error);
      t.insert("met", o.verified->met);
    }
    if (!o.note.empty()) t.insert("note", o.note);
    targets.insert(o.name, t);
  }
  toml::table calibration{{"config", config.source.string()},
                          {"command_line", command_line},
                          {"code_version", code_version},
                          {"created_utc", created_utc},
                          {"status", termination_name(summary.termination)},
                          {"message", summary.message},
                          {"dem_runs", summary.dem_runs},
                          {"parameters", parameters},
                          {"targets", targets}};
  toml::table out{{"material", material}, {"pairs", pair_tables}};
  if (!m.measured.empty()) out.insert("measured", m.measured);
  out.insert("calibration", calibration);
  return out;
}

std::string calibrated_material_text(const toml::table& material) {
  std::ostringstream os;
  const auto* c = material["calibration"].as_table();
  os << "# A calibrated bulk material: scenes take it with\n"
     << "#   material_files = [\"PATH/TO/THIS.toml\"]\n"
     << "# (docs/calibration.md). Made by\n"
     << "#   " << (c ? (*c)["command_line"].value_or(std::string()) : std::string()) << "\n"
     << "# Do not edit the numbers by hand: calibrate again.\n\n"
     << material << "\n";
  return os.str();
}

}  // namespace beltlab::calibration
