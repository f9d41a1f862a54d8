#include "calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <set>
#include <sstream>

#include "batch/batch.hpp"
#include "core/error.hpp"
#include "core/stop_request.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/output_lock.hpp"
#include "sampling/latin_hypercube.hpp"
#include "surrogate.hpp"
#include "weighted_fit.hpp"

namespace beltlab::calibration {

namespace fs = std::filesystem;
using sampling::latin_hypercube;
using sampling::Point;

// ------------------------------------------------------------------ config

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
    if (!allowed.count(std::string(k.str()))) {
      std::string all;
      for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
      throw InputError(where(src) + "unknown key '" + (path.empty() ? "" : path + ".") +
                       std::string(k.str()) + "'; allowed: " + all);
    }
}

MaterialSpec read_material(const fs::path& file) {
  MaterialSpec m;
  m.given = true;
  m.file = file;
  const toml::table t = io::read_toml_file(file);
  check_keys(t, {"material", "measured"}, "", file);
  const auto* mt = t["material"].as_table();
  if (!mt) throw InputError(where(file) + "[material] table is required");
  check_keys(*mt,
             {"name", "density", "youngs_modulus", "poisson_ratio", "restitution", "diameters",
              "mass_fractions", "doc"},
             "material", file);
  m.name = need_string(*mt, "name", "material.name", file);
  m.density = need_real(*mt, "density", "material.density", file);
  m.youngs_modulus = need_real(*mt, "youngs_modulus", "material.youngs_modulus", file);
  m.poisson_ratio = opt_real(*mt, "poisson_ratio", "material.poisson_ratio", file).value_or(0.3);
  m.restitution = opt_real(*mt, "restitution", "material.restitution", file).value_or(0.5);
  m.diameters = real_list(*mt, "diameters", "material.diameters", file);
  m.mass_fractions = real_list(*mt, "mass_fractions", "material.mass_fractions", file);
  if (!(m.density > 0) || m.density > 1e5)
    throw InputError(where(file) + "material.density (kg/m3) must be in (0, 1e5]");
  if (!(m.youngs_modulus > 0))
    throw InputError(where(file) + "material.youngs_modulus (Pa) must be > 0");
  if (!(m.poisson_ratio >= 0 && m.poisson_ratio <= 0.5))
    throw InputError(where(file) + "material.poisson_ratio (-) must be in [0, 0.5]");
  if (!(m.restitution > 0 && m.restitution <= 1))
    throw InputError(where(file) + "material.restitution (-) must be in (0, 1]");
  if (m.diameters.size() != m.mass_fractions.size())
    throw InputError(where(file) +
                     "material.mass_fractions: " + std::to_string(m.mass_fractions.size()) +
                     " values for " + std::to_string(m.diameters.size()) + " diameters");
  for (double d : m.diameters)
    if (!(d > 0)) throw InputError(where(file) + "material.diameters (m) must be > 0");
  if (const auto* ms = t["measured"].as_table()) m.measured = *ms;
  return m;
}

}  // namespace

std::vector<int> CalibrationConfig::free_parameters() const {
  std::vector<int> f;
  for (size_t i = 0; i < parameters.size(); ++i)
    if (!parameters[i].fixed) f.push_back(static_cast<int>(i));
  return f;
}

int CalibrationConfig::automatic_initial_points() const {
  const int p = static_cast<int>(free_parameters().size());
  return basis_terms(Basis::Quadratic, p) + 2;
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
    check_keys(*pt, {"name", "bounds", "fixed", "applies_to", "doc"}, path, src);
    ParameterSpec p;
    p.name = need_string(*pt, "name", path + ".name", src);
    const std::string pp = "parameters." + p.name;
    for (const auto& q : c.parameters)
      if (q.name == p.name) throw InputError(where(src) + pp + ": given twice");
    const auto b = real_list(*pt, "bounds", pp + ".bounds", src);
    if (b.size() != 2) throw InputError(where(src) + pp + ".bounds must be [lower, upper]");
    p.lower = b[0];
    p.upper = b[1];
    if (!(p.lower >= 0) || !(p.upper <= 10))
      throw InputError(where(src) + pp + ".bounds = [" + std::to_string(p.lower) + ", " +
                       std::to_string(p.upper) +
                       "] must lie within [0, 10] (friction coefficients)");
    if (!(p.lower < p.upper))
      throw InputError(where(src) + pp + ".bounds = [" + std::to_string(p.lower) + ", " +
                       std::to_string(p.upper) + "]: lower bound must be below the upper bound" +
                       (p.lower > p.upper ? " (reversed?)" : ""));
    p.fixed = opt_real(*pt, "fixed", pp + ".fixed", src);
    if (p.fixed && (*p.fixed < p.lower || *p.fixed > p.upper))
      throw InputError(where(src) + pp + ".fixed = " + std::to_string(*p.fixed) +
                       " lies outside its bounds");
    if (const auto* n = pt->get("doc")) p.doc = n->value_or(std::string());
    const auto* ap = pt->get("applies_to") ? pt->get("applies_to")->as_array() : nullptr;
    if (!ap || ap->empty())
      throw InputError(where(src) + pp +
                       ".applies_to must list [material, material, key] triples, key one of "
                       "friction, rolling_friction");
    for (const auto& e : *ap) {
      const auto* a = e.as_array();
      if (!a || a->size() != 3 || !(*a)[0].is_string() || !(*a)[1].is_string() ||
          !(*a)[2].is_string())
        throw InputError(where(src) + pp + ".applies_to: each entry is [material, material, key]");
      PairBinding pb{*(*a)[0].value<std::string>(), *(*a)[1].value<std::string>(),
                     *(*a)[2].value<std::string>()};
      if (pb.key != "friction" && pb.key != "rolling_friction")
        throw InputError(where(src) + pp + ".applies_to: key '" + pb.key +
                         "' must be one of: friction, rolling_friction");
      p.applies_to.push_back(pb);
    }
    c.parameters.push_back(std::move(p));
  }
  if (c.parameters.size() > 6)
    throw InputError(where(src) + "at most 6 parameters (the surrogate is a quadratic)");

  const auto* targets = t["targets"].as_array();
  if (!targets || targets->empty())
    throw InputError(where(src) +
                     "[[targets]] (name, scene, result, value, uncertainty) is required");
  for (size_t i = 0; i < targets->size(); ++i) {
    const std::string path = "targets[" + std::to_string(i) + "]";
    const auto* tt = (*targets)[i].as_table();
    if (!tt) throw InputError(where(src) + path + " must be a table");
    check_keys(*tt, {"name", "scene", "result", "value", "uncertainty", "set", "doc"}, path, src);
    TargetSpec ts;
    ts.name = need_string(*tt, "name", path + ".name", src);
    const std::string tp = "targets." + ts.name;
    for (const auto& q : c.targets)
      if (q.name == ts.name) throw InputError(where(src) + tp + ": given twice");
    ts.scene = base / need_string(*tt, "scene", tp + ".scene", src);
    if (!fs::exists(ts.scene))
      throw InputError(where(src) + tp + ".scene: file '" + ts.scene.string() + "' not found");
    ts.result = need_string(*tt, "result", tp + ".result", src);
    ts.value = need_real(*tt, "value", tp + ".value", src);
    ts.uncertainty = need_real(*tt, "uncertainty", tp + ".uncertainty", src);
    if (!std::isfinite(ts.value)) throw InputError(where(src) + tp + ".value must be finite");
    if (!(ts.uncertainty > 0) || !std::isfinite(ts.uncertainty))
      throw InputError(where(src) + tp +
                       ".uncertainty (1 sigma, same unit as the result) must be > 0");
    if (const auto* s = tt->get("set")) {
      if (!s->is_array())
        throw InputError(where(src) + tp + ".set must be an array of \"key=value\"");
      for (const auto& e : *s->as_array()) {
        if (!e.is_string())
          throw InputError(where(src) + tp + ".set must be an array of \"key=value\"");
        ts.overrides.push_back(io::parse_override(*e.value<std::string>()));
      }
    }
    c.targets.push_back(std::move(ts));
  }
  const int p = static_cast<int>(c.free_parameters().size());
  if (p == 0) throw InputError(where(src) + "every parameter is fixed: nothing to calibrate");
  if (c.budget <= 0)
    throw InputError(where(src) + "calibration.budget = " + std::to_string(c.budget) +
                     ": the DEM run budget must be > 0");
  const int n0 = c.initial_points > 0 ? c.initial_points : c.automatic_initial_points();
  const int min_points = basis_terms(Basis::Linear, p) + 2;
  if (n0 < min_points)
    throw InputError(where(src) + "calibration.initial_points = " + std::to_string(n0) +
                     ": a surrogate in " + std::to_string(p) + " parameters needs at least " +
                     std::to_string(min_points) + " design points");
  const int need = n0 * c.runs_per_point() + c.runs_per_point();
  if (c.budget < need)
    throw InputError(where(src) + "calibration.budget = " + std::to_string(c.budget) +
                     " DEM runs cannot cover the initial design and one verification: (" +
                     std::to_string(n0) + " points + 1) x " + std::to_string(c.replicates) +
                     " replicates x " + std::to_string(c.targets.size()) +
                     " targets = " + std::to_string(need) +
                     " runs; raise the budget or lower "
                     "calibration.initial_points / calibration.replicates");
  return c;
}

CalibrationConfig read_calibration_config(const fs::path& file) {
  return parse_calibration_config(io::read_toml_file(file), file);
}

// ------------------------------------------------------------------ DEM simulator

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

toml::array to_array(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

}  // namespace

DemSimulator::DemSimulator(const CalibrationConfig& config, fs::path runs_dir, int threads,
                           bool quiet)
    : cfg_(config), runs_dir_(std::move(runs_dir)), threads_(threads), quiet_(quiet) {
  for (const auto& t : cfg_.targets) {
    toml::table tab = io::read_toml_file(t.scene);
    templates_.push_back(std::move(tab));
  }
  // Every binding must reach at least one pair of some target's scene, and every target's
  // scene must be valid with the parameters at their lower bounds.
  std::vector<double> lo;
  for (const auto& p : cfg_.parameters) lo.push_back(p.fixed ? *p.fixed : p.lower);
  for (const auto& p : cfg_.parameters)
    for (const auto& b : p.applies_to) {
      bool found = false;
      for (const auto& tab : templates_)
        if (const auto* pairs = tab["pairs"].as_array())
          for (const auto& e : *pairs) {
            const auto* pt = e.as_table();
            const auto* m = pt ? (*pt)["materials"].as_array() : nullptr;
            if (!m || m->size() != 2) continue;
            const auto a0 = (*m)[0].value_or(std::string()), a1 = (*m)[1].value_or(std::string());
            if ((a0 == b.a && a1 == b.b) || (a0 == b.b && a1 == b.a)) found = true;
          }
      if (!found)
        throw InputError(where(cfg_.source) + "parameters." + p.name +
                         ".applies_to: no target "
                         "scene has a [[pairs]] entry for materials '" +
                         b.a + "' and '" + b.b + "'");
    }
  for (size_t t = 0; t < cfg_.targets.size(); ++t) {
    try {
      scene_text(static_cast<int>(t), lo);
    } catch (const InputError& e) {
      throw InputError(where(cfg_.source) + "targets." + cfg_.targets[t].name + ": " + e.what());
    }
    const std::string scene = templates_[t]["scene"].value_or(std::string());
    (void)scene;
  }
  if (!runs_dir_.empty()) fs::create_directories(runs_dir_);
}

bool DemSimulator::affects(int target, int parameter) const {
  const auto* pairs = templates_[target]["pairs"].as_array();
  if (!pairs) return false;
  for (const auto& b : cfg_.parameters[parameter].applies_to)
    for (const auto& e : *pairs) {
      const auto* pt = e.as_table();
      const auto* m = pt ? (*pt)["materials"].as_array() : nullptr;
      if (!m || m->size() != 2) continue;
      const auto a0 = (*m)[0].value_or(std::string()), a1 = (*m)[1].value_or(std::string());
      if ((a0 == b.a && a1 == b.b) || (a0 == b.b && a1 == b.a)) return true;
    }
  return false;
}

toml::table DemSimulator::scene_table(int target, const std::vector<double>& params) const {
  toml::table t = templates_[target];
  const auto& ts = cfg_.targets[target];
  const std::string scene = t["scene"].value_or(std::string());
  const auto& m = cfg_.material;
  if (m.given) {
    auto* mats = t["materials"].as_table();
    auto* mt = mats ? (*mats)[m.name].as_table() : nullptr;
    if (!mt)
      throw InputError("scene '" + ts.scene.string() + "' has no [materials." + m.name +
                       "] (the material file's material.name)");
    mt->insert_or_assign("density", m.density);
    mt->insert_or_assign("youngs_modulus", m.youngs_modulus);
    mt->insert_or_assign("poisson_ratio", m.poisson_ratio);
    if (auto* pairs = t["pairs"].as_array())
      for (auto& e : *pairs) {
        auto* pt = e.as_table();
        const auto* mm = pt ? (*pt)["materials"].as_array() : nullptr;
        if (!mm || mm->size() != 2) continue;
        if ((*mm)[0].value_or(std::string()) == m.name ||
            (*mm)[1].value_or(std::string()) == m.name)
          pt->insert_or_assign("restitution", m.restitution);
      }
    if (!m.diameters.empty()) {
      const auto& schema = fullmodel::scene_schema(scene);
      if (schema.find(scene + ".diameters") && schema.find(scene + ".mass_fractions")) {
        auto* st = t[scene].as_table();
        if (!st) {
          t.insert(scene, toml::table{});
          st = t[scene].as_table();
        }
        st->insert_or_assign("diameters", to_array(m.diameters));
        st->insert_or_assign("mass_fractions", to_array(m.mass_fractions));
      }
    }
  }
  io::apply_overrides(t, ts.overrides);
  if (auto* pairs = t["pairs"].as_array())
    for (auto& e : *pairs) {
      auto* pt = e.as_table();
      const auto* mm = pt ? (*pt)["materials"].as_array() : nullptr;
      if (!mm || mm->size() != 2) continue;
      const auto a0 = (*mm)[0].value_or(std::string()), a1 = (*mm)[1].value_or(std::string());
      for (size_t i = 0; i < cfg_.parameters.size(); ++i)
        for (const auto& b : cfg_.parameters[i].applies_to)
          if ((a0 == b.a && a1 == b.b) || (a0 == b.b && a1 == b.a))
            pt->insert_or_assign(b.key, params[i]);
    }
  return t;
}

std::string DemSimulator::scene_text(int target, const std::vector<double>& params) const {
  auto scene =
      fullmodel::make_scene(scene_table(target, params), {}, cfg_.targets[target].scene.string());
  return scene->to_toml();
}

std::string DemSimulator::key(int target, const std::vector<double>& params,
                              unsigned long long seed) const {
  return cfg_.targets[target].name + ":" + fnv1a_hex(scene_text(target, params)) + ":" +
         std::to_string(seed);
}

void Simulator::run_all(const std::vector<RunRequest>& runs, const RunDone& done) {
  for (size_t i = 0; i < runs.size(); ++i) {
    RunResult r;
    std::exception_ptr error;
    try {
      r = run(runs[i].target, runs[i].params, runs[i].seed);
    } catch (const RunStopped&) {
      throw;  // a stop request is no failed run: nothing of it is stored
    } catch (...) {
      error = std::current_exception();
    }
    done(i, r, error);
  }
}

batch::Job DemSimulator::job(int target, const std::vector<double>& params,
                             unsigned long long seed) const {
  batch::Job j;
  j.scene = scene_table(target, params);
  j.source = cfg_.targets[target].scene.string();
  j.options.threads = threads_;
  j.options.seed = seed;
  j.options.quiet = quiet_;
  return j;
}

RunResult DemSimulator::run(int target, const std::vector<double>& params,
                            unsigned long long seed) {
  return accept(target, params, seed, batch::run_job(job(target, params, seed)));
}

void DemSimulator::run_all(const std::vector<RunRequest>& runs, const RunDone& done) {
  std::vector<batch::Job> jobs;
  for (const auto& r : runs) jobs.push_back(job(r.target, r.params, r.seed));
  batch::run_batch(jobs, [&](batch::Outcome&& o) {
    const RunRequest& r = runs[o.index];
    RunResult result;
    std::exception_ptr error = o.error;
    if (!error) {
      try {
        result = accept(r.target, r.params, r.seed, o.record);
      } catch (...) {
        error = std::current_exception();
      }
    }
    done(o.index, result, error);
  });
}

RunResult DemSimulator::accept(int target, const std::vector<double>& params,
                               unsigned long long seed, const io::RunRecord& rec) const {
  const auto& ts = cfg_.targets[target];
  RunResult r;
  if (!rec.results.contains(ts.result)) {
    std::string all;
    for (auto&& [k, v] : rec.results)
      if (v.is_number()) all += (all.empty() ? "" : ", ") + std::string(k.str());
    throw InputError("targets." + ts.name + ".result: scene '" + rec.scene + "' has no result '" +
                     ts.result + "'; its results: " + all);
  }
  r.value = rec.real(ts.result);
  std::string err_key = ts.result + "_std_error";
  const auto us = ts.result.rfind('_');
  if (us != std::string::npos)
    err_key = ts.result.substr(0, us) + "_std_error" + ts.result.substr(us);
  if (rec.results.contains(err_key)) r.std_error = rec.real(err_key);
  r.wall_time_s = rec.stats.wall_time_s;
  r.warnings = rec.warnings;
  if (!std::isfinite(r.value))
    throw InstabilityError("targets." + ts.name + ": the run gave a non-finite " + ts.result);
  if (!runs_dir_.empty()) {
    const std::string k = key(target, params, seed);
    std::string fname = "run_" + k + ".h5";
    std::replace(fname.begin(), fname.end(), ':', '_');
    io::write_hdf5(rec, {"beltlab calibrate " + cfg_.source.string(), io::utc_now_iso8601()},
                   runs_dir_ / fname);
  }
  return r;
}

// ------------------------------------------------------------------ the calibration loop

namespace {

struct Obs {
  int target;
  Point xn;
  double value;
  int group;
};

double dist(const Point& a, const Point& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

toml::array arr(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

}  // namespace

toml::table calibrate(const CalibrationConfig& cfg, Simulator& sim, RunStore& store,
                      const CalibrationOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  auto log = [&](const std::string& s) {
    if (options.log) options.log(s);
  };
  const std::vector<int> free = cfg.free_parameters();
  const int p = static_cast<int>(free.size());
  const int T = static_cast<int>(cfg.targets.size());
  const int R = cfg.replicates;
  auto phys = [&](const Point& xn) {
    std::vector<double> v(cfg.parameters.size());
    for (size_t i = 0; i < cfg.parameters.size(); ++i)
      v[i] = cfg.parameters[i].fixed ? *cfg.parameters[i].fixed : cfg.parameters[i].lower;
    for (int k = 0; k < p; ++k) {
      const auto& ps = cfg.parameters[free[k]];
      v[free[k]] = ps.lower + xn[k] * (ps.upper - ps.lower);
    }
    return v;
  };
  auto scale = [&](int k) {
    const auto& ps = cfg.parameters[free[k]];
    return ps.upper - ps.lower;
  };

  std::vector<Obs> obs;
  int used = 0, reused = 0, fresh = 0, group = 0, failed_runs = 0;
  double dem_wall = 0;
  // Runs every replicate of every target at each point, as many points as the budget allows,
  // as one batch (the simulator may spread it over MPI ranks); returns the mean per target of
  // each point run. Runs are stored and logged as they finish, in any order; everything else
  // (counts, observations, the store's order) follows the points in order, as when the runs are
  // made one after the other.
  auto run_points = [&](const std::vector<Point>& points, const std::string& phase,
                        int round) -> std::vector<std::vector<double>> {
    struct Planned {
      int target, point, group;
      unsigned long long seed;
      std::string key;
      long long sequence;
      bool fresh;  // run by this batch (else reused from the store)
    };
    std::vector<Planned> plan;
    std::vector<std::vector<double>> prms;
    std::vector<RunRequest> requests;
    std::vector<size_t> planned_of;  // request -> its entry in plan
    std::set<std::string> requested;
    for (const auto& xn : points) {
      if (used + cfg.runs_per_point() > cfg.budget) break;
      prms.push_back(phys(xn));
      const int pt = static_cast<int>(prms.size()) - 1, g = group++;
      for (int r = 0; r < R; ++r) {
        const unsigned long long seed = cfg.seed * 1000 + r;
        for (int t = 0; t < T; ++t) {
          std::string key = sim.key(t, prms[pt], seed);
          const bool fresh_run = !store.find(key) && requested.insert(key).second;
          if (fresh_run) {
            planned_of.push_back(plan.size());
            requests.push_back({t, prms[pt], seed});
          }
          plan.push_back({t, pt, g, seed, std::move(key), used++, fresh_run});
        }
      }
    }
    sim.run_all(requests, [&](size_t j, const RunResult& rr, std::exception_ptr error) {
      const Planned& pl = plan[planned_of[j]];
      const auto& prm = prms[pl.point];
      StoredRun s2;
      s2.target = cfg.targets[pl.target].name;
      s2.key = pl.key;
      s2.phase = phase;
      s2.seed = pl.seed;
      s2.round = round;
      s2.params = prm;
      s2.sequence = pl.sequence;
      std::ostringstream os;
      os << "DEM run " << pl.sequence + 1 << "/" << cfg.budget << " (" << phase
         << "): " << s2.target << " = ";
      try {
        if (error) std::rethrow_exception(error);
        s2.value = rr.value;
        s2.std_error = rr.std_error;
        s2.wall_time_s = rr.wall_time_s;
        os << rr.value;
      } catch (const InstabilityError& e) {
        // An unstable run is stored as failed (NaN, not rerun on restart) and left out of
        // the fits; it still counts against the budget.
        s2.value = NAN;
        s2.std_error = NAN;
        s2.phase = phase + " (failed)";
        os << "FAILED (" << e.what() << ")";
      }
      store.add(s2);
      os << " at";
      for (size_t i = 0; i < prm.size(); ++i) os << " " << cfg.parameters[i].name << "=" << prm[i];
      os << " (" << s2.wall_time_s << " s)";
      log(os.str());
    });
    std::vector<std::vector<double>> means(prms.size(), std::vector<double>(T, 0.0));
    for (const auto& pl : plan) {
      const StoredRun* s = store.find(pl.key);
      dem_wall += s->wall_time_s;
      ++(pl.fresh ? fresh : reused);
      auto& mean = means[pl.point];
      if (std::isnan(s->value)) {
        ++failed_runs;
        mean[pl.target] = NAN;
        continue;
      }
      obs.push_back({pl.target, points[pl.point], s->value, pl.group});
      mean[pl.target] += s->value / R;
    }
    return means;
  };

  std::mt19937_64 rng(cfg.seed);
  const int n0 = cfg.initial_points > 0 ? cfg.initial_points : cfg.automatic_initial_points();
  const int n_refine = cfg.refine_points > 0 ? cfg.refine_points : p + 1;
  const Point zeros(p, 0.0), ones(p, 1.0), mid(p, 0.5);
  run_points(latin_hypercube(n0, zeros, ones, rng), "design", 0);

  std::vector<Surrogate> models(T);
  for (int t = 0; t < T; ++t) {
    std::vector<bool> active(p);
    for (int k = 0; k < p; ++k) active[k] = sim.affects(t, free[k]);
    models[t].set_active(active);
  }
  std::vector<double> noise(T, 0.0);
  Point centre = mid;
  double h = INFINITY;  // locality radius of the surrogate fit (normalised units)
  std::string status = "budget_spent", status_message;
  toml::array rounds;
  struct Verified {
    Point xn;
    std::vector<double> mean;
    double chi2;
    bool met;
  };
  std::optional<Verified> best_v, last_v;
  std::vector<double> sigma(T);

  auto fit_models = [&](const Point& c, double radius) {
    for (int t = 0; t < T; ++t) {
      std::vector<std::vector<double>> X;
      std::vector<double> Y, W;
      std::vector<int> G;
      for (const auto& o : obs)
        if (o.target == t) {
          X.push_back(o.xn);
          Y.push_back(o.value);
          const double d = dist(o.xn, c);
          W.push_back(std::isfinite(radius)
                          ? std::max(1e-3, std::exp(-0.5 * d * d / (radius * radius)))
                          : 1.0);
          G.push_back(o.group);
        }
      const auto rep = models[t].fit(p, X, Y, W, G);
      if (!rep.ok)
        throw InputError("targets." + cfg.targets[t].name +
                         ": surrogate fit failed: " + rep.message);
      noise[t] = rep.noise_sd;
    }
  };
  auto make_problem = [&]() {
    WeightedProblem wp;
    for (int t = 0; t < T; ++t) {
      wp.models.push_back(&models[t]);
      wp.target.push_back(cfg.targets[t].value);
    }
    wp.sigma = sigma;
    wp.lower = zeros;
    wp.upper = ones;
    return wp;
  };
  // sigma_t: measurement and surrogate error at x, combined.
  auto set_sigma = [&](const Point& x) {
    for (int t = 0; t < T; ++t) {
      const double s = models[t].predict_sd(x);
      sigma[t] = std::sqrt(cfg.targets[t].uncertainty * cfg.targets[t].uncertainty + s * s);
    }
  };
  auto solve = [&](const Point& start) {
    std::vector<Point> starts{start, mid};
    // Also start from the three observed points closest to the targets.
    std::map<int, std::pair<Point, double>> chi;
    for (const auto& o : obs) {
      auto& e = chi[o.group];
      e.first = o.xn;
      const double d = (o.value - cfg.targets[o.target].value) / cfg.targets[o.target].uncertainty;
      e.second += d * d;
    }
    std::vector<std::pair<double, Point>> ranked;
    for (auto& [g, e] : chi) ranked.push_back({e.second, e.first});
    std::sort(ranked.begin(), ranked.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (size_t k = 0; k < std::min<size_t>(3, ranked.size()); ++k)
      starts.push_back(ranked[k].second);
    set_sigma(start);
    auto wp = make_problem();
    WeightedSolution sol = solve_weighted(wp, starts);
    set_sigma(sol.x);  // once more with the surrogate error at the optimum
    wp = make_problem();
    starts.insert(starts.begin(), sol.x);
    return solve_weighted(wp, starts);
  };

  WeightedSolution sol;
  for (int round = 1; round <= cfg.max_rounds; ++round) {
    fit_models(centre, h);
    sol = solve(centre);
    toml::table rt;
    rt.insert("round", round);
    rt.insert("surrogate_locality_radius", std::isfinite(h) ? h : -1.0);
    toml::table surr;
    for (int t = 0; t < T; ++t) surr.insert(cfg.targets[t].name, models[t].report().message);
    rt.insert("surrogates", surr);
    {
      const auto ph = phys(sol.x);
      toml::table ct;
      for (size_t i = 0; i < ph.size(); ++i) ct.insert(cfg.parameters[i].name, ph[i]);
      rt.insert("surrogate_optimum", ct);
      rt.insert("surrogate_cost", sol.cost);
    }
    // Not reachable: the optimum sits on a bound, a target stays more than 3 sigma off, and
    // no DEM run over the design came within 2 noise deviations of it.
    bool unreachable = false;
    for (int t = 0; t < T; ++t) {
      const double r = std::abs(sol.residuals[t]);
      bool any_bound = false;
      for (int k = 0; k < p; ++k) any_bound = any_bound || sol.at_bound[k];
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& o : obs)
        if (o.target == t) lo = std::min(lo, o.value), hi = std::max(hi, o.value);
      const double y = cfg.targets[t].value, m = 2 * noise[t] + cfg.targets[t].uncertainty;
      if (r > 3 && any_bound && (y > hi + m || y < lo - m)) {
        unreachable = true;
        std::ostringstream os;
        os << "target " << cfg.targets[t].name << " = " << y << " +- " << cfg.targets[t].uncertainty
           << " is not reachable within the parameter bounds: "
           << "the DEM runs over the whole design gave " << lo << " ... " << hi
           << ", and the surrogate's closest value (at a bound) is " << models[t].predict(sol.x)
           << "; widen the bounds or check the target";
        status_message += (status_message.empty() ? "" : "; ") + os.str();
      }
    }
    if (unreachable) {
      status = "not_reachable";
      rt.insert("outcome", "not reachable");
      rounds.push_back(rt);
      log(status_message);
      break;
    }
    const auto verified = run_points({sol.x}, "verify", round);
    const std::optional<std::vector<double>> mean =
        verified.empty() ? std::nullopt : std::optional(verified[0]);
    if (!mean) {
      rt.insert("outcome", "budget spent before verification");
      rounds.push_back(rt);
      break;
    }
    bool met = true;
    double chi2 = 0;
    toml::table vt;
    bool failed = false;
    for (int t = 0; t < T; ++t) failed = failed || std::isnan((*mean)[t]);
    if (failed) {
      rt.insert("outcome", "verification run failed (unstable DEM run); refining around it");
      rounds.push_back(rt);
      log("round " + std::to_string(round) + ": verification run failed");
    }
    for (int t = 0; t < T && !failed; ++t) {
      const double tol = std::sqrt(cfg.targets[t].uncertainty * cfg.targets[t].uncertainty +
                                   noise[t] * noise[t] / R);
      const double d = (*mean)[t] - cfg.targets[t].value;
      met = met && std::abs(d) <= tol;
      chi2 += d * d / (tol * tol);
      vt.insert(cfg.targets[t].name, (*mean)[t]);
    }
    if (!failed) {
      rt.insert("verified_dem_mean", vt);
      rt.insert("met", met);
      rounds.push_back(rt);
      {
        std::ostringstream os;
        os << "round " << round << ": verified, chi2 " << chi2 << (met ? " (targets met)" : "");
        log(os.str());
      }
      last_v = Verified{sol.x, *mean, chi2, met};
      if (!best_v || chi2 < best_v->chi2) best_v = last_v;
      if (met) {
        status = "converged";
        break;
      }
    }
    // Refine: more points in a shrinking box around the verified optimum, and a surrogate
    // weighted towards it.
    centre = sol.x;
    h = std::isfinite(h) ? std::max(0.08, 0.6 * h) : 0.35;
    Point lo(p), hi(p);
    for (int k = 0; k < p; ++k) {
      lo[k] = std::max(0.0, centre[k] - h);
      hi[k] = std::min(1.0, centre[k] + h);
    }
    const auto refine = latin_hypercube(n_refine, lo, hi, rng);
    if (run_points(refine, "refine", round).size() < refine.size()) break;
  }

  // ---------------- the report
  toml::table out;
  const auto wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const Point xr = best_v ? (status == "converged" ? last_v->xn : best_v->xn) : sol.x;
  // Final surrogates with every run, local around the reported point; covariance there.
  if (!obs.empty()) fit_models(xr, h);
  set_sigma(xr);
  WeightedProblem wp = make_problem();
  const WeightedSolution fin = analyse_weighted(wp, xr);
  const auto xp = phys(xr);

  // Trade-off: when a direction is unconstrained, sweep the first free parameter that moves
  // along it and solve the others on the surrogate.
  std::vector<bool> identifiable(cfg.parameters.size(), false);
  for (int k = 0; k < p; ++k) {
    bool ok = fin.covariance(k, k) >= 0 && std::sqrt(fin.covariance(k, k)) < 0.25;
    for (int c = 0; c < fin.null_space.cols(); ++c) ok = ok && std::abs(fin.null_space(k, c)) < 0.1;
    identifiable[free[k]] = ok;
  }
  toml::table trade;
  std::vector<double> range_lo(cfg.parameters.size(), INFINITY),
      range_hi(cfg.parameters.size(), -INFINITY);
  bool have_trade = false;
  if (!fin.full_rank && p >= 2) {
    int sweep = -1;
    for (int k = 0; k < p && sweep < 0; ++k)
      if (!identifiable[free[k]]) sweep = k;
    if (sweep >= 0) {
      have_trade = true;
      // The curve spans the box: global surrogates (every run, equal weights), and the
      // surrogate error evaluated at each point of the curve.
      fit_models(xr, INFINITY);
      toml::array pts;
      Point x = xr;
      const int K = 21;
      std::vector<std::pair<double, WeightedSolution>> found;
      for (int dir : {-1, 1}) {
        x = xr;
        for (int j = 0; j < K; ++j) {
          const double v = dir < 0 ? xr[sweep] * (1.0 - double(j) / (K - 1))
                                   : xr[sweep] + (1.0 - xr[sweep]) * double(j) / (K - 1);
          if (dir > 0 && j == 0) continue;
          x[sweep] = v;
          Point m = mid;
          m[sweep] = v;
          WeightedSolution s;
          for (int pass = 0; pass < 2; ++pass) {
            set_sigma(pass == 0 ? x : s.x);
            WeightedProblem wq = make_problem();
            wq.held.assign(p, false);
            wq.held[sweep] = true;
            s = solve_weighted(wq, {x, m});
          }
          x = s.x;
          found.push_back({v, s});
        }
      }
      std::sort(found.begin(), found.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [v, s] : found) {
        bool within = true;
        for (double r : s.residuals) within = within && std::abs(r) <= 1.0;
        const auto ph = phys(s.x);
        toml::table pt;
        for (size_t i = 0; i < ph.size(); ++i) pt.insert(cfg.parameters[i].name, ph[i]);
        toml::table pred;
        toml::table pred_sd;
        for (int t = 0; t < T; ++t) {
          pred.insert(cfg.targets[t].name, models[t].predict(s.x));
          pred_sd.insert(cfg.targets[t].name, models[t].predict_sd(s.x));
        }
        pt.insert("surrogate", pred);
        pt.insert("surrogate_std_error", pred_sd);
        pt.insert("within_uncertainty", within);
        pts.push_back(pt);
        if (within)
          for (size_t i = 0; i < ph.size(); ++i)
            range_lo[i] = std::min(range_lo[i], ph[i]), range_hi[i] = std::max(range_hi[i], ph[i]);
      }
      trade.insert("parameter", cfg.parameters[free[sweep]].name);
      trade.insert(
          "note",
          "the targets do not pin every parameter: along this curve (the other free "
          "parameters solved on the surrogate for each value of '" +
              cfg.parameters[free[sweep]].name +
              "') the surrogate meets the targets equally well; points with "
              "within_uncertainty = true meet every target within its combined uncertainty. "
              "Fix one parameter (a direct measurement) or add a target (a second repose "
              "test) to pin a single set.");
      trade.insert("points", pts);
    }
  }

  toml::table ident;
  for (size_t i = 0; i < cfg.parameters.size(); ++i) {
    const auto& ps = cfg.parameters[i];
    toml::table pt;
    pt.insert("value", xp[i]);
    pt.insert("bounds", arr({ps.lower, ps.upper}));
    pt.insert("fixed", static_cast<bool>(ps.fixed));
    const auto it = std::find(free.begin(), free.end(), static_cast<int>(i));
    if (it != free.end()) {
      const int k = static_cast<int>(it - free.begin());
      const double sd = std::sqrt(std::max(0.0, fin.covariance(k, k))) * scale(k);
      if (identifiable[i]) {
        pt.insert("std_error", sd);
      } else {
        if (fin.full_rank) pt.insert("std_error", sd);
        if (have_trade && std::isfinite(range_lo[i]))
          pt.insert("trade_off_range", arr({range_lo[i], range_hi[i]}));
        pt.insert("note", fin.full_rank
                              ? "weakly determined: its standard error exceeds a quarter of "
                                "its bounds"
                              : "not determined by the targets: the value is one point of the "
                                "trade-off curve (see trade_off), not a unique answer");
      }
      pt.insert("at_bound", static_cast<bool>(fin.at_bound[k]));
      // The covariance is that of the weighted fit at the reported point. Where a target is
      // not met there, the point is not a solution and the spread around it says nothing of
      // where the solution is: on the Hettler set-up's synthetic truth (docs/calibration.md) a
      // point 3.6-11 standard errors from the truth was reported so.
      if (status != "converged")
        pt.insert("caveat",
                  "not every target is met at this point: the standard error is the weighted "
                  "fit's spread around it, not a confidence interval for the solution");
    }
    pt.insert("identifiable", static_cast<bool>(identifiable[i]));
    out.insert(ps.name, pt);
    ident.insert(ps.name, static_cast<bool>(identifiable[i]));
  }
  {
    toml::table cov;
    toml::array names, m;
    for (int k = 0; k < p; ++k) names.push_back(cfg.parameters[free[k]].name);
    for (int a = 0; a < p; ++a) {
      toml::array row;
      for (int b = 0; b < p; ++b) row.push_back(fin.covariance(a, b) * scale(a) * scale(b));
      m.push_back(row);
    }
    cov.insert("parameters", names);
    cov.insert("matrix", m);
    cov.insert("full_rank", fin.full_rank);
    cov.insert("rank", fin.rank);
    toml::array sv;
    for (int k = 0; k < fin.singular_values.size(); ++k) sv.push_back(fin.singular_values[k]);
    cov.insert("jacobian_singular_values", sv);
    toml::array ns;
    for (int c = 0; c < fin.null_space.cols(); ++c) {
      toml::array col;
      for (int k = 0; k < p; ++k) col.push_back(fin.null_space(k, c));
      ns.push_back(col);
    }
    cov.insert("null_space", ns);
    cov.insert("message", fin.covariance_message);
    cov.insert("note",
               "covariance of the free parameters (physical units) of the weighted "
               "least-squares problem on the surrogates, sigma_t^2 = measurement "
               "uncertainty^2 + surrogate prediction variance, from ceres::Covariance");
    out.insert("covariance", cov);
  }
  toml::table achieved, targets;
  for (int t = 0; t < T; ++t) {
    const auto& ts = cfg.targets[t];
    toml::table at;
    const Verified* v = nullptr;
    if (status == "converged" && last_v)
      v = &*last_v;
    else if (best_v)
      v = &*best_v;
    if (v) {
      at.insert("dem_mean", v->mean[t]);
      at.insert("dem_std_error", noise[t] / std::sqrt(double(R)));
      at.insert("deviation", v->mean[t] - ts.value);
      const double tol = std::sqrt(ts.uncertainty * ts.uncertainty + noise[t] * noise[t] / R);
      at.insert("met", std::abs(v->mean[t] - ts.value) <= tol);
      at.insert("tolerance", tol);
    }
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& o : obs)
      if (o.target == t) lo = std::min(lo, o.value), hi = std::max(hi, o.value);
    if (std::isfinite(lo)) {
      at.insert("dem_range", arr({lo, hi}));
      if (ts.value < lo - ts.uncertainty || ts.value > hi + ts.uncertainty) {
        std::ostringstream os;
        os << "target " << ts.name << " = " << ts.value << " lies outside every DEM run of this "
           << "calibration (" << lo << " ... " << hi << "): probably not reachable within the "
           << "parameter bounds with this test set-up";
        at.insert("note", os.str());
        if (status != "converged")
          status_message += (status_message.empty() ? "" : "; ") + os.str();
      }
    }
    at.insert("replicates", R);
    at.insert("surrogate", models[t].predict(xr));
    at.insert("surrogate_std_error", models[t].predict_sd(xr));
    at.insert("dem_noise_sd", noise[t]);
    achieved.insert(ts.name, at);
    toml::table tt;
    tt.insert("value", ts.value);
    tt.insert("uncertainty", ts.uncertainty);
    tt.insert("result", ts.result);
    tt.insert("scene", ts.scene.string());
    targets.insert(ts.name, tt);
  }
  out.insert("achieved", achieved);
  out.insert("targets", targets);
  out.insert("identifiable", ident);
  out.insert("status", status);
  if (status == "converged")
    status_message = "every target met within its uncertainty (DEM verification)";
  else if (status == "budget_spent")
    status_message =
        "the DEM run budget was spent before every target was met; the best "
        "verified point is reported" +
        (status_message.empty() ? std::string() : "; " + status_message);
  out.insert("status_message", status_message);
  if (have_trade) out.insert("trade_off", trade);
  out.insert("dem_runs", used);
  out.insert("dem_runs_new", fresh);
  out.insert("dem_runs_reused", reused);
  out.insert("dem_runs_failed", failed_runs);
  out.insert("budget", cfg.budget);
  out.insert("wall_time_s", wall);
  out.insert("dem_wall_time_s", dem_wall);
  out.insert("rounds", rounds);
  // Surrogates, for the plot script: coefficients over the free parameters normalised to [0, 1].
  toml::table st;
  for (int t = 0; t < T; ++t) {
    toml::table s;
    s.insert("basis", basis_name(models[t].basis()));
    s.insert("coefficients", arr(models[t].coefficients()));
    toml::array act;
    for (int k = 0; k < p; ++k) act.push_back(models[t].active().empty() || models[t].active()[k]);
    s.insert("active", act);
    s.insert("noise_sd", noise[t]);
    s.insert("fit", models[t].report().message);
    st.insert(cfg.targets[t].name, s);
  }
  toml::table sdoc;
  toml::array fnames, flo, fhi;
  for (int k = 0; k < p; ++k) {
    fnames.push_back(cfg.parameters[free[k]].name);
    flo.push_back(cfg.parameters[free[k]].lower);
    fhi.push_back(cfg.parameters[free[k]].upper);
  }
  sdoc.insert("parameters", fnames);
  sdoc.insert("lower", flo);
  sdoc.insert("upper", fhi);
  sdoc.insert("terms",
              "x = (value - lower) / (upper - lower); terms 1, x_i, x_i^2 (unless "
              "linear), x_i x_j for i < j (quadratic), over the target's active "
              "parameters only");
  sdoc.insert("targets", st);
  out.insert("surrogates", sdoc);
  // Every DEM run used, for plots.
  toml::array runs;
  for (const auto& o : obs) {
    toml::table r;
    r.insert("target", cfg.targets[o.target].name);
    const auto ph = phys(o.xn);
    for (size_t i = 0; i < ph.size(); ++i) r.insert(cfg.parameters[i].name, ph[i]);
    r.insert("value", o.value);
    runs.push_back(r);
  }
  out.insert("runs", runs);
  return out;
}

// ------------------------------------------------------------------ the command

int run_calibrate_command(const CalibrateCommand& cmd) {
  CalibrationConfig cfg = read_calibration_config(cmd.config);
  if (cmd.threads > 0) cfg.threads = cmd.threads;
  if (cmd.seed) cfg.seed = *cmd.seed;
  if (cmd.budget) {
    toml::table t = cfg.raw;
    t["calibration"].as_table()->insert_or_assign("budget", static_cast<long long>(*cmd.budget));
    CalibrationConfig c2 = parse_calibration_config(t, cmd.config);
    c2.threads = cfg.threads;
    c2.seed = cfg.seed;
    cfg = std::move(c2);
  }
  if (cmd.json.empty()) throw InputError("--json: the report file is required");
  io::check_output_path(cmd.json, cmd.overwrite, "--json");
  fs::path runs = cmd.runs;
  if (runs.empty()) runs = cmd.json.parent_path() / (cmd.json.stem().string() + "_runs.h5");
  fs::path runs_dir = runs.parent_path() / (runs.stem().string());
  // Every output checked before the first DEM run (the runs file is reused: it may exist), and
  // one calibration per report and runs file at a time: two would rewrite each other's runs.
  io::check_output_path(runs, true, "--runs");
  io::check_output_folder(runs_dir, "--runs (its folder of run files)");
  const io::OutputLock json_lock(cmd.json, "--json"), runs_lock(runs, "--runs");
  if (fs::exists(runs) && !cmd.fresh && !cmd.quiet)
    std::cerr << "beltlab calibrate: resuming from the runs stored in " << runs.string() << "\n";
  std::vector<std::string> names;
  for (const auto& p : cfg.parameters) names.push_back(p.name);
  RunStore store(runs, names, cmd.fresh);
  DemSimulator sim(cfg, runs_dir, cfg.threads, true);
  CalibrationOptions opt;
  opt.quiet = cmd.quiet;
  if (!cmd.quiet) opt.log = [](const std::string& s) { std::cerr << "  " << s << "\n"; };
  toml::table rep;
  try {
    rep = calibrate(cfg, sim, store, opt);
  } catch (const RunStopped&) {
    throw RunStopped("calibration stopped by " + std::string(stop_signal_name()) + ": the " +
                         std::to_string(store.runs().size()) + " DEM runs done are stored in " +
                         runs.string() +
                         " (the runs under way are not); the same command continues from them",
                     true);
  }
  toml::table inputs;
  inputs.insert("config_file", cmd.config.string());
  inputs.insert("config", cfg.raw);
  if (cfg.material.given) {
    inputs.insert("material_file", cfg.material.file.string());
    inputs.insert("material", io::read_toml_file(cfg.material.file));
  }
  inputs.insert("seed", static_cast<long long>(cfg.seed));
  inputs.insert("threads", cfg.threads);
  inputs.insert("runs_file", runs.string());
  inputs.insert("command_line", cmd.command_line);
  rep.insert("inputs", inputs);
  rep.insert("created_utc", io::utc_now_iso8601());
  io::write_text_atomically(cmd.json, io::to_json(rep));
  if (!cmd.quiet) {
    std::printf("calibration %s: %s\n", rep["status"].value_or(std::string()).c_str(),
                rep["status_message"].value_or(std::string()).c_str());
    for (const auto& p : cfg.parameters) {
      const auto* t = rep[p.name].as_table();
      std::printf("  %s = %.4g", p.name.c_str(), (*t)["value"].value_or(0.0));
      if (auto se = (*t)["std_error"].value<double>())
        std::printf(" +- %.2g%s", *se,
                    (*t)["caveat"] ? " (targets not met: not a confidence "
                                     "interval)"
                                   : "");
      if (const auto* r = (*t)["trade_off_range"].as_array())
        std::printf("  (not identifiable; trade-off range %.3g ... %.3g)", (*r)[0].value_or(0.0),
                    (*r)[1].value_or(0.0));
      if (p.fixed) std::printf("  (fixed)");
      std::printf("\n");
    }
    for (const auto& t : cfg.targets) {
      const auto* a = rep["achieved"][t.name].as_table();
      std::printf("  %s: target %.3g +- %.2g, DEM %.3g (%s)\n", t.name.c_str(), t.value,
                  t.uncertainty, (*a)["dem_mean"].value_or(NAN),
                  (*a)["met"].value_or(false) ? "met" : "not met");
    }
    std::printf("  DEM runs %lld (%lld new, %lld reused), wall time %.1f s; report %s\n",
                rep["dem_runs"].value_or(0LL), rep["dem_runs_new"].value_or(0LL),
                rep["dem_runs_reused"].value_or(0LL), rep["wall_time_s"].value_or(0.0),
                cmd.json.string().c_str());
  }
  return rep["status"].value_or(std::string()) == "converged" ? 0 : 5;
}

}  // namespace beltlab::calibration
