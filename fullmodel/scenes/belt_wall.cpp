#include "belt_wall.hpp"

#include <algorithm>

#include "fullmodel/dem/mesh_wall.hpp"

namespace beltlab::fullmodel {

void BeltWall::place_at_rest(const Eigen::VectorXd& x) {
  transfer->dem_nodes(x, Eigen::VectorXd::Zero(x.size()), nodes, node_velocities);
  z_min_m = INFINITY;
  z_max_m = -INFINITY;
  for (const auto& p : nodes)
    z_min_m = std::min(z_min_m, p.z()), z_max_m = std::max(z_max_m, p.z());
}

BeltWall belt_wall_at_rest(const fem::BeltMesh& mesh, const Eigen::VectorXd& x,
                           const coupling::SurfaceTransferOptions& options) {
  BeltWall w;
  w.surface = std::make_unique<fem::BeltSurface>(mesh);
  w.transfer = std::make_unique<coupling::SurfaceTransfer>(*w.surface, x, options);
  w.place_at_rest(x);
  return w;
}

int add_belt_wall(dem::DemSystem& system, const BeltWall& w, int material) {
  auto wall = std::make_unique<dem::MeshWall>(w.nodes, w.transfer->triangles());
  wall->set_material(material);
  wall->set_name("belt");
  return system.add_wall(std::move(wall));
}

}  // namespace beltlab::fullmodel
