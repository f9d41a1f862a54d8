#include "element_colouring.hpp"

#include <algorithm>

namespace beltlab::fem {

ElementColouring::ElementColouring(const std::vector<std::vector<int>>& element_cps)
    : elements_(static_cast<int>(element_cps.size())) {
  int cps = 0;
  for (const auto& c : element_cps)
    for (int a : c) cps = std::max(cps, a + 1);
  // colours_at[cp]: the colours already given to elements holding control point cp.
  std::vector<std::vector<int>> colours_at(cps);
  std::vector<char> taken;
  for (int e = 0; e < elements_; ++e) {
    taken.assign(groups_.size() + 1, 0);
    for (int a : element_cps[e])
      for (int c : colours_at[a]) taken[c] = 1;
    const int colour = static_cast<int>(std::find(taken.begin(), taken.end(), 0) - taken.begin());
    if (colour == colours()) groups_.emplace_back();
    groups_[colour].push_back(e);
    for (int a : element_cps[e]) colours_at[a].push_back(colour);
  }
}

double ordered_sum(const std::vector<double>& values) {
  double s = 0;
  for (double v : values) s += v;
  return s;
}

}  // namespace beltlab::fem
