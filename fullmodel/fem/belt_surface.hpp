#pragma once
// The belt's surface as a triangle mesh for the DEM coupling (dem::MeshWall takes triangles and
// node positions/velocities): nodes on a grid of parameter points (the knot lines, optionally
// refined), two triangles per grid cell. The reverse path turns forces on those nodes (e.g.
// MeshWall::nodal_forces) into control-point loads by the shape functions, f_A = sum N_A(node) F,
// which conserves the total force and the virtual work. Independent of the DEM headers.
//
// A belt periodic in x (BeltMesh::periodic_x) offers two surfaces:
//  - SurfaceSeam::Open (default): node columns at every knot line of [x0, x0 + L], the last
//    column being the image of the first (its positions one current period P further along x);
//    the triangles do not cross the seam. For a DEM domain that is not periodic in x.
//  - SurfaceSeam::Closed: node columns on [x0, x0 + L) only (each material point once), and the
//    last cell's triangles join the last column to the first, across the seam
//    (seam_triangles()). For a periodic DEM domain of period P (mesh.period(x), the last dof):
//    positions stay within about [x0 - h, x0 + P) and a seam triangle's nodes are a period apart
//    in x, so the DEM takes the minimum image of their x (or shifts the first column's nodes of
//    a seam triangle by +P). Forces on a node go to the material point it is, whichever image
//    the DEM saw them on.
#include <array>
#include <vector>

#include "belt_model.hpp"

namespace beltlab::fem {

enum class SurfaceSeam { Open, Closed };

class BeltSurface {
 public:
  /// refine: nodes per element edge (1: element corners only).
  explicit BeltSurface(const BeltMesh& mesh, int refine = 1);
  /// seam = Closed needs a mesh periodic in x (std::invalid_argument otherwise).
  BeltSurface(const BeltMesh& mesh, int refine, SurfaceSeam seam);
  std::size_t node_count() const { return samples_.size(); }
  /// The parameter point (element and shape functions) of each node.
  const std::vector<BeltMesh::Sample>& samples() const { return samples_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  bool closed_seam() const { return closed_; }
  /// Indices (into triangles()) of the triangles joining the last node column to the first
  /// (Closed seam only; empty otherwise).
  const std::vector<int>& seam_triangles() const { return seam_triangles_; }
  /// Node positions of configuration x (mid-surface), m.
  std::vector<Vec3> positions(const Eigen::VectorXd& x) const;
  /// Area a node carries in configuration x: a third of the areas of its triangles, m2 (a seam
  /// triangle's first-column nodes taken one period further along x). Times rho h: the belt
  /// mass per node, which the coupling's contact mode sqrt(k / m_node) refers to.
  std::vector<double> node_areas(const Eigen::VectorXd& x) const;
  /// Node velocities from control-point velocities v, m/s.
  std::vector<Vec3> velocities(const Eigen::VectorXd& v) const;
  /// Control-point loads (N per dof) from forces on the nodes, N.
  Eigen::VectorXd nodal_loads(const BeltModel& model, const std::vector<Vec3>& forces) const;

 private:
  const BeltMesh& mesh_;
  std::vector<BeltMesh::Sample> samples_;
  std::vector<std::array<int, 3>> triangles_;
  bool closed_ = false;
  std::vector<int> seam_triangles_;
};

}  // namespace beltlab::fem
