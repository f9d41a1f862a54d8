#pragma once
// The belt as the DEM's bulk sees it (trough, slice, pipe): the belt's surface, its transfer to
// the DEM's nodes (offset from the mid-surface to the top cover, with the periodic belt's images),
// those nodes with the belt at rest, and the triangle mesh wall "belt" over them that the
// particles touch.
#include <cmath>
#include <memory>
#include <vector>

#include "core/vec3.hpp"
#include "fullmodel/coupling/surface_transfer.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/fem/belt_surface.hpp"

namespace beltlab::fullmodel {

struct BeltWall {
  std::unique_ptr<fem::BeltSurface> surface;
  std::unique_ptr<coupling::SurfaceTransfer> transfer;
  std::vector<Vec3> nodes, node_velocities;        // the DEM nodes of the belt at rest
  double z_min_m = INFINITY, z_max_m = -INFINITY;  // the nodes' lowest and highest points

  /// The DEM nodes (and their height range) of the belt at rest at configuration x.
  void place_at_rest(const Eigen::VectorXd& x);
};

/// The surface of `mesh` and its transfer built at configuration x (the mesh must outlive it),
/// with the nodes placed at rest there.
BeltWall belt_wall_at_rest(const fem::BeltMesh& mesh, const Eigen::VectorXd& x,
                           const coupling::SurfaceTransferOptions& options);
/// Adds the mesh wall "belt" of `material` over the wall's nodes to the system; its index.
int add_belt_wall(dem::DemSystem& system, const BeltWall& wall, int material);

}  // namespace beltlab::fullmodel
