#include "calibration_config.hpp"

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "core/options_validity.hpp"
#include "surrogate.hpp"

namespace beltlab::calibration {

namespace fs = std::filesystem;

namespace {

std::string where(const fs::path& source) {
  return source.string() + ": ";
}

double need_real(const toml::table& t, const std::string& key, const std::string& path,
                 const fs::path& src) {
  const auto* n = t.get(key);
  if (!n) throw InputError(where(src) + path + " is required");
  if (auto v = n->value<double>()) return *v;
  throw InputError(where(src) + path + " must be a number");
}

std::optional<double> opt_real(const toml::table& t, const std::string& key,
                               const std::string& path, const fs::path& src) {
  const auto* n = t.get(key);
  if (!n) return std::nullopt;
  if (auto v = n->value<double>()) return *v;
  throw InputError(where(src) + path + " must be a number");
}

std::string need_string(const toml::table& t, const std::string& key, const std::string& path,
                        const fs::path& src) {
  const auto* n = t.get(key);
  if (!n || !n->is_string()) throw InputError(where(src) + path + " (a string) is required");
  return *n->value<std::string>();
}

long long int_in(const toml::table& t, const std::string& key, long long dflt, long long lo,
                 long long hi, const std::string& path, const fs::path& src) {
  const auto* n = t.get(key);
  if (!n) return dflt;
  auto v = n->value<long long>();
  if (!v || !n->is_integer())
    throw InputError(where(src) + path + " must be an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  if (*v < lo || *v > hi)
    throw InputError(where(src) + path + " = " + std::to_string(*v) + " is outside [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return *v;
}

std::vector<double> real_list(const toml::table& t, const std::string& key, const std::string& path,
                              const fs::path& src) {
  std::vector<double> out;
  const auto* n = t.get(key);
  if (!n) return out;
  if (!n->is_array()) throw InputError(where(src) + path + " must be an array of numbers");
  for (const auto& e : *n->as_array()) {
    auto v = e.value<double>();
    if (!v) throw InputError(where(src) + path + " must be an array of numbers");
    out.push_back(*v);
  }
  return out;
}

void check_keys(const toml::table& t, const std::set<std::string>& allowed, const std::string& path,
                const fs::path& src) {
  for (auto&& [k, v] : t)
    if (!allowed.count(std::string(k.str())))
      throw InputError(where(src) + "unknown key '" + (path.empty() ? "" : path + ".") +
                       std::string(k.str()) + "'; allowed: " + known_names(allowed));
}

MaterialSpec read_material(const fs::path& file) {
  MaterialSpec m;
  m.given = true;
  m.file = file;
  const toml::table t = io::read_toml_file(file);
  // A material file's [[pairs]] and [calibration] (fullmodel/io/material_file.hpp) are the
  // scenes' and the provenance's: a calibration sets its own pair parameters.
  check_keys(t, {"material", "measured", "pairs", "calibration"}, "", file);
  const auto* mt = t["material"].as_table();
  if (!mt) throw InputError(where(file) + "[material] table is required");
  check_keys(*mt,
             {"name", "density", "youngs_modulus", "poisson_ratio", "restitution", "diameters",
              "mass_fractions", "doc"},
             "material", file);
  m.name = need_string(*mt, "name", "material.name", file);
  m.density_kg_m3 = need_real(*mt, "density", "material.density", file);
  m.youngs_modulus_Pa = need_real(*mt, "youngs_modulus", "material.youngs_modulus", file);
  m.poisson_ratio = opt_real(*mt, "poisson_ratio", "material.poisson_ratio", file).value_or(0.3);
  m.restitution = opt_real(*mt, "restitution", "material.restitution", file).value_or(0.5);
  m.diameters_m = real_list(*mt, "diameters", "material.diameters", file);
  m.mass_fractions = real_list(*mt, "mass_fractions", "material.mass_fractions", file);
  if (const auto* ms = t["measured"].as_table()) m.measured = *ms;
  return m;
}

ParameterSpec read_parameter(const toml::table& pt, const std::string& path, const fs::path& src) {
  check_keys(pt, {"name", "bounds", "fixed", "applies_to", "doc"}, path, src);
  ParameterSpec p;
  p.name = need_string(pt, "name", path + ".name", src);
  const std::string pp = "parameters." + p.name;
  const auto b = real_list(pt, "bounds", pp + ".bounds", src);
  if (b.size() != 2) throw InputError(where(src) + pp + ".bounds must be [lower, upper]");
  p.lower = b[0];
  p.upper = b[1];
  p.fixed = opt_real(pt, "fixed", pp + ".fixed", src);
  if (const auto* n = pt.get("doc")) p.doc = n->value_or(std::string());
  const auto* ap = pt.get("applies_to") ? pt.get("applies_to")->as_array() : nullptr;
  if (!ap || ap->empty())
    throw InputError(where(src) + pp +
                     ".applies_to must list [material, material, key] triples, key one of "
                     "friction, rolling_friction");
  for (const auto& e : *ap) {
    const auto* a = e.as_array();
    if (!a || a->size() != 3 || !(*a)[0].is_string() || !(*a)[1].is_string() ||
        !(*a)[2].is_string())
      throw InputError(where(src) + pp + ".applies_to: each entry is [material, material, key]");
    p.applies_to.push_back({*(*a)[0].value<std::string>(), *(*a)[1].value<std::string>(),
                            *(*a)[2].value<std::string>()});
  }
  return p;
}

TargetSpec read_target(const toml::table& tt, const std::string& path, const fs::path& base,
                       const fs::path& src) {
  check_keys(tt, {"name", "scene", "result", "value", "uncertainty", "set", "doc"}, path, src);
  TargetSpec ts;
  ts.name = need_string(tt, "name", path + ".name", src);
  const std::string tp = "targets." + ts.name;
  ts.scene = base / need_string(tt, "scene", tp + ".scene", src);
  if (!fs::exists(ts.scene))
    throw InputError(where(src) + tp + ".scene: file '" + ts.scene.string() + "' not found");
  ts.result = need_string(tt, "result", tp + ".result", src);
  ts.value = need_real(tt, "value", tp + ".value", src);
  ts.uncertainty = need_real(tt, "uncertainty", tp + ".uncertainty", src);
  if (const auto* s = tt.get("set")) {
    if (!s->is_array())
      throw InputError(where(src) + tp + ".set must be an array of \"key=value\"");
    for (const auto& e : *s->as_array()) {
      if (!e.is_string())
        throw InputError(where(src) + tp + ".set must be an array of \"key=value\"");
      ts.overrides.push_back(io::parse_override(*e.value<std::string>()));
    }
  }
  return ts;
}

bool material_is_valid(const MaterialSpec& m, std::string* why) {
  const std::string in = "material file '" + m.file.string() + "': ";
  if (!(m.density_kg_m3 > 0) || m.density_kg_m3 > 1e5)
    return invalid(why, in + "material.density (kg/m3) must be in (0, 1e5]");
  if (!(m.youngs_modulus_Pa > 0))
    return invalid(why, in + "material.youngs_modulus (Pa) must be > 0");
  if (!(m.poisson_ratio >= 0 && m.poisson_ratio <= 0.5))
    return invalid(why, in + "material.poisson_ratio (-) must be in [0, 0.5]");
  if (!(m.restitution > 0 && m.restitution <= 1))
    return invalid(why, in + "material.restitution (-) must be in (0, 1]");
  if (m.diameters_m.size() != m.mass_fractions.size())
    return invalid(why, in + "material.mass_fractions: " + std::to_string(m.mass_fractions.size()) +
                            " values for " + std::to_string(m.diameters_m.size()) + " diameters");
  for (double d : m.diameters_m)
    if (!(d > 0)) return invalid(why, in + "material.diameters (m) must be > 0");
  return true;
}

bool parameter_is_valid(const ParameterSpec& p, std::string* why) {
  const std::string pp = "parameters." + p.name;
  const std::string bounds =
      pp + ".bounds = [" + std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]";
  if (!(p.lower >= 0) || !(p.upper <= 10))
    return invalid(why, bounds + " must lie within [0, 10] (friction coefficients)");
  if (!(p.lower < p.upper))
    return invalid(why, bounds + ": lower bound must be below the upper bound" +
                            (p.lower > p.upper ? " (reversed?)" : ""));
  if (p.fixed && (*p.fixed < p.lower || *p.fixed > p.upper))
    return invalid(why, pp + ".fixed = " + std::to_string(*p.fixed) + " lies outside its bounds");
  if (p.applies_to.empty())
    return invalid(why, pp + ".applies_to must list [material, material, key] triples");
  for (const auto& b : p.applies_to)
    if (b.key != "friction" && b.key != "rolling_friction")
      return invalid(
          why, pp + ".applies_to: key '" + b.key + "' must be one of: friction, rolling_friction");
  return true;
}

bool target_is_valid(const TargetSpec& t, std::string* why) {
  const std::string tp = "targets." + t.name;
  if (!std::isfinite(t.value)) return invalid(why, tp + ".value must be finite");
  if (!(t.uncertainty > 0) || !std::isfinite(t.uncertainty))
    return invalid(why, tp + ".uncertainty (1 sigma, same unit as the result) must be > 0");
  return true;
}

}  // namespace

std::vector<int> CalibrationConfig::free_parameters() const {
  std::vector<int> f;
  for (size_t i = 0; i < parameters.size(); ++i)
    if (!parameters[i].fixed) f.push_back(static_cast<int>(i));
  return f;
}

int CalibrationConfig::automatic_initial_points() const {
  return basis_terms(Basis::Quadratic, static_cast<int>(free_parameters().size())) + 2;
}

int CalibrationConfig::design_points() const {
  return initial_points > 0 ? initial_points : automatic_initial_points();
}

int CalibrationConfig::refinement_points() const {
  return refine_points > 0 ? refine_points : static_cast<int>(free_parameters().size()) + 1;
}

bool CalibrationConfig::IsValid(std::string* why) const {
  if (material.given && !material_is_valid(material, why)) return false;
  if (parameters.empty())
    return invalid(why, "[[parameters]] (name, bounds, applies_to) is required");
  for (const auto& p : parameters)
    if (!parameter_is_valid(p, why)) return false;
  if (parameters.size() > 6)
    return invalid(why, "at most 6 parameters (the surrogate is a quadratic)");
  if (targets.empty())
    return invalid(why, "[[targets]] (name, scene, result, value, uncertainty) is required");
  for (const auto& t : targets)
    if (!target_is_valid(t, why)) return false;
  if (replicates < 1 || replicates > 100)
    return invalid(
        why, "calibration.replicates = " + std::to_string(replicates) + " is outside [1, 100]");
  if (max_rounds < 1) return invalid(why, "calibration.max_rounds must be >= 1");
  if (threads < 1) return invalid(why, "calibration.threads must be >= 1");
  if (initial_points < 0 || refine_points < 0)
    return invalid(why, "calibration.initial_points and refine_points must be >= 0 (0: automatic)");
  const int free_count = static_cast<int>(free_parameters().size());
  if (free_count == 0) return invalid(why, "every parameter is fixed: nothing to calibrate");
  if (budget <= 0)
    return invalid(
        why, "calibration.budget = " + std::to_string(budget) + ": the DEM run budget must be > 0");
  const int points = design_points();
  const int min_points = basis_terms(Basis::Linear, free_count) + 2;
  if (points < min_points)
    return invalid(why, "calibration.initial_points = " + std::to_string(points) +
                            ": a surrogate in " + std::to_string(free_count) +
                            " parameters needs at least " + std::to_string(min_points) +
                            " design points");
  const int need = points * runs_per_point() + runs_per_point();
  if (budget < need)
    return invalid(why, "calibration.budget = " + std::to_string(budget) +
                            " DEM runs cannot cover the initial design and one verification: (" +
                            std::to_string(points) + " points + 1) x " +
                            std::to_string(replicates) + " replicates x " +
                            std::to_string(targets.size()) + " targets = " + std::to_string(need) +
                            " runs; raise the budget or lower "
                            "calibration.initial_points / calibration.replicates");
  return true;
}

CalibrationConfig parse_calibration_config(const toml::table& t, const fs::path& src) {
  CalibrationConfig c;
  c.source = src;
  c.raw = t;
  const fs::path base = src.has_parent_path() ? src.parent_path() : fs::path(".");
  check_keys(t, {"calibration", "parameters", "targets"}, "", src);
  const auto* cal = t["calibration"].as_table();
  if (!cal) throw InputError(where(src) + "[calibration] table is required");
  check_keys(*cal,
             {"title", "material", "replicates", "budget", "initial_points", "refine_points",
              "max_rounds", "seed", "threads"},
             "calibration", src);
  if (const auto* n = cal->get("title")) c.title = n->value_or(std::string());
  if (cal->get("material"))
    c.material = read_material(base / need_string(*cal, "material", "calibration.material", src));
  c.replicates =
      static_cast<int>(int_in(*cal, "replicates", 1, 1, 100, "calibration.replicates", src));
  c.budget = static_cast<int>(int_in(*cal, "budget", 40, 0, 1000000, "calibration.budget", src));
  c.initial_points = static_cast<int>(
      int_in(*cal, "initial_points", 0, 0, 10000, "calibration.initial_points", src));
  c.refine_points = static_cast<int>(
      int_in(*cal, "refine_points", 0, 0, 10000, "calibration.refine_points", src));
  c.max_rounds =
      static_cast<int>(int_in(*cal, "max_rounds", 20, 1, 1000, "calibration.max_rounds", src));
  c.seed = static_cast<unsigned long long>(
      int_in(*cal, "seed", 1, 0, 1LL << 62, "calibration.seed", src));
  c.threads = static_cast<int>(int_in(*cal, "threads", 1, 1, 1024, "calibration.threads", src));

  const auto* params = t["parameters"].as_array();
  if (!params || params->empty())
    throw InputError(where(src) + "[[parameters]] (name, bounds, applies_to) is required");
  for (size_t i = 0; i < params->size(); ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    const auto* pt = (*params)[i].as_table();
    if (!pt) throw InputError(where(src) + path + " must be a table");
    ParameterSpec p = read_parameter(*pt, path, src);
    for (const auto& q : c.parameters)
      if (q.name == p.name) throw InputError(where(src) + "parameters." + p.name + ": given twice");
    c.parameters.push_back(std::move(p));
  }
  const auto* targets = t["targets"].as_array();
  if (!targets || targets->empty())
    throw InputError(where(src) +
                     "[[targets]] (name, scene, result, value, uncertainty) is required");
  for (size_t i = 0; i < targets->size(); ++i) {
    const std::string path = "targets[" + std::to_string(i) + "]";
    const auto* tt = (*targets)[i].as_table();
    if (!tt) throw InputError(where(src) + path + " must be a table");
    TargetSpec ts = read_target(*tt, path, base, src);
    for (const auto& q : c.targets)
      if (q.name == ts.name) throw InputError(where(src) + "targets." + ts.name + ": given twice");
    c.targets.push_back(std::move(ts));
  }
  if (std::string why; !c.IsValid(&why)) throw InputError(where(src) + why);
  return c;
}

CalibrationConfig read_calibration_config(const fs::path& file) {
  return parse_calibration_config(io::read_toml_file(file), file);
}

}  // namespace beltlab::calibration
