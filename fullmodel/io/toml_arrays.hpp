#pragma once
// TOML arrays of plain values and tables of key-value pairs, for reports and files written from
// C++ containers.
#include <toml++/toml.h>

#include <string>
#include <vector>

namespace beltlab::io {

inline toml::array number_array(const std::vector<double>& values) {
  toml::array a;
  for (double v : values) a.push_back(v);
  return a;
}

inline toml::array string_array(const std::vector<std::string>& values) {
  toml::array a;
  for (const auto& v : values) a.push_back(v);
  return a;
}

/// The (key, value) pairs of `entries` (a map, a vector of pairs) as a table; of two entries
/// with one key, the first.
template <class Entries>
toml::table key_value_table(const Entries& entries) {
  toml::table t;
  for (const auto& [k, v] : entries) t.insert(k, v);
  return t;
}

}  // namespace beltlab::io
