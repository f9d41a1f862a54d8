#pragma once
// TOML arrays of plain values, for reports and files written from C++ vectors.
#include <toml++/toml.h>

#include <string>
#include <vector>

namespace beltlab::io {

inline toml::array number_array(const std::vector<double>& values) {
  toml::array a;
  for (double v : values) a.push_back(v);
  return a;
}

}  // namespace beltlab::io
