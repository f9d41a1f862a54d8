#include "training_plan.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <sstream>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "core/number_text.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/scene_schema.hpp"
#include "fullmodel/io/toml_paths.hpp"
#include "sampling/latin_hypercube.hpp"
#include "sampling/sobol.hpp"

namespace beltlab::rom {

namespace fs = std::filesystem;

namespace {

/// FNV-1a, 64 bit, as hex: identifies a plan's content (not a cryptographic hash).
std::string fnv1a_hex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream os;
  os << std::hex << h;
  return os.str();
}

/// Sets a TOML node at a dotted path of a table, creating tables on the way.
void set_node(toml::table& table, const std::string& path, const toml::node& value) {
  const auto segments = io::split_path(path);
  io::parent_table(table, segments, "fidelity key '" + path + "'")
      .insert_or_assign(segments.back(), value);
}

std::vector<std::vector<double>> rows(const Eigen::MatrixXd& m) {
  std::vector<std::vector<double>> out(static_cast<size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out[i].push_back(m(i, j));
  return out;
}

}  // namespace

bool TrainingPlan::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& m) {
    if (why) *why = source.string() + ": " + m;
    return false;
  };
  if (name.empty()) return fail("plan: a name is required");
  if (variables.empty()) return fail("[variables]: at least one design variable is required");
  if (runs < 0 || heldout_runs < 0)
    return fail("runs = " + std::to_string(runs) +
                ", heldout_runs = " + std::to_string(heldout_runs) + ": allowed >= 0");
  // A plan of held-out runs only (a reference at a finer fidelity, say) is allowed; a plan
  // without any run, or with one training run (no model fits one run), is not.
  if (runs + heldout_runs == 0)
    return fail(
        "runs = 0 and heldout_runs = 0: a plan without runs (allowed: runs >= 2, or "
        "runs = 0 with heldout_runs >= 1)");
  if (runs == 1) return fail("runs = 1: allowed 0 (held-out runs only) or at least 2");
  if (threads < 1) return fail("threads = " + std::to_string(threads) + ": allowed >= 1");
  for (size_t i = 0; i < variables.size(); ++i) {
    const PlanVariable& v = variables[i];
    const std::string where = "variables.\"" + v.key + "\"";
    for (size_t j = 0; j < i; ++j)
      if (variables[j].key == v.key) return fail(where + ": given twice");
    if (!(v.min < v.max))
      return fail(where + ": min = " + number_text(v.min) +
                  " is not below max = " + number_text(v.max) + " (a reversed or empty range)");
    if (v.log_scale && !(v.min > 0))
      return fail(where + ": log = true needs min > 0 (it is " + number_text(v.min) + ")");
    if (v.why.empty())
      return fail(where + ".why: say why the range covers practice (the range's source)");
    // Both corners of the range must be valid designs of the base.
    for (double x : {v.min, v.max}) {
      conveyor::ConveyorDesign d = base;
      conveyor::set_design_value(d, v.key, x);
      if (std::string w; !d.IsValid(&w))
        return fail(where + ": the base design with " + v.key + " = " + number_text(x) +
                    " is not a valid conveyor: " + w);
    }
  }
  return true;
}

std::string TrainingPlan::fingerprint() const {
  std::ostringstream os;
  os << text << "\n--template--\n" << toml::toml_formatter{scene};
  return fnv1a_hex(os.str());
}

double TrainingPlan::to_unit(size_t i, double value) const {
  const PlanVariable& v = variables[i];
  if (v.log_scale) return (std::log(value) - std::log(v.min)) / (std::log(v.max) - std::log(v.min));
  return (value - v.min) / (v.max - v.min);
}

double TrainingPlan::from_unit(size_t i, double u) const {
  const PlanVariable& v = variables[i];
  if (v.log_scale) return std::exp(std::log(v.min) + u * (std::log(v.max) - std::log(v.min)));
  return v.min + u * (v.max - v.min);
}

namespace {

std::vector<std::vector<double>> design_points(const TrainingPlan& plan, int n,
                                               unsigned long long seed) {
  const int dim = static_cast<int>(plan.variables.size());
  std::vector<std::vector<double>> unit;
  if (plan.sampling == Sampling::kSobol) {
    sampling::SobolOptions o;
    o.seed = seed;
    unit = rows(sampling::sobol_points(n, dim, o));
  } else {
    std::mt19937_64 rng(seed);
    unit = sampling::latin_hypercube(n, std::vector<double>(dim, 0.0),
                                     std::vector<double>(dim, 1.0), rng);
  }
  for (auto& p : unit)
    for (size_t i = 0; i < p.size(); ++i) p[i] = plan.from_unit(i, p[i]);
  return unit;
}

}  // namespace

std::vector<std::vector<double>> TrainingPlan::training_points() const {
  return design_points(*this, runs, seed);
}

std::vector<std::vector<double>> TrainingPlan::heldout_points() const {
  // Another seed: a set independent of the training set (and of its scramble).
  return heldout_runs > 0 ? design_points(*this, heldout_runs, seed ^ 0x9e3779b97f4a7c15ull)
                          : std::vector<std::vector<double>>{};
}

namespace {

/// The plan of table t (read from `file`); its template is template_file where given, else the
/// plan's own template key (relative to the plan's folder).
TrainingPlan parse_training_plan(toml::table t, const fs::path& file,
                                 const std::optional<fs::path>& template_file) {
  TrainingPlan p;
  p.source = file;
  {
    std::ostringstream os;
    os << toml::toml_formatter{t};
    p.text = os.str();
  }
  const std::string where = file.string() + ": ";
  static const char* const kKeys[] = {"plan", "title",   "template", "sampling",  "seed",
                                      "runs", "threads", "fidelity", "variables", "heldout_runs"};
  for (auto&& [k, v] : t) {
    bool known = false;
    for (const char* key : kKeys) known = known || k.str() == key;
    if (!known) {
      throw InputError(where + "unknown key '" + std::string(k.str()) +
                       "'; the plan's keys: " + known_names(kKeys));
    }
  }
  const auto string_of = [&](const char* key, bool required) -> std::string {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) throw InputError(where + key + " is required (a string)");
      return "";
    }
    if (!n->is_string()) throw InputError(where + key + " must be a string");
    return n->as_string()->get();
  };
  const auto integer_of = [&](const char* key, long long dflt, long long lo, long long hi) {
    const toml::node* n = t.get(key);
    if (!n) return dflt;
    if (!n->is_integer())
      throw InputError(where + key + " must be an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
    const long long v = n->as_integer()->get();
    if (v < lo || v > hi)
      throw InputError(where + key + " = " + std::to_string(v) + ": allowed [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  };
  p.name = string_of("plan", true);
  p.title = string_of("title", false);
  const std::string templ = string_of("template", true);
  p.template_file = template_file                   ? *template_file
                    : fs::path(templ).is_absolute() ? fs::path(templ)
                                                    : file.parent_path() / templ;
  const std::string sampling = t.get("sampling") ? string_of("sampling", false) : "sobol";
  if (sampling == "sobol")
    p.sampling = Sampling::kSobol;
  else if (sampling == "lhs")
    p.sampling = Sampling::kLatinHypercube;
  else
    throw InputError(where + "sampling = \"" + sampling + "\": allowed \"sobol\" or \"lhs\"");
  p.seed = static_cast<unsigned long long>(integer_of("seed", 1, 0, (1ll << 62)));
  p.runs = static_cast<int>(integer_of("runs", 0, 0, 100000));
  p.heldout_runs = static_cast<int>(integer_of("heldout_runs", 0, 0, 100000));
  p.threads = static_cast<int>(integer_of("threads", 1, 1, 1024));

  // The template and its fidelity.
  if (!fs::is_regular_file(p.template_file))
    throw InputError(where + "template = \"" + templ + "\": no such file (" +
                     p.template_file.string() + ")");
  p.scene = io::read_scene_file(p.template_file);
  if (p.scene["scene"].value_or(std::string()) != "trough")
    throw InputError(where + "template = \"" + templ + "\" is a scene '" +
                     p.scene["scene"].value_or(std::string()) + "'; allowed: a trough scene");
  if (const toml::node* f = t.get("fidelity")) {
    if (!f->is_table()) throw InputError(where + "[fidelity] must be a table of scene keys");
    for (auto&& [k, v] : *f->as_table()) {
      const std::string key(k.str());
      if (v.is_table())
        throw InputError(where + "fidelity.\"" + key + "\": give a dotted scene key and a value");
      for (const auto& dk : conveyor::design_keys())
        if (dk.spec.path == key)
          throw InputError(where + "fidelity.\"" + key +
                           "\" is a design key: set it in the template (the base design) or "
                           "make it a [variables] entry");
      set_node(p.scene, key, v);
    }
  }
  // The template with its fidelity must be a valid trough scene; its design is the base.
  std::shared_ptr<const io::SceneConfig> cfg;
  try {
    cfg = fullmodel::make_scene(p.scene, {}, p.template_file.string());
  } catch (const InputError& e) {
    throw InputError(where + "the template with [fidelity]: " + e.what());
  }
  p.base = conveyor::read_design(*cfg);

  const toml::node* vars = t.get("variables");
  if (!vars || !vars->is_table())
    throw InputError(where + "[variables] is required: the design keys the plan varies");
  for (auto&& [k, v] : *vars->as_table()) {
    PlanVariable var;
    var.key = std::string(k.str());
    const std::string vw = where + "variables.\"" + var.key + "\"";
    const conveyor::DesignKey* dk = nullptr;
    try {
      dk = &conveyor::design_key(var.key);
    } catch (const InputError& e) {
      throw InputError(vw + ": " + e.what());
    }
    if (!(dk->scenes & conveyor::kTroughScene))
      throw InputError(vw + ": a design-only key, not an input of the trough scene");
    var.unit = dk->spec.unit;
    if (!v.is_table()) throw InputError(vw + " must be a table {min, max, why}");
    const toml::table& vt = *v.as_table();
    for (auto&& [vk, vv] : vt)
      if (vk.str() != "min" && vk.str() != "max" && vk.str() != "why" && vk.str() != "log")
        throw InputError(vw + ": unknown key '" + std::string(vk.str()) +
                         "'; allowed min, max, why, log");
    const auto number = [&](const char* key) {
      const toml::node* n = vt.get(key);
      if (!n || !n->is_number())
        throw InputError(vw + "." + key + " is required (a number, " + var.unit + ")");
      return n->value<double>().value();
    };
    var.min = number("min");
    var.max = number("max");
    var.why = vt["why"].value_or(std::string());
    var.log_scale = vt["log"].value_or(false);
    p.variables.push_back(var);
  }
  if (std::string why; !p.IsValid(&why)) throw InputError(why);
  return p;
}

}  // namespace

TrainingPlan read_training_plan(const fs::path& file) {
  return parse_training_plan(io::read_toml_file(file), file, std::nullopt);
}

TrainingPlan read_training_plan_text(const std::string& text, const std::string& what,
                                     const fs::path& template_file) {
  toml::table t;
  try {
    t = toml::parse(text, what);
  } catch (const toml::parse_error& e) {
    throw InputError(what + ": the plan does not parse: " + std::string(e.description()));
  }
  return parse_training_plan(std::move(t), what, template_file);
}

}  // namespace beltlab::rom
