#pragma once
// A triangle mesh wall whose nodes move and deform (the belt surface, nodes driven by the FEM),
// with a surface velocity (an axially moving belt in the Eulerian view: the geometry stays, the
// rubber surface slides along it). A sphere's contacts with faces, edges and vertices are reduced
// so that one geometric contact is never counted twice: an edge or vertex contact is kept only
// if the sphere centre is in that feature's Voronoi region (no triangle holding the feature is
// closer), and contacts at the same point (an edge or vertex seen from each of its triangles)
// are kept once. Faces are always kept, so a concave corner touches each face.
#include <array>
#include <vector>

#include "wall.hpp"

namespace beltlab::dem {

class MeshWall : public Wall {
 public:
  MeshWall(std::vector<Vec3> nodes, std::vector<std::array<int, 3>> triangles);
  std::string kind() const override { return "mesh"; }

  void prepare_build() override;
  void near_features(const Vec3& c, double r, double range, std::vector<int>& out) const override;
  void contacts(const Vec3& c, double r, const int* f, int n,
                std::vector<WallContact>& out) const override;
  double displacement_since_build() const override { return max_displacement_; }
  void mark_built() override;
  void append_geometry(io::PolyData& out, double extent) const override;
  Vec3 reference() const override { return Vec3::Zero(); }

  /// Moves the nodes (and sets their velocities), e.g. from the FEM.
  void set_nodes(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities);
  /// Surface velocity of the belt material, projected on each face's tangent plane, m/s.
  void set_surface_velocity(const Vec3& v) { surface_velocity_ = v; }
  /// Moves every node by velocity*dt (a rigid translating mesh).
  void translate(const Vec3& velocity, double dt);

  const std::vector<Vec3>& nodes() const { return nodes_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  /// Force the particles exert on each node, lumped with the contact point's barycentric
  /// weights (consistent with linear shape functions), N. Valid after a step.
  const std::vector<Vec3>& nodal_forces() const { return nodal_forces_; }
  /// Normal contact stiffness lumped to the nodes the same way, sum of w k n n^T over the
  /// contacts with k = 1.5 F_n / overlap (the Hertz law's dF/d(overlap); for a linear law it
  /// overestimates by 1.5, which is harmless where it serves: a predictor of how the forces
  /// change as the mesh moves, for the staggered coupling), N/m. Valid after a step.
  const std::vector<Eigen::Matrix3d>& nodal_stiffness() const { return nodal_stiffness_; }
  /// The contacts' elastic tangent normal stiffness Sn lumped to the nodes, N/m: without the
  /// dashpot part that nodal_stiffness' 1.5 F_n / delta holds at the onset of an impact (small
  /// overlap, full approach speed). What the contact mode's frequency is made of.
  const std::vector<double>& nodal_elastic_stiffness() const { return nodal_elastic_stiffness_; }

 protected:
  void save_detail(std::ostream& out) const override;
  void load_detail(std::istream& in) override;
  void add_reaction_detail(int thread, const WallContact& c, const Vec3& f,
                           double normal_stiffness) override;
  void begin_step_detail(int threads) override;
  void end_step_detail() override;

 private:
  std::vector<Vec3> nodes_, velocities_, built_nodes_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<std::array<int, 3>> tri_edges_;       // global edge ids of each triangle
  std::vector<std::array<int, 2>> edge_triangles_;  // up to two triangles per edge (-1: none)
  std::vector<std::vector<int>> vertex_triangles_;
  Vec3 surface_velocity_ = Vec3::Zero();
  double max_displacement_ = 0;
  std::vector<std::vector<Vec3>> thread_nodal_;
  std::vector<std::vector<Eigen::Matrix3d>> thread_stiffness_;
  std::vector<std::vector<double>> thread_elastic_;
  std::vector<Vec3> nodal_forces_;
  std::vector<Eigen::Matrix3d> nodal_stiffness_;
  std::vector<double> nodal_elastic_stiffness_;
  // Uniform grid of the triangles' bounding boxes for near_features(), rebuilt by
  // prepare_build() from the nodes of that moment, which the queries then use (Wall::
  // prepare_build's contract: a list build, or prepare_wall_queries after the walls moved).
  // Cubes of edge cell_ (cell (i, j, k) = [i, i + 1) cell_ x ...), dense over the cells the
  // mesh's boxes cover, from grid_lo_ on, grid_dims_ of them along each axis; the triangles of
  // the cell at flat index c are cell_triangles_[cell_start_[c]] up to
  // cell_triangles_[cell_start_[c + 1]]. A dense array, not a hash map: most particles of a bed
  // look up cells that hold no triangle, and a list build looks up every particle's cells.
  double cell_ = 0;
  std::array<long long, 3> grid_lo_{}, grid_dims_{};
  std::vector<int> cell_start_, cell_triangles_;
  std::vector<Eigen::AlignedBox3d> triangle_boxes_;  // each triangle's bounding box, m
  long long flat_cell(long long i, long long j, long long k) const {
    return (k * grid_dims_[1] + j) * grid_dims_[0] + i;
  }
};

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
/// region: 0 face, 1-3 edges ab, bc, ca, 4-6 vertices a, b, c. w: barycentric weights.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                               int& region, double w[3]);

}  // namespace beltlab::dem
