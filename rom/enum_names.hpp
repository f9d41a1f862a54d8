#pragma once
// The names the reduced model's enums have in files and messages, each enum's list of names in
// the order of its values (core/enum_names.hpp), read both ways: a value outside the list or a
// name not in it is an InputError that lists the allowed names.
#include <cstddef>
#include <string>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"

namespace beltlab::rom {

template <std::size_t N>
std::string allowed_names(const char* const (&names)[N]) {
  return known_names(names);
}

/// The name of `value`; `field` (e.g. "kernel") names the enum in the InputError.
template <class E, std::size_t N>
std::string name_or_error(E value, const char* const (&names)[N], const std::string& field) {
  if (const char* name = name_of(value, names, nullptr)) return name;
  throw InputError(field + ": unknown value " + std::to_string(static_cast<int>(value)) +
                   "; allowed: " + allowed_names(names));
}

/// The value named `name`; `what` says where the name was read.
template <class E, std::size_t N>
E value_or_error(const std::string& name, const char* const (&names)[N], const std::string& field,
                 const std::string& what) {
  if (const auto value = value_named<E>(name, names)) return *value;
  throw InputError(what + ": " + field + " '" + name +
                   "' unknown; allowed: " + allowed_names(names));
}

}  // namespace beltlab::rom
