#pragma once
// The slice of seed 001 section 2.2 and what it runs over: the stored belt's deflection as a
// rigid mesh wall (the rig's mesh rebuilt from the stored inputs, no FEM), the measured span from
// one idler station to the next, and the slice of bulk between two frictionless walls towards -x
// and +x that move with it, inserted at rest slice.run_in before the span.
//
// Kinematics (docs/scenes.md): the lab frame of the stationary belt shape. The shape stays; the
// belt's top cover slides along it at v (the mesh wall's surface velocity, projected on each
// face), the walls move at slice.wall_speed, and the settled bulk is given that speed.
// t_norm = (centre - x_a) / lT, the centre being midway between the walls (seed 001: 0 leaving
// one station, 1 at the next).
#include <memory>

#include "belt_wall.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/fem/belt_mesh.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "scene.hpp"
#include "stored_belt.hpp"
#include "trough_bulk.hpp"

namespace beltlab::fullmodel {

struct SliceRig {
  std::unique_ptr<fem::BeltMesh> mesh;
  Eigen::VectorXd x;  // the stored belt's configuration
  double period_m = 0, idler_spacing_m = 0, belt_speed_m_s = 0;
  double span_start_x_m = 0, span_end_x_m = 0;  // x_a, x_b: the measured span
  double slice_width_m = 0;                     // w, between the walls
  double run_in_m = 0, start_x_m = 0;           // the slice centre at the start: x_a - run_in
  BeltWall belt;
  std::unique_ptr<dem::DemSystem> bulk;
  int belt_wall = -1, rear_wall = -1, front_wall = -1;
  double mass_kg = 0;           // of the inserted bulk
  bool follow_surface = false;  // slice.wall_speed = belt_surface
  double centre_eta = 0;        // the belt's centre line across the mesh

  /// Midway between the walls, m.
  double centre_x() const;
  /// The walls' x speed at a centre position xc: v, or the x part of the belt surface velocity
  /// on the centre line there, v (1 - n_x^2) = v / (1 + s^2), s = dz/dx of the centre line.
  double wall_speed(double centre_x_m) const;
  void set_wall_speed(double u_m_s);
  /// The longest transport: until the centre reaches the next station at the slowest wall
  /// speed over the travel, with 5 % to spare, s.
  double transport_time_s() const;
};

/// Builds the rig from the stored belt (InputError naming the slice.* keys for a slice that
/// does not fit it) and inserts the bulk; records the rebuilt surface (field slice/belt/nodes),
/// bulk_weight_N, bulk_weight_N_per_m, the DEM step and the rig's geometry.
SliceRig build_slice_rig(const io::SceneConfig::View& root, const StoredBelt& stored,
                         const TroughBulk& bulk, const dem::MaterialTable& materials,
                         RunContext& context, io::RunRecord& record);

}  // namespace beltlab::fullmodel
