#pragma once
// The peak of a binned profile, such as the slice's Fx against t_norm (seed 001 figs. 5-8), and
// how well its position is defined. A profile with one clear maximum (the seed's: small before
// mid-span, a peak at 0.87 ... 0.90 lT, then a drop) puts every other bin well below it; a
// flat or two-humped one (the slice over an empty belt's shallow sag: maxima within a quarter
// of each other) has a maximum whose position the packing moves across the span
// (peaks at 0.145, 0.175 and 0.605 lT for three seeds of one point, bench/RESULTS.md). The
// runner-up, the largest value far enough from the peak not to be its own shoulder, says which.
#include <vector>

namespace beltlab::fullmodel::scenes {

struct ProfilePeak {
  bool found = false;     // false: no bin in the range
  int index = -1;         // the peak's bin
  double value = 0;       // its value
  double position = 0;    // its position (the bin's abscissa)
  int second_index = -1;  // the runner-up's bin; -1 if no bin lies far enough from the peak
  double second_value = 0, second_position = 0;
  /// 1 - second_value / value for a positive peak: 0 when the runner-up equals the peak (its
  /// position undefined), 1 when it is zero. 1 without a runner-up.
  double margin = 1;
};

/// The largest values[k] with position[k] in [from, to] and, among the bins of that range at
/// least `separation` from the peak's position, the largest one (the runner-up). position and
/// values have one entry per bin. Ties go to the first bin.
ProfilePeak find_profile_peak(const std::vector<double>& position,
                              const std::vector<double>& values, double from, double to,
                              double separation);

}  // namespace beltlab::fullmodel::scenes
