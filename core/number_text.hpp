#pragma once
// A number as messages and reports print it: six significant digits (std::ostream's default),
// the shortest form that names a key's value or a range's bound without noise digits.
#include <sstream>
#include <string>

namespace beltlab {

inline std::string number_text(double value, int significant_digits = 6) {
  std::ostringstream os;
  os.precision(significant_digits);
  os << value;
  return os.str();
}

}  // namespace beltlab
