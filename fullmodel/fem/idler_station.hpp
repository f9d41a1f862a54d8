#pragma once
// Idler stations built from a few parameters: a flat single-roll station, the troughed 3-roll
// station (centre roll plus two wing rolls at the troughing angle) and the hexagonal 6-roll pipe
// panel. Geometry: x along the belt, z up, the belt's running surface above the rolls.
#include <vector>

#include "belt_mesh.hpp"
#include "idler_roll.hpp"

namespace beltlab::fem {

struct RollSize {
  double length_m = 0.315, diameter_m = 0.108, edge_radius_m = 0.005;
};

/// One horizontal roll across the belt at x, its top generator at z = top_z, centred on y = 0.
std::vector<IdlerRoll> flat_station(int station, double x, const RollSize& roll, double top_z = 0);

struct TroughedStation {
  double troughing_angle_rad = 36.0 * M_PI / 180.0;
  RollSize roll;
  double gap_m = 0.01;  // clearance between the centre roll's end and a wing roll's inner end
  /// The three rolls at x: 0 left wing (y < 0), 1 centre, 2 right wing. The top generators form
  /// the trough line: centre at z = 0, wings rising at the troughing angle; each roll's axis
  /// runs from its inner (belt-centre side) to its outer end (centre roll: from -y to +y).
  std::vector<IdlerRoll> rolls(int station, double x) const;
  /// The belt's reference cross section lying on the station: the trough line offset by half the
  /// belt thickness, arc length = belt width, centred.
  CrossSection cross_section(double belt_width, double belt_thickness) const;
};

struct PipePanel {
  double pipe_diameter_m = 0.2;  // circle touched by the six roll surfaces
  RollSize roll;
  double stagger_m = 0.15;  // x distance between the panel's two planes of three rolls
  double rotation_rad = 0;  // the panel rotated about the pipe axis (pipe rotation angle)
  double axis_z_m = 0.1;    // height of the pipe axis
  /// Six rolls tangent to the pipe circle at angles -90 + 60 k deg (k = 0 bottom, counter-
  /// clockwise seen along +x) plus the rotation; even k in the plane x - stagger/2, odd in
  /// x + stagger/2 (staggered panels, so the rolls do not intersect).
  std::vector<IdlerRoll> rolls(int panel, double x) const;
};

}  // namespace beltlab::fem
