#include "mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <map>
#include <ostream>

#include <Eigen/Geometry>

#include "core/error.hpp"

namespace beltlab::dem {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                               int& region, double w[3]) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    region = 4, w[0] = 1, w[1] = 0, w[2] = 0;
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    region = 5, w[0] = 0, w[1] = 1, w[2] = 0;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    region = 1, w[0] = 1 - v, w[1] = v, w[2] = 0;
    return a + v * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    region = 6, w[0] = 0, w[1] = 0, w[2] = 1;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double v = d2 / (d2 - d6);
    region = 3, w[0] = 1 - v, w[1] = 0, w[2] = v;
    return a + v * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double v = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    region = 2, w[0] = 0, w[1] = 1 - v, w[2] = v;
    return b + v * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, u = vc * denom;
  region = 0, w[0] = 1 - v - u, w[1] = v, w[2] = u;
  return a + v * ab + u * ac;
}

MeshWall::MeshWall(std::vector<Vec3> nodes, std::vector<std::array<int, 3>> triangles)
    : nodes_(std::move(nodes)), triangles_(std::move(triangles)) {
  const int nn = static_cast<int>(nodes_.size());
  velocities_.assign(nn, Vec3::Zero());
  built_nodes_ = nodes_;
  vertex_triangles_.assign(nn, {});
  std::map<std::pair<int, int>, int> edge_id;
  tri_edges_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const auto& tri = triangles_[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= nn)
        throw InputError("mesh wall: triangle " + std::to_string(t) + " refers to node " +
                         std::to_string(tri[k]) + " of " + std::to_string(nn));
      vertex_triangles_[tri[k]].push_back(static_cast<int>(t));
    }
    // edges in the order of the closest-point regions: ab, bc, ca
    const int ends[3][2] = {{tri[0], tri[1]}, {tri[1], tri[2]}, {tri[2], tri[0]}};
    for (int k = 0; k < 3; ++k) {
      const auto key = std::minmax(ends[k][0], ends[k][1]);
      auto [it, fresh] = edge_id.emplace(key, static_cast<int>(edge_triangles_.size()));
      if (fresh)
        edge_triangles_.push_back({static_cast<int>(t), -1});
      else
        edge_triangles_[it->second][1] = static_cast<int>(t);
      tri_edges_[t][k] = it->second;
    }
  }
  nodal_forces_.assign(nn, Vec3::Zero());
}

void MeshWall::prepare_build() {
  const int nt = static_cast<int>(triangles_.size());
  triangle_boxes_.resize(nt);
  for (int t = 0; t < nt; ++t) {
    triangle_boxes_[t].setEmpty();
    for (int k = 0; k < 3; ++k) triangle_boxes_[t].extend(nodes_[triangles_[t][k]]);
  }
  // Cell size: the mean triangle bounding-box extent (at least 1 mm).
  double ext = 0;
  for (const auto& box : triangle_boxes_) ext += box.sizes().maxCoeff();
  cell_ = std::max(1e-3, nt == 0 ? 1.0 : ext / nt);
  // The cells (absolute indices) a box covers along axis a: [lo, hi].
  auto cells_of = [&](const Eigen::AlignedBox3d& box, int a) {
    return std::array<long long, 2>{static_cast<long long>(std::floor(box.min()[a] / cell_)),
                                    static_cast<long long>(std::floor(box.max()[a] / cell_))};
  };
  // A mesh spread thinly over a large box (two distant walls in one mesh) would make the dense
  // grid mostly empty cells: at most kCellsPerTriangle cells a triangle, coarser cells beyond.
  // The cell size changes only how many triangles a lookup tests, never which it returns.
  constexpr double kCellsPerTriangle = 64;
  const double max_cells = std::max(4096.0, kCellsPerTriangle * nt);
  for (;;) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
      long long lo = 0, hi = -1;
      for (int t = 0; t < nt; ++t) {
        const auto [l, h] = cells_of(triangle_boxes_[t], a);
        lo = t == 0 ? l : std::min(lo, l);
        hi = t == 0 ? h : std::max(hi, h);
      }
      grid_lo_[a] = lo;
      grid_dims_[a] = hi - lo + 1;
      cells *= static_cast<double>(grid_dims_[a]);
    }
    if (cells <= max_cells) break;
    cell_ *= std::cbrt(cells / max_cells) * 1.01;
  }
  // Counting sort of (cell, triangle) into the cells' lists, triangles ascending in each cell.
  const long long ncells = grid_dims_[0] * grid_dims_[1] * grid_dims_[2];
  cell_start_.assign(ncells + 1, 0);
  auto for_each_cell = [&](int t, auto&& f) {
    const auto x = cells_of(triangle_boxes_[t], 0), y = cells_of(triangle_boxes_[t], 1),
               z = cells_of(triangle_boxes_[t], 2);
    for (long long k = z[0]; k <= z[1]; ++k)
      for (long long j = y[0]; j <= y[1]; ++j)
        for (long long i = x[0]; i <= x[1]; ++i)
          f(flat_cell(i - grid_lo_[0], j - grid_lo_[1], k - grid_lo_[2]));
  };
  for (int t = 0; t < nt; ++t) for_each_cell(t, [&](long long c) { ++cell_start_[c + 1]; });
  for (long long c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_triangles_.resize(cell_start_[ncells]);
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < nt; ++t)
    for_each_cell(t, [&](long long c) { cell_triangles_[next[c]++] = t; });
}

void MeshWall::mark_built() {
  built_nodes_ = nodes_;
  max_displacement_ = 0;
}

void MeshWall::near_features(const Vec3& c, double r, double range, std::vector<int>& out) const {
  const double reach = r + range;
  // The reach box, and its cells clipped to the grid.
  const Vec3 box_lo = c.array() - reach, box_hi = c.array() + reach;
  long long lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] =
        std::max<long long>(0, static_cast<long long>(std::floor(box_lo[a] / cell_)) - grid_lo_[a]);
    hi[a] = std::min<long long>(
        grid_dims_[a] - 1, static_cast<long long>(std::floor(box_hi[a] / cell_)) - grid_lo_[a]);
    if (lo[a] > hi[a]) return;
  }
  // The cells' triangles whose bounding box meets the reach box: a triangle within reach has
  // its closest point in its box, so the box test drops none of them. The margin covers the
  // closest point's round-off outside the box (ulps of the coordinates; the margin is 1e7 of
  // them), so that the answer is the closest-point test's alone.
  const double margin = 1e-9 * (reach + c.cwiseAbs().maxCoeff());
  const size_t first = out.size();
  for (long long k = lo[2]; k <= hi[2]; ++k)
    for (long long j = lo[1]; j <= hi[1]; ++j)
      for (long long i = lo[0]; i <= hi[0]; ++i) {
        const long long cell = flat_cell(i, j, k);
        for (int q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) {
          const int t = cell_triangles_[q];
          const Eigen::AlignedBox3d& b = triangle_boxes_[t];
          if ((box_hi.array() + margin < b.min().array()).any() ||
              (box_lo.array() - margin > b.max().array()).any())
            continue;
          out.push_back(t);
        }
      }
  // Each once (a triangle's box spans several cells), ascending; then those within reach.
  std::sort(out.begin() + first, out.end());
  const auto unique_end = std::unique(out.begin() + first, out.end());
  auto kept = out.begin() + first;
  for (auto it = out.begin() + first; it != unique_end; ++it) {
    int region;
    double w[3];
    const auto& tri = triangles_[*it];
    const Vec3 cp =
        closest_point_on_triangle(c, nodes_[tri[0]], nodes_[tri[1]], nodes_[tri[2]], region, w);
    if ((c - cp).squaredNorm() < reach * reach) *kept++ = *it;
  }
  out.erase(kept, out.end());
}

void MeshWall::contacts(const Vec3& c, double r, const int* features, int count,
                        std::vector<WallContact>& out) const {
  struct Candidate {
    WallContact contact;
    int region;  // 0 face, 1-3 edge, 4-6 vertex
    int feature_id;
    bool keep = true;
  };
  // No fixed cap on the candidates in touch (a sphere much larger than the triangles can touch
  // many); the buffer is reused per thread.
  thread_local std::vector<Candidate> cands;
  cands.clear();
  int nc = 0;
  for (int e = 0; e < count; ++e) {
    const int t = features[e];
    const auto& tri = triangles_[t];
    Candidate cd;
    const Vec3 cp = closest_point_on_triangle(c, nodes_[tri[0]], nodes_[tri[1]], nodes_[tri[2]],
                                              cd.region, cd.contact.weights);
    const Vec3 d = c - cp;
    const double dist2 = d.squaredNorm();
    if (dist2 >= r * r) continue;
    const double dist = std::sqrt(dist2);
    Vec3 normal;
    if (dist > 1e-14) {
      normal = d / dist;
    } else {
      normal =
          (nodes_[tri[1]] - nodes_[tri[0]]).cross(nodes_[tri[2]] - nodes_[tri[0]]).normalized();
    }
    cd.contact.entry = e;
    cd.contact.feature = t;
    cd.contact.normal = normal;
    cd.contact.overlap = r - dist;
    cd.contact.point = cp;
    const double* w = cd.contact.weights;
    Vec3 v = w[0] * velocities_[tri[0]] + w[1] * velocities_[tri[1]] + w[2] * velocities_[tri[2]];
    const Vec3 fn =
        (nodes_[tri[1]] - nodes_[tri[0]]).cross(nodes_[tri[2]] - nodes_[tri[0]]).normalized();
    v += surface_velocity_ - surface_velocity_.dot(fn) * fn;
    cd.contact.wall_velocity = v;
    cd.contact.wall_omega = Vec3::Zero();
    if (cd.region == 0)
      cd.feature_id = t;
    else if (cd.region <= 3)
      cd.feature_id = tri_edges_[t][cd.region - 1];
    else
      cd.feature_id = tri[cd.region - 4];
    cands.push_back(cd);
    ++nc;
  }
  // Reduction to the geometric contacts (no double counting). An edge or vertex candidate is a
  // real contact only if the sphere centre lies in that feature's Voronoi region, i.e. every
  // triangle holding the feature has its closest point there: drop it when a candidate triangle
  // holding the feature is strictly closer (a triangle holding the feature within reach is
  // always a candidate, its closest point being at most as far). On a flat mesh this leaves
  // exactly the one closest point, however many triangles the overlap disc covers; at a convex
  // edge or vertex all holders agree and the feature stays; faces are always kept (a concave
  // corner touches every face). Then candidates at the same point (the triangles sharing an edge
  // or vertex report it once each, and round-off can report a point beside an edge both as a
  // face and as an edge contact) are kept once.
  // Tolerances. tol_d: distances are compared to the round-off of |c - cp| (coordinates of
  // magnitude X carry ~1e-16 X); so a feature at an in-plane offset eps from the closest point
  // is recognised as farther once eps^2/(2 d) > tol_d, and closer candidates than
  // sqrt(2 r tol_d) are merged as the same point (tol_p, with a factor 10 of margin; 16 nm for
  // a 5 mm sphere near the origin, 1 um at 100 m). Merged contacts differ in overlap by less
  // than tol_p^2/r, i.e. nothing.
  const double tol_d = 1e-14 * (r + c.cwiseAbs().maxCoeff());
  const double tol_p = std::max(1e-6 * r, 10 * std::sqrt(2 * r * tol_d));
  auto holds = [&](int tri, const Candidate& f) {
    const auto& t = triangles_[tri];
    if (f.region >= 4) return t[0] == f.feature_id || t[1] == f.feature_id || t[2] == f.feature_id;
    const auto& et = edge_triangles_[f.feature_id];
    return et[0] == tri || et[1] == tri;
  };
  for (int k = 0; k < nc; ++k) {
    auto& cd = cands[k];
    if (cd.region == 0) continue;
    const double dist = r - cd.contact.overlap;
    for (int q = 0; q < nc && cd.keep; ++q)
      if (q != k && r - cands[q].contact.overlap < dist - tol_d &&
          holds(cands[q].contact.feature, cd))
        cd.keep = false;
  }
  // Of coincident candidates keep the deepest, the true closest point; where round-off cannot
  // tell (depths within tol_d) prefer a face to an edge to a vertex, whose normal is exact,
  // then the first.
  auto cls = [](int region) { return region == 0 ? 0 : region <= 3 ? 1 : 2; };
  for (int k = 0; k < nc; ++k) {
    if (!cands[k].keep) continue;
    for (int q = 0; q < nc && cands[k].keep; ++q) {
      if (q == k || !cands[q].keep) continue;
      const double dq = cands[q].contact.overlap, dk = cands[k].contact.overlap;
      const int cq = cls(cands[q].region), ck = cls(cands[k].region);
      const bool q_wins = dq > dk + tol_d || (dq >= dk - tol_d && (cq < ck || (cq == ck && q < k)));
      if (q_wins && (cands[q].contact.point - cands[k].contact.point).norm() <= tol_p)
        cands[k].keep = false;
    }
  }
  for (int k = 0; k < nc; ++k)
    if (cands[k].keep) out.push_back(cands[k].contact);
}

void MeshWall::set_nodes(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities) {
  if (positions.size() != nodes_.size() || velocities.size() != nodes_.size())
    throw std::logic_error("MeshWall::set_nodes: node count differs");
  nodes_ = positions;
  velocities_ = velocities;
  double m = 0;
  for (size_t i = 0; i < nodes_.size(); ++i) m = std::max(m, (nodes_[i] - built_nodes_[i]).norm());
  max_displacement_ = m;
}

void MeshWall::translate(const Vec3& velocity, double dt) {
  std::vector<Vec3> p = nodes_;
  for (auto& x : p) x += velocity * dt;
  set_nodes(p, std::vector<Vec3>(nodes_.size(), velocity));
}

void MeshWall::save_detail(std::ostream& o) const {
  const uint64_t n = nodes_.size();
  o.write(reinterpret_cast<const char*>(&n), 8);
  for (const auto* v : {&nodes_, &velocities_, &built_nodes_})
    o.write(reinterpret_cast<const char*>(v->data()), static_cast<std::streamsize>(24 * n));
  o.write(reinterpret_cast<const char*>(surface_velocity_.data()), 24);
  o.write(reinterpret_cast<const char*>(&max_displacement_), 8);
}

void MeshWall::load_detail(std::istream& i) {
  uint64_t n = 0;
  i.read(reinterpret_cast<char*>(&n), 8);
  if (!i || n != nodes_.size())
    throw InputError("DEM checkpoint: mesh wall '" + name() + "' has " +
                     std::to_string(nodes_.size()) + " nodes in the scene, " + std::to_string(n) +
                     " in the checkpoint");
  for (auto* v : {&nodes_, &velocities_, &built_nodes_})
    i.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(24 * n));
  i.read(reinterpret_cast<char*>(surface_velocity_.data()), 24);
  i.read(reinterpret_cast<char*>(&max_displacement_), 8);
  if (!i) throw InputError("DEM checkpoint: file is truncated (mesh wall)");
}

void MeshWall::begin_step_detail(int threads) {
  thread_nodal_.resize(threads);
  for (auto& v : thread_nodal_) v.assign(nodes_.size(), Vec3::Zero());
  thread_stiffness_.resize(threads);
  for (auto& v : thread_stiffness_) v.assign(nodes_.size(), Eigen::Matrix3d::Zero());
  thread_elastic_.resize(threads);
  for (auto& v : thread_elastic_) v.assign(nodes_.size(), 0.0);
}

void MeshWall::add_reaction_detail(int thread, const WallContact& c, const Vec3& f,
                                   double normal_stiffness) {
  const auto& tri = triangles_[c.feature];
  for (int k = 0; k < 3; ++k) thread_nodal_[thread][tri[k]] += c.weights[k] * f;
  // f is the force on the wall, along -n when the particle presses on it.
  const double fn = -f.dot(c.normal);
  if (fn > 0 && c.overlap > 0) {
    const Eigen::Matrix3d k = (1.5 * fn / c.overlap) * (c.normal * c.normal.transpose());
    for (int q = 0; q < 3; ++q) thread_stiffness_[thread][tri[q]] += c.weights[q] * k;
  }
  for (int q = 0; q < 3; ++q) thread_elastic_[thread][tri[q]] += c.weights[q] * normal_stiffness;
}

void MeshWall::end_step_detail() {
  nodal_forces_.assign(nodes_.size(), Vec3::Zero());
  for (const auto& v : thread_nodal_)
    for (size_t i = 0; i < v.size(); ++i) nodal_forces_[i] += v[i];
  nodal_stiffness_.assign(nodes_.size(), Eigen::Matrix3d::Zero());
  for (const auto& v : thread_stiffness_)
    for (size_t i = 0; i < v.size(); ++i) nodal_stiffness_[i] += v[i];
  nodal_elastic_stiffness_.assign(nodes_.size(), 0.0);
  for (const auto& v : thread_elastic_)
    for (size_t i = 0; i < v.size(); ++i) nodal_elastic_stiffness_[i] += v[i];
}

void MeshWall::append_geometry(io::PolyData& out, double) const {
  const int base = static_cast<int>(out.points.size());
  for (const auto& p : nodes_) out.points.push_back(p);
  for (const auto& t : triangles_) out.polygons.push_back({base + t[0], base + t[1], base + t[2]});
}

}  // namespace beltlab::dem
