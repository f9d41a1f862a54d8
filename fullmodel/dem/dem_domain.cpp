#include "dem_domain.hpp"

#include "core/error.hpp"

namespace beltlab::dem {

DemDomain::DemDomain(const Vec3& min, const Vec3& max, const std::array<bool, 3>& periodic)
    : min_(min), max_(max), periodic_(periodic) {
  for (int a = 0; a < 3; ++a) {
    if (!(max_[a] > min_[a])) throw InputError("DEM domain: max must exceed min on every axis");
    if (periodic_[a]) {
      box_[a] = max_[a] - min_[a];
      inv_box_[a] = 1.0 / box_[a];
      any_periodic_ = true;
    }
  }
}

}  // namespace beltlab::dem
