#pragma once
// A layer of particles held together as one rigid body: the lid or the base of a shear test made
// of the bulk's own grains, so that it is as rough as the bulk (the rings of a Jenike cell, the
// roughened lid and base of a ring shear tester). A flat plate instead would let the bulk roll
// or slip along it, and the test would measure the plate.
//
// The members are kinematic (zero inverse mass and inertia: contact forces do not move them); the
// scene places them after every step at their captured positions plus the layer's translation.
// The force the rest of the system exerts on the layer is the sum of its members' contact forces,
// those between two members cancelling. The system must keep its particle order
// (dem::DemOptions::reorder_every = 0): members are held by index.
#include <functional>
#include <vector>

#include "core/vec3.hpp"
#include "fullmodel/dem/dem_system.hpp"

namespace beltlab::fullmodel {

struct RigidParticleLayer {
  std::vector<int> members;     // particle indices
  std::vector<Vec3> reference;  // member positions when captured, m
  std::vector<char> is_member;  // per particle of the system: 1 for a member

  /// Makes the particles with in_layer(i) kinematic members of the layer.
  void capture(dem::ParticleArrays& particles, const std::function<bool(size_t)>& in_layer);
  /// Places every member at reference + offset (wrapped into the box on the system's periodic
  /// axes), moving at `velocity` without spin, and returns the summed contact force on the
  /// members, N: the rest of the system's force on the layer (add the reaction of a wall that
  /// moves with it, such as a backing plate).
  Vec3 move(dem::DemSystem& system, const Vec3& offset_m, const Vec3& velocity_m_s) const;
};

}  // namespace beltlab::fullmodel
