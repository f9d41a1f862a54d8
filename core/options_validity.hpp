#pragma once
// The IsValid(std::string* why) convention of options structs (Ceres's): an options struct that
// is not valid says why in *why, where the caller asks, and IsValid returns false.
#include <string>

namespace beltlab {

/// `message` (it names the field and its allowed range) into *why where it is given; false.
inline bool invalid(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

}  // namespace beltlab
