#pragma once
// The names the reduced model's enums have in files and messages: one table per enum, read both
// ways, an unknown value or name an InputError that lists the allowed names.
#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "core/known_names.hpp"

namespace beltlab::rom {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

template <class E, std::size_t N>
std::string allowed_names(const EnumNames<E, N>& names) {
  return known_names(names, [](const auto& entry) { return entry.second; });
}

/// The name of `value`; `field` (e.g. "kernel") names the enum in the InputError.
template <class E, std::size_t N>
std::string name_of(const EnumNames<E, N>& names, E value, const std::string& field) {
  for (const auto& [v, name] : names)
    if (v == value) return std::string(name);
  throw InputError(field + ": unknown value " + std::to_string(static_cast<int>(value)) +
                   "; allowed: " + allowed_names(names));
}

/// The value named `name`; `what` says where the name was read.
template <class E, std::size_t N>
E value_named(const EnumNames<E, N>& names, const std::string& name, const std::string& field,
              const std::string& what) {
  for (const auto& [value, n] : names)
    if (n == name) return value;
  throw InputError(what + ": " + field + " '" + name +
                   "' unknown; allowed: " + allowed_names(names));
}

}  // namespace beltlab::rom
