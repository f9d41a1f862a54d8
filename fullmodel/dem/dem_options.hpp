#pragma once
// The options of a DemSystem: gravity, time step, neighbour-list skin, domain, contact law and
// the state guard's limits.
#include <array>

#include "contact_law.hpp"
#include "core/vec3.hpp"

namespace beltlab::dem {

struct DemOptions {
  Vec3 gravity = Vec3(0, 0, -9.81);                                // m/s2
  double dt = 0;                                                   // s (> 0 before the first step)
  double skin = 1e-3;                                              // neighbour-list skin, m
  Vec3 domain_min = Vec3(-1, -1, -1), domain_max = Vec3(1, 1, 1);  // m
  std::array<bool, 3> periodic = {false, false, false};
  ContactLawSpec law;
  int reorder_every = 10;          // neighbour rebuilds between spatial reorders (0: never)
  int guard_every = 1000;          // steps between state checks (NaN, overlap blow-up)
  double max_overlap_ratio = 0.2;  // overlap / R* above which the run stops (a blow-up)
  // Share of the particles outside the domain (non-periodic axes) above which the run stops
  // with "lost particles"; 1: never.
  double max_lost_fraction = 1.0;
  // Below this many particles the step runs on one thread: for a few particles, waking the
  // thread team costs more than the work it shares.
  int min_parallel_particles = 1000;
};

}  // namespace beltlab::dem
