#include "output_guard.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace beltlab::io {

namespace {

// Depth first through tables and arrays; `path` is the dotted key (array elements by index).
std::string first_in_node(const toml::node& n, const std::string& path) {
  if (const auto* t = n.as_table()) {
    for (auto&& [k, v] : *t) {
      const std::string p = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
      if (auto s = first_in_node(v, p); !s.empty()) return s;
    }
  } else if (const auto* a = n.as_array()) {
    for (size_t i = 0; i < a->size(); ++i)
      if (auto s = first_in_node(*a->get(i), path + "." + std::to_string(i)); !s.empty()) return s;
  } else if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) return "result '" + path + "' = " + number_text(f->get());
  }
  return {};
}

}  // namespace

std::string first_non_finite_output(const io::RunRecord& r) {
  if (auto s = first_in_node(r.results, ""); !s.empty()) return s;
  for (const auto& ts : r.series) {
    const auto& d = ts.data();
    const size_t nc = ts.columns().size();
    for (size_t i = 0; i < d.size(); ++i)
      if (!std::isfinite(d[i]))
        return "series '" + ts.name() + "' column '" + ts.columns()[i % nc] + "' row " +
               std::to_string(i / nc) + " = " + number_text(d[i]);
  }
  for (const auto& f : r.fields)
    for (size_t i = 0; i < f.data.size(); ++i)
      if (!std::isfinite(f.data[i]))
        return "field '" + f.path + "' entry " + std::to_string(i) + " = " + number_text(f.data[i]);
  const std::pair<const char*, double> stats[] = {
      {"dt_s", r.stats.dt_s},
      {"wall_time_s", r.stats.wall_time_s},
      {"particle_steps_per_s", r.stats.particle_steps_per_s}};
  for (const auto& [name, v] : stats)
    if (!std::isfinite(v)) return std::string("run statistic '") + name + "' = " + number_text(v);
  return {};
}

void check_outputs_finite(const io::RunRecord& r) {
  const std::string s = first_non_finite_output(r);
  if (!s.empty())
    throw InstabilityError("non-finite output in scene '" + r.scene + "': " + s +
                           "; no results written (the run's outputs are refused, not patched)");
}

}  // namespace beltlab::io
