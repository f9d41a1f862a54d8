#include "dem_system.hpp"

#include <string>

#include "core/error.hpp"

namespace beltlab::dem {

DemSystem::DemSystem(DemOptions options, MaterialTable materials)
    : opt_(std::move(options)),
      materials_(std::move(materials)),
      neighbours_(opt_, domain_, walls_) {
  materials_.finalise(opt_.law.normal);
  domain_ = DemDomain(opt_.domain_min, opt_.domain_max, opt_.periodic);
  if (!(opt_.skin > 0)) throw InputError("dem.skin must be > 0");
  kernel_ = select_kernel(opt_.law);
  if (opt_.law.normal == NormalModel::Hooke)
    for (int a = 0; a < materials_.size(); ++a)
      for (int b = 0; b < materials_.size(); ++b)
        if (materials_.has_pair(a, b) && !(materials_.pair(a, b).kn_linear > 0))
          throw InputError("hooke normal law: pairs entry for '" + materials_.material(a).name +
                           "' and '" + materials_.material(b).name +
                           "' needs normal_stiffness > 0 N/m");
}

DemSystem::~DemSystem() = default;

int DemSystem::add_wall(std::unique_ptr<Wall> wall) {
  if (wall->material() < 0 || wall->material() >= materials_.size())
    throw InputError("wall '" + wall->name() + "' has an unknown material");
  walls_.push_back(std::move(wall));
  forces_valid_ = false;
  return static_cast<int>(walls_.size()) - 1;
}

void DemSystem::prepare_wall_queries() {
  for (auto& w : walls_) w->prepare_build();
}

bool DemSystem::sphere_overlaps_wall(const Vec3& centre, double radius) const {
  std::vector<int> features;
  std::vector<WallContact> touching;
  for (const auto& w : walls_) {
    features.clear();
    w->near_features(centre, radius, 0.0, features);
    if (features.empty()) continue;
    touching.clear();
    w->contacts(centre, radius, features.data(), static_cast<int>(features.size()), touching);
    for (const auto& c : touching)
      if (c.overlap > 0) return true;
  }
  return false;
}

void DemSystem::check_pairs_defined() const {
  const int nm = materials_.size();
  std::vector<char> particle_mat(nm, 0), wall_mat(nm, 0);
  for (int m : p_.material) particle_mat[m] = 1;
  for (const auto& w : walls_) wall_mat[w->material()] = 1;
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      if (particle_mat[a] && (particle_mat[b] || wall_mat[b]) && !materials_.has_pair(a, b))
        throw InputError("no [[pairs]] entry for materials '" + materials_.material(a).name +
                         "' and '" + materials_.material(b).name +
                         "'; particles of the first can touch the second");
}

}  // namespace beltlab::dem
