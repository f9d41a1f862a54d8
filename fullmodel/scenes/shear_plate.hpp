#pragma once
// A horizontal plate z = height for the shear tests (wall_friction, shear_cell), facing up (+z)
// or down (-z): its surface may slide tangentially (a moving belt surface: the geometry does not
// move in x or y) and it moves along its normal (a servo-driven lid). Infinite in x and y, so it
// serves cells that are periodic in both.
#include <iosfwd>
#include <string>
#include <vector>

#include "fullmodel/dem/wall.hpp"

namespace beltlab::fullmodel {

class ShearPlate : public dem::Wall {
 public:
  ShearPlate(double height_m, bool faces_up);
  std::string kind() const override { return "plane"; }
  void near_features(const Vec3& c, double r, double range, std::vector<int>& out) const override;
  void contacts(const Vec3& c, double r, const int* features, int count,
                std::vector<dem::WallContact>& out) const override;
  void advance(double dt) override { h_ += normal_speed_ * dt; }
  double displacement_since_build() const override;
  void mark_built() override { built_h_ = h_; }
  void append_geometry(io::PolyData& out, double extent) const override;
  Vec3 reference() const override { return Vec3(0, 0, h_); }

  double height() const { return h_; }
  void set_height(double h_m) { h_ = h_m; }
  /// Tangential velocity of the plate's material (x, y; z is ignored), m/s.
  void set_surface_velocity(const Vec3& v_m_s) { surface_velocity_ = v_m_s; }
  /// Speed along +z, m/s.
  void set_normal_speed(double v_m_s) { normal_speed_ = v_m_s; }

 protected:
  // Checkpoint state (dem_checkpoint.hpp): height, speeds and the height at the last build.
  void save_detail(std::ostream& o) const override;
  void load_detail(std::istream& i) override;

 private:
  Vec3 normal() const { return up_ ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ()); }
  double distance(const Vec3& c) const { return up_ ? c.z() - h_ : h_ - c.z(); }
  double h_, built_h_;
  bool up_;
  Vec3 surface_velocity_ = Vec3::Zero();
  double normal_speed_ = 0;
};

}  // namespace beltlab::fullmodel
