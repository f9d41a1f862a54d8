#include "belt_surface.hpp"

#include <algorithm>
#include <stdexcept>

namespace beltlab::fem {

namespace {
std::vector<double> refined(const std::vector<double>& b, int r) {
  std::vector<double> out;
  for (size_t k = 0; k + 1 < b.size(); ++k)
    for (int i = 0; i < r; ++i) out.push_back(b[k] + (b[k + 1] - b[k]) * i / r);
  out.push_back(b.back());
  return out;
}
}  // namespace

BeltSurface::BeltSurface(const BeltMesh& mesh, int refine)
    : BeltSurface(mesh, refine, SurfaceSeam::Open) {}

BeltSurface::BeltSurface(const BeltMesh& mesh, int refine, SurfaceSeam seam)
    : mesh_(mesh), closed_(seam == SurfaceSeam::Closed) {
  if (refine < 1) throw std::invalid_argument("BeltSurface: refine must be at least 1");
  if (closed_ && !mesh.periodic_x())
    throw std::invalid_argument("BeltSurface: a closed seam needs a belt periodic in x");
  auto xs = refined(mesh.knot_lines_x(), refine);
  const auto ys = refined(mesh.knot_lines_y(), refine);
  if (closed_) xs.pop_back();  // x0 + L is x0's image: each material point once
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) samples_.push_back(mesh.sample(xs[i], ys[j]));
  const int cells_x = closed_ ? nx : nx - 1;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i < cells_x; ++i) {
      const int i1 = (i + 1) % nx;  // closed: the last cell ends on the first column
      const int a = i + nx * j, b = i1 + nx * j, c = i1 + nx * (j + 1), d = i + nx * (j + 1);
      if (i1 < i) {
        seam_triangles_.push_back(static_cast<int>(triangles_.size()));
        seam_triangles_.push_back(static_cast<int>(triangles_.size()) + 1);
      }
      // Counter-clockwise seen from the side the reference normal A1 x A2 points to.
      triangles_.push_back({a, b, c});
      triangles_.push_back({a, c, d});
    }
}

std::vector<Vec3> BeltSurface::positions(const Eigen::VectorXd& x) const {
  std::vector<Vec3> out(samples_.size());
  for (size_t k = 0; k < samples_.size(); ++k) out[k] = mesh_.point(x, samples_[k]);
  return out;
}

std::vector<double> BeltSurface::node_areas(const Eigen::VectorXd& x) const {
  const std::vector<Vec3> p = positions(x);
  std::vector<double> area(p.size(), 0.0);
  std::vector<char> seam(triangles_.size(), 0);
  for (int t : seam_triangles_) seam[t] = 1;
  const double period = closed_ ? mesh_.period(x) : 0.0;
  for (size_t t = 0; t < triangles_.size(); ++t) {
    std::array<Vec3, 3> c;
    for (int q = 0; q < 3; ++q) c[q] = p[triangles_[t][q]];
    if (seam[t]) {
      // A seam triangle joins the last column to the first: bring the first column's nodes
      // (a period behind the others) to their image, so the triangle has its true size.
      const double x_max = std::max({c[0].x(), c[1].x(), c[2].x()});
      for (auto& n : c)
        if (n.x() < x_max - 0.5 * period) n.x() += period;
    }
    const double a = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    for (int q = 0; q < 3; ++q) area[triangles_[t][q]] += a / 3.0;
  }
  return area;
}

std::vector<Vec3> BeltSurface::velocities(const Eigen::VectorXd& v) const {
  return positions(v);
}

Eigen::VectorXd BeltSurface::nodal_loads(const BeltModel& model, const std::vector<Vec3>& f) const {
  if (f.size() != samples_.size())
    throw std::invalid_argument("BeltSurface::nodal_loads: one force per surface node expected");
  return model.point_loads(samples_, f);
}

}  // namespace beltlab::fem
