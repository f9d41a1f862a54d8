#pragma once
// An InputError names the field; the caller that knows where the input came from (a file, a
// part of one) adds that in front.
#include <string>

#include "core/error.hpp"

namespace beltlab {

/// f()'s result; an InputError it throws comes out again with `where` and ": " before its
/// message.
template <class F>
auto naming_input(const std::string& where, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

}  // namespace beltlab
