#pragma once
// The names of an enumeration's values written once, as a list that every lookup reads: a
// value's name for a report or a file, a name's value when an input is read, and the names for
// the message of a name that is not one of them (core/known_names.hpp). The list holds the
// names of the values 0, 1, 2, ... in the order the enumeration declares them (an enumeration
// without initialisers); a test of each enumeration pins its names.
#include <cstddef>
#include <optional>
#include <string_view>

namespace beltlab {

/// The name of `value` in `names`; `otherwise` for a value past the list's end.
template <class Enum, std::size_t N>
constexpr const char* name_of(Enum value, const char* const (&names)[N], const char* otherwise) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : otherwise;
}

/// The value named `name` in `names`; none for a name the list does not hold.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> value_named(std::string_view name, const char* const (&names)[N]) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) return static_cast<Enum>(i);
  return std::nullopt;
}

}  // namespace beltlab
