// The DEM time step (LAMMPS's "fix nve" with the neighbour rebuild it triggers): velocity Verlet
// for translation and rotation, the neighbour lists' rebuild when the drift asks for it, and the
// state guard every DemOptions::guard_every steps.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem_system.hpp"

namespace beltlab::dem {

void DemSystem::step() {
  if (!(opt_.dt > 0)) throw std::logic_error("DemSystem::step: dt not set");
  const int n = static_cast<int>(p_.size());
  const double dt = opt_.dt, h = 0.5 * opt_.dt;
  const Vec3 g = opt_.gravity;
  if (!forces_valid_) {
    check_pairs_defined();
    neighbours_.rebuild(p_);
    compute_forces();
    forces_valid_ = true;
  }
  // Velocity Verlet, first half kick and drift. The drift also gathers the displacements since
  // the last builds (NeighbourList::need), saving a second pass over the particles. (Min and
  // max are exact in any order: the same rebuilds at any thread count.)
  const bool lists_sized = neighbours_.sized_for(p_);
  const std::vector<Vec3>& built_position = neighbours_.built_position();
  const std::vector<Vec3>& wall_built_position = neighbours_.wall_built_position();
  double pmax2 = 0, wmax2 = 0, lo0 = INFINITY, lo1 = INFINITY, lo2 = INFINITY;
  double hi0 = -INFINITY, hi1 = -INFINITY, hi2 = -INFINITY;
#pragma omp parallel for reduction(max                                                       \
                                   : pmax2, wmax2, hi0, hi1, hi2) reduction(min              \
                                                                            : lo0, lo1, lo2) \
    schedule(static) if (n >= opt_.min_parallel_particles)
  for (int i = 0; i < n; ++i) {
    p_.velocity[i] += h * (p_.force[i] * p_.inv_mass[i] + g);
    p_.omega[i] += h * p_.torque[i] * p_.inv_inertia[i];
    Vec3 x = p_.position[i] + dt * p_.velocity[i];
    if (domain_.any_periodic()) x = domain_.wrapped(x);
    p_.position[i] = x;
    if (!lists_sized) continue;
    const Vec3 d = domain_.displacement(x, built_position[i]);
    pmax2 = std::max(pmax2, squared_length(d));
    lo0 = std::min(lo0, d.x());
    lo1 = std::min(lo1, d.y());
    lo2 = std::min(lo2, d.z());
    hi0 = std::max(hi0, d.x());
    hi1 = std::max(hi1, d.y());
    hi2 = std::max(hi2, d.z());
    wmax2 = std::max(wmax2, squared_length(domain_.displacement(x, wall_built_position[i])));
  }
  for (auto& w : walls_) w->advance(dt);
  const Drift drift{pmax2, Vec3(lo0, lo1, lo2), Vec3(hi0, hi1, hi2), wmax2};
  switch (neighbours_.need(p_, drift)) {
    case NeighbourList::Need::All:
      neighbours_.rebuild(p_);
      break;
    case NeighbourList::Need::WallLists:
      neighbours_.rebuild_wall_lists(p_);
      break;
    case NeighbourList::Need::None:
      break;
  }
  sum_elastic_now_ = elastic_requested_;
  elastic_requested_ = false;
  compute_forces();
  const bool elastic_summed = sum_elastic_now_;
  sum_elastic_now_ = false;
  // Second half kick.
#pragma omp parallel for schedule(static) if (n >= opt_.min_parallel_particles)
  for (int i = 0; i < n; ++i) {
    p_.velocity[i] += h * (p_.force[i] * p_.inv_mass[i] + g);
    p_.omega[i] += h * p_.torque[i] * p_.inv_inertia[i];
  }
  time_ += dt;
  ++steps_;
  if (elastic_summed) {
    elastic_step_ = steps_;
    elastic_particles_ = p_.size();
  }
  if (opt_.guard_every > 0 && steps_ % opt_.guard_every == 0) check_state();
}

}  // namespace beltlab::dem
