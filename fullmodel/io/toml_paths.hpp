#pragma once
// Dotted paths into a TOML table ("trough.roll.diameter"): the tables on the way to the last
// segment, created where missing, for the writers that set a value at a path (--set overrides, a
// design's value in a scene).
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "core/error.hpp"

namespace beltlab::io {

/// The node `name` of `table`, an empty table inserted where it has none.
inline toml::node& child_or_new_table(toml::table& table, const std::string& name) {
  if (toml::node* n = table.get(name)) return *n;
  table.insert(name, toml::table{});
  return *table.get(name);
}

/// The table of `table` that holds the last of a dotted path's `segments`, the tables on the way
/// created where missing; an InputError "<what>: '<segment>' is a value, not a table" where one
/// on the way holds a value.
inline toml::table& parent_table(toml::table& table, const std::vector<std::string>& segments,
                                 const std::string& what) {
  toml::table* t = &table;
  for (size_t i = 0; i + 1 < segments.size(); ++i) {
    toml::node& n = child_or_new_table(*t, segments[i]);
    if (!n.is_table()) throw InputError(what + ": '" + segments[i] + "' is a value, not a table");
    t = n.as_table();
  }
  return *t;
}

}  // namespace beltlab::io
