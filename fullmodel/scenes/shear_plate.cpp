#include "shear_plate.hpp"

#include <cmath>
#include <istream>
#include <ostream>

#include "core/error.hpp"

namespace beltlab::fullmodel {

ShearPlate::ShearPlate(double height_m, bool faces_up)
    : h_(height_m), built_h_(height_m), up_(faces_up) {}

void ShearPlate::near_features(const Vec3& c, double r, double range, std::vector<int>& out) const {
  if (distance(c) < r + range) out.push_back(0);
}

void ShearPlate::contacts(const Vec3& c, double r, const int*, int n,
                          std::vector<dem::WallContact>& out) const {
  if (n == 0) return;
  const double d = distance(c);
  if (d >= r) return;
  dem::WallContact k;
  k.entry = 0;
  k.normal = normal();
  k.overlap = r - d;
  k.point = Vec3(c.x(), c.y(), h_);
  k.wall_velocity = Vec3(surface_velocity_.x(), surface_velocity_.y(), normal_speed_);
  k.wall_omega = Vec3::Zero();
  out.push_back(k);
}

double ShearPlate::displacement_since_build() const {
  return std::abs(h_ - built_h_);
}

void ShearPlate::append_geometry(io::PolyData& out, double extent) const {
  const int base = static_cast<int>(out.points.size());
  for (int s : {-1, 1})
    for (int t : {-1, 1}) out.points.push_back(Vec3(s * extent, s * t * extent, h_));
  out.polygons.push_back({base, base + 1, base + 3, base + 2});
}

void ShearPlate::save_detail(std::ostream& o) const {
  for (double v : {h_, built_h_, normal_speed_}) o.write(reinterpret_cast<const char*>(&v), 8);
  o.write(reinterpret_cast<const char*>(surface_velocity_.data()), 24);
}

void ShearPlate::load_detail(std::istream& i) {
  for (double* v : {&h_, &built_h_, &normal_speed_}) i.read(reinterpret_cast<char*>(v), 8);
  i.read(reinterpret_cast<char*>(surface_velocity_.data()), 24);
  if (!i) throw InputError("DEM checkpoint: file is truncated (shear plate)");
}

}  // namespace beltlab::fullmodel
