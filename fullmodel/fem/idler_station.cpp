#include "idler_station.hpp"

#include <cmath>

namespace beltlab::fem {

namespace {
IdlerRoll make_roll(int station, int position, const Vec3& inner_end, const Vec3& axis,
                    const RollSize& s, std::string name) {
  IdlerRoll r;
  r.name = std::move(name);
  r.station = station;
  r.position = position;
  r.inner_end = inner_end;
  r.axis = axis.normalized();
  r.length_m = s.length_m;
  r.radius_m = 0.5 * s.diameter_m;
  r.edge_radius_m = s.edge_radius_m;
  return r;
}
}  // namespace

std::vector<IdlerRoll> flat_station(int station, double x, const RollSize& s, double top_z) {
  const double R = 0.5 * s.diameter_m;
  return {make_roll(station, 0, Vec3(x, -0.5 * s.length_m, top_z - R), Vec3::UnitY(), s,
                    "station" + std::to_string(station) + "_roll")};
}

std::vector<IdlerRoll> TroughedStation::rolls(int station, double x) const {
  const double R = 0.5 * roll.diameter_m, l = roll.length_m, b = troughing_angle_rad;
  const std::string p = "station" + std::to_string(station) + "_";
  std::vector<IdlerRoll> out;
  for (int side : {-1, 1}) {
    // Top generator starts at (y0, 0) and rises along u; the axis lies R below it along -nu.
    const double y0 = side * (0.5 * l + gap_m);
    const Eigen::Vector2d u(side * std::cos(b), std::sin(b)), nu(-side * std::sin(b), std::cos(b));
    const Eigen::Vector2d start = Eigen::Vector2d(y0, 0.0) - R * nu;
    IdlerRoll r = make_roll(station, side < 0 ? 0 : 2, Vec3(x, start.x(), start.y()),
                            Vec3(0, u.x(), u.y()), roll, p + (side < 0 ? "left" : "right"));
    out.push_back(r);
  }
  out.insert(out.begin() + 1,
             make_roll(station, 1, Vec3(x, -0.5 * l, -R), Vec3::UnitY(), roll, p + "centre"));
  return out;
}

CrossSection TroughedStation::cross_section(double width, double t) const {
  // Offset of the trough line by t/2 along its upward normal; corners where offset lines meet.
  const double l = roll.length_m, b = troughing_angle_rad, h = 0.5 * t;
  const double yk = 0.5 * l + gap_m;                 // kink of the trough line
  const double yk_off = yk - h * std::tan(0.5 * b);  // kink of the offset line
  const double wing = 0.5 * width - yk_off;          // arc length left for each wing
  std::vector<Eigen::Vector2d> pts;
  const Eigen::Vector2d kink(yk_off, h);
  const Eigen::Vector2d edge = kink + wing * Eigen::Vector2d(std::cos(b), std::sin(b));
  pts.push_back({-edge.x(), edge.y()});
  pts.push_back({-kink.x(), kink.y()});
  pts.push_back(kink);
  pts.push_back(edge);
  return polyline_cross_section(pts);
}

std::vector<IdlerRoll> PipePanel::rolls(int panel, double x) const {
  const double R = 0.5 * roll.diameter_m, Rp = 0.5 * pipe_diameter_m, l = roll.length_m;
  std::vector<IdlerRoll> out;
  for (int k = 0; k < 6; ++k) {
    const double phi = -0.5 * M_PI + k * M_PI / 3.0 + rotation_rad;
    const Eigen::Vector2d er(std::cos(phi), std::sin(phi)), et(-std::sin(phi), std::cos(phi));
    const Eigen::Vector2d c = Eigen::Vector2d(0, axis_z_m) + (Rp + R) * er;
    const double xk = x + (k % 2 == 0 ? -0.5 : 0.5) * stagger_m;
    // Axis along the circle's tangent (counter-clockwise): inner end = the clockwise end.
    const Eigen::Vector2d start = c - 0.5 * l * et;
    out.push_back(make_roll(panel, k, Vec3(xk, start.x(), start.y()), Vec3(0, et.x(), et.y()), roll,
                            "panel" + std::to_string(panel) + "_roll" + std::to_string(k)));
  }
  return out;
}

}  // namespace beltlab::fem
