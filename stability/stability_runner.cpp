// Running a stability case and judging its outcome (stability.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/output_guard.hpp"
#include "stability.hpp"

namespace beltlab::stability {

namespace {

bool starts_with(const std::string& s, const std::string& p) {
  return s.rfind(p, 0) == 0;
}

// A result by dotted path; numeric segments index arrays. NaN if absent or not a number.
double result_at(const toml::table& results, const std::string& path, bool& found) {
  const toml::node* n = &results;
  std::stringstream ss(path);
  std::string seg;
  found = false;
  while (std::getline(ss, seg, '.')) {
    if (const auto* t = n->as_table()) {
      n = t->get(seg);
    } else if (const auto* a = n->as_array()) {
      const bool digits = !seg.empty() && std::all_of(seg.begin(), seg.end(), ::isdigit);
      n = digits ? a->get(std::stoul(seg)) : nullptr;
    } else {
      n = nullptr;
    }
    if (!n) return NAN;
  }
  if (const auto* f = n->as_floating_point()) return found = true, f->get();
  if (const auto* i = n->as_integer()) return found = true, static_cast<double>(i->get());
  if (const auto* b = n->as_boolean()) return found = true, b->get() ? 1.0 : 0.0;
  return NAN;
}

// "series:NAME.COLUMN:last|max|min"
double series_value(const io::RunRecord& r, const std::string& q, bool& found) {
  found = false;
  const std::string body = q.substr(7);
  const auto dot = body.find('.'), colon = body.rfind(':');
  if (dot == std::string::npos || colon == std::string::npos || colon < dot) return NAN;
  const std::string name = body.substr(0, dot), column = body.substr(dot + 1, colon - dot - 1),
                    how = body.substr(colon + 1);
  for (const auto& ts : r.series) {
    if (ts.name() != name) continue;
    const auto& cols = ts.columns();
    if (std::find(cols.begin(), cols.end(), column) == cols.end() || ts.rows() == 0) return NAN;
    const auto v = ts.column(column);
    found = true;
    if (how == "last") return v.back();
    if (how == "max") return *std::max_element(v.begin(), v.end());
    if (how == "min") return *std::min_element(v.begin(), v.end());
    found = false;
  }
  return NAN;
}

// The files a stop's message names after "saved to ".
std::vector<std::string> saved_files(const std::string& message) {
  std::vector<std::string> out;
  const std::string key = "saved to ";
  for (size_t at = message.find(key); at != std::string::npos; at = message.find(key, at + 1)) {
    const size_t from = at + key.size();
    size_t to = message.find_first_of("; \n", from);
    if (to == std::string::npos) to = message.size();
    out.push_back(message.substr(from, to - from));
  }
  return out;
}

std::string format(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

std::string diagnosis_of(const std::string& m) {
  // Both Newton iterations' messages (NewtonSolver::failure_diagnosis) start so.
  if (starts_with(m, "Newton solve")) return "Newton failure";
  if (starts_with(m, "coupling: non-finite")) return "non-finite state";
  for (const auto& d : diagnosis_names())
    if (starts_with(m, d)) return d;
  return "";
}

const Case& find_case(const std::string& name) {
  for (const auto& c : cases())
    if (c.name == name) return c;
  throw InputError("--case " + name +
                   ": unknown stability case; known: " + known_names(cases(), &Case::name));
}

CaseResult run_case(const Case& c, const SuiteOptions& o) {
  CaseResult res;
  res.name = c.name;
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(o.state_dir);
  const auto file = o.scenes_dir / c.scene_file;
  toml::table table = io::read_scene_file(file);
  const std::string scene = io::scene_name_of(table, file.string());
  std::vector<io::Override> ov;
  for (const auto& s : c.overrides) ov.push_back(io::parse_override(s));
  // Each case saves its state under its own name, fresh.
  for (const auto& state : fullmodel::failure_state_files(scene, o.state_dir / c.name)) {
    std::filesystem::remove(state.path);
    ov.push_back(state.as_override());
  }
  fullmodel::RunOptions ro;
  ro.threads = o.threads;
  ro.quiet = true;
  io::RunRecord rec;
  bool ran = false;
  try {
    rec = fullmodel::run_scene(fullmodel::make_scene(std::move(table), ov, file.string()), ro);
    ran = true;
  } catch (const InputError& e) {
    res.message = e.what();
    res.diagnosis = "input error";
  } catch (const InstabilityError& e) {
    res.message = e.what();
    res.diagnosis = diagnosis_of(res.message);
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.outcome = ran ? "runs" : "stops";

  if (!ran) {
    if (!c.expect_stop) res.failures.push_back("expected to run, stopped: " + res.message);
    if (c.expect_stop && res.diagnosis != c.diagnosis)
      res.failures.push_back("expected the diagnosis '" + c.diagnosis + "', got '" + res.diagnosis +
                             "': " + res.message);
    // Every instability stop names the state it saved; each named file must exist.
    if (res.diagnosis != "input error" && res.diagnosis != "non-finite output") {
      const auto files = saved_files(res.message);
      if (files.empty()) res.failures.push_back("the stop names no saved state: " + res.message);
      for (const auto& f : files) {
        if (!std::filesystem::exists(f) || std::filesystem::file_size(f) == 0)
          res.failures.push_back("saved state '" + f + "' is missing or empty");
        res.saved_state += (res.saved_state.empty() ? "" : " ") + f;
      }
    }
    res.passed = res.failures.empty();
    return res;
  }

  if (c.expect_stop)
    res.failures.push_back("expected to stop with '" + c.diagnosis + "', ran to the end");
  // run_scene refuses non-finite outputs; checked again here so that the suite does not depend
  // on where the guard sits.
  if (const auto s = io::first_non_finite_output(rec); !s.empty())
    res.failures.push_back("non-finite output: " + s);
  for (const auto& ch : c.checks) {
    bool found = false;
    const double v = starts_with(ch.quantity, "series:")
                         ? series_value(rec, ch.quantity, found)
                         : result_at(rec.results, ch.quantity, found);
    if (!found) {
      res.failures.push_back("no result '" + ch.quantity + "'");
      continue;
    }
    res.figures.emplace_back(ch.quantity, v);
    if (!(v >= ch.lo && v <= ch.hi))
      res.failures.push_back(ch.quantity + " = " + format(v) + " outside [" + format(ch.lo) + ", " +
                             format(ch.hi) + "] (" + ch.why + ")");
  }
  if (c.energy_rise_limit >= 0) {
    const io::TimeSeries* dem = nullptr;
    for (const auto& ts : rec.series)
      if (ts.name() == "dem") dem = &ts;
    if (!dem || dem->rows() == 0) {
      res.failures.push_back("no 'dem' energy series to check");
    } else {
      const auto ke = dem->column("kinetic_energy"), re = dem->column("rotational_energy"),
                 pe = dem->column("potential_energy"), ee = dem->column("elastic_energy");
      const double e0 = ke[0] + re[0] + pe[0] + ee[0];
      const double scale =
          std::max({std::abs(ke[0]), std::abs(re[0]), std::abs(pe[0]), std::abs(ee[0])});
      double rise = 0;
      for (size_t i = 0; i < ke.size(); ++i)
        rise = std::max(rise, ke[i] + re[i] + pe[i] + ee[i] - e0);
      // A bed at rest without gravity has no energy at all: any rise is measured in joules.
      const double rel = scale > 0 ? rise / scale : rise;
      res.figures.emplace_back("energy_rise", rel);
      if (!(rel <= c.energy_rise_limit))
        res.failures.push_back("total energy rose by " + format(rel) + " of its scale (limit " +
                               format(c.energy_rise_limit) + ")");
    }
  }
  for (const char* k : {"dt_s", "fem_dt_s", "newton_iterations"}) {
    bool found = false;
    const double v = result_at(rec.results, k, found);
    if (found) res.figures.emplace_back(k, v);
  }
  for (const char* k : {"dt_criterion", "fem_dt_criterion"})
    if (const auto* crit = rec.results.get_as<std::string>(k))
      res.text_figures.push_back(std::string(k) + " = " + crit->get());
  res.passed = res.failures.empty();
  return res;
}

}  // namespace beltlab::stability
