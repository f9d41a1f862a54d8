#include "rigid_particle_layer.hpp"

#include <cmath>

namespace beltlab::fullmodel {

void RigidParticleLayer::capture(dem::ParticleArrays& p,
                                 const std::function<bool(size_t)>& in_layer) {
  is_member.assign(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i)
    if (in_layer(i)) {
      members.push_back(static_cast<int>(i));
      reference.push_back(p.position[i]);
      is_member[i] = 1;
      p.inv_mass[i] = 0;  // kinematic: contact forces do not move it (the scene does)
      p.inv_inertia[i] = 0;
    }
}

Vec3 RigidParticleLayer::move(dem::DemSystem& system, const Vec3& offset,
                              const Vec3& velocity) const {
  auto& p = system.particles();
  const auto& o = system.options();
  Vec3 f = Vec3::Zero();
  for (size_t k = 0; k < members.size(); ++k) {
    const int i = members[k];
    Vec3 x = reference[k] + offset;
    // Back into the box on the periodic axes; a coordinate inside it is left as it is.
    for (int a = 0; a < 3; ++a)
      if (o.periodic[a] && (x[a] < o.domain_min[a] || x[a] >= o.domain_max[a])) {
        const double length = o.domain_max[a] - o.domain_min[a];
        x[a] -= length * std::floor((x[a] - o.domain_min[a]) / length);
      }
    p.position[i] = x;
    p.velocity[i] = velocity;
    p.omega[i].setZero();
    f += p.force[i];
  }
  return f;
}

}  // namespace beltlab::fullmodel
