#pragma once
// The names a lookup by name knows, joined for the message of a lookup that fails ("unknown
// scene 'x'; known scenes: a, b, c"). A lookup calls it only once it has failed: the list is
// built for the message, never on the lookup's fast path.
#include <functional>
#include <ranges>
#include <string>
#include <string_view>

namespace beltlab {

/// The names of `items` in their order, joined by ", ". `name_of` gives an item's name (a
/// member pointer such as &Case::name, or a function); by default the item is its own name
/// (std::string, const char*, std::string_view).
template <std::ranges::input_range Items, class NameOf = std::identity>
std::string known_names(const Items& items, NameOf name_of = {}) {
  std::string joined;
  for (const auto& item : items) {
    if (!joined.empty()) joined += ", ";
    joined += std::string_view(std::invoke(name_of, item));
  }
  return joined;
}

}  // namespace beltlab
