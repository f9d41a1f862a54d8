#pragma once
// What every belt (FEM) scene shares: the belt.*, mesh.*, contact.*, solver.* and loads.* keys,
// reading them into the fem types, the mesh and contact checks of bad input, and writing roll
// forces and the belt's final shape into the run record.
#include <chrono>
#include <string>
#include <vector>

#include "fullmodel/fem/belt_model.hpp"
#include "fullmodel/fem/belt_problem.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "fullmodel/fem/newton_solver.hpp"
#include "fullmodel/fem/roll_contact.hpp"
#include "fullmodel/io/binary_io.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/scene_schema.hpp"

namespace beltlab::fullmodel {

/// Declares belt.*, mesh.*, contact.*, solver.* and loads.gravity.
void declare_fem_keys(io::SceneSchema& schema);
/// Declares roll size keys under `prefix` (diameter, length, edge_radius) with these defaults.
void declare_roll_keys(io::SceneSchema& schema, const std::string& prefix, double diameter,
                       double length);

fem::BeltMaterial read_belt_material(const io::SceneConfig::View& root);
fem::RollSize read_roll_size(const io::SceneConfig::View& section);
fem::ContactParameters read_contact(const io::SceneConfig::View& root);
fem::NewtonOptions read_solver(const io::SceneConfig::View& root);
/// Elements for a length at the mesh.element_length / element_width of the scene (at least 1;
/// odd if `odd`, so that a symmetric strip has a control-point row on its centre line).
int elements_along(double length, double element_size, bool odd = false);

/// Bad input of the contact set-up: stops with InputError if the mesh is too coarse for a roll
/// (element length along the belt above the roll radius) or if a roll cannot touch the belt
/// (outside the belt's extent in x, or farther than max_gap from it in the reference state).
void check_rolls(const fem::BeltModel& model, const fem::RollContact& contact, double max_gap_m,
                 const std::string& element_length_key);

/// A roll's row of roll_forces begins with which roll it is: {station, roll, name}.
toml::table roll_row(const fem::IdlerRoll& roll);
/// roll_forces: [{station, roll, name, normal_N, bearing_inner_N, bearing_outer_N, axial_N}].
void record_roll_forces(io::RunRecord& record, const std::vector<fem::IdlerRoll>& rolls,
                        const std::vector<fem::RollForces>& forces);
/// Final belt: control points and the surface sampled at the knot lines (fields).
void record_belt_shape(io::RunRecord& record, const fem::BeltModel& model,
                       const Eigen::VectorXd& x);
/// What the Newton solver and its linear solver have counted (and timed): the statistics of
/// record_solver_stats. A resumed run adds those of its earlier parts. Trivially copyable.
struct BeltSolverCounts {
  long long newton_iterations = 0, cholmod_factorisations = 0, umfpack_factorisations = 0;
  long long cholmod_not_positive_definite = 0;
  double factorise_s = 0, analyse_s = 0;
  static BeltSolverCounts of(fem::NewtonSolver& newton);
  BeltSolverCounts operator+(const BeltSolverCounts& o) const;
  BeltSolverCounts operator-(const BeltSolverCounts& o) const;
};
/// The solver counts in a restart file (Checkpointer::bind_fields): saving writes what `newton`
/// counted plus `earlier`; loading sets `earlier` to the file's counts minus what `newton` has
/// counted so far in this process (the building it repeated), the counts of the earlier parts.
struct CarriedSolverCounts {
  fem::NewtonSolver& newton;
  BeltSolverCounts earlier;
  void fields(io::BinaryWriter& w) const;
  void fields(io::BinaryReader& r);
};
/// The rolls' committed friction history in a restart file (Checkpointer::bind_fields, and the
/// checkpoints of StaticStages and CoupledBelt); loading checks that it fits the rolls.
struct RollFrictionHistory {
  fem::RollContact& contact;
  void fields(io::BinaryWriter& w) const;
  void fields(io::BinaryReader& r);
};
/// The linear-solver and Newton statistics, with `earlier` (the earlier parts of a resumed run)
/// added.
void record_solver_stats(io::RunRecord& record, fem::NewtonSolver& newton,
                         const BeltSolverCounts& earlier = {});
/// The closing results every belt scene writes: final shape, solver statistics, `dofs` and
/// `wall_time_s` since `start`; a resumed run passes the counts and wall time of its earlier
/// parts.
void record_belt_run_end(io::RunRecord& record, const fem::BeltModel& model,
                         const Eigen::VectorXd& x, fem::NewtonSolver& newton,
                         std::chrono::steady_clock::time_point start,
                         const BeltSolverCounts& earlier = {}, double earlier_wall_time_s = 0);
/// Sum of the forces of all rolls on the belt, N.
Vec3 total_roll_force(const std::vector<fem::RollForces>& forces);

}  // namespace beltlab::fullmodel

namespace beltlab::fullmodel {

/// Sag of the belt's centre line between consecutive stations: the chord between the belt's
/// heights at the stations minus the belt's height, sampled at 200 points per span.
struct SpanSag {
  double sag_max_m = 0;
  double position_over_span = 0;  // of the maximum, from the span's start station
  int span = 0;                   // index of the span holding the maximum
  std::vector<double> per_span_m;
};
SpanSag measure_sag(const fem::BeltModel& model, const Eigen::VectorXd& x,
                    const std::vector<double>& station_x, double eta);

}  // namespace beltlab::fullmodel

namespace beltlab::fullmodel {

/// The belt ends of a supported strip: x fixed at the start end (xi = lower), y fixed at the
/// start end's centre control point (the mesh must have an odd number of elements across),
/// the other end pulled along +x by `force_N` spread uniformly over the width. Returns the
/// pretension load vector.
/// A belt periodic in x has no ends: std::logic_error (use hold_periodic_belt).
Eigen::VectorXd hold_and_pull_ends(fem::BeltProblem& problem, double force_N);
/// Periodic belt: holds x and y of the centre-line control point whose Greville abscissa is
/// nearest x_hold_m (best on a mirror plane of the stations, e.g. mid-span, where the symmetric
/// solution does not move it along x), makes the stations scale with the period about that point
/// (RollContact::set_period_origin) and returns the load of the axial force T on the period
/// (BeltModel::period_load). The rolls hold z and the roll about x.
Eigen::VectorXd hold_periodic_belt(fem::BeltProblem& problem, fem::RollContact& contact,
                                   double force_N, double x_hold_m);
/// Periodic belt: elements along x, the same number in each of `spans` spans of `spacing` (so
/// that every station sits on a knot and stations are discretised alike), each count of the
/// parity that puts a Greville abscissa at mid-span (odd for even degree, even for odd degree).
int periodic_elements_along(int spans, double spacing_m, double element_size_m, int degree);
/// Periodic belt: the stress-free length of belt whose straight uniaxial stretch lambda under
/// the tension T (Ex t B lambda (lambda^2 - 1)/2 = T, Green-Lagrange strain, St Venant-Kirchhoff
/// law along x) is the given spatial period, so that the stations, which scale with the period
/// (RollContact), sit at their nominal spacing once the pretension is on. m.
double unstretched_period(const fem::BeltMaterial& material, double width_m, double tension_N,
                          double spatial_period_m);
/// Declares `<section>.periodic` (belt periodic in x over the stations).
void declare_periodic_key(io::SceneSchema& schema, const std::string& section, bool default_value);
/// Results of a periodic belt: `period_m` (current period P), `period_stretch` (P/L - 1).
void record_period(io::RunRecord& record, const fem::BeltModel& model, const Eigen::VectorXd& x);
/// Depth by which a belt laid on roll tops is pressed in at the start so that the quadrature
/// points nearest each roll's top line touch (gap dx^2/(2R) at distance dx), m.
double initial_penetration(const fem::BeltModel& model, const std::vector<fem::IdlerRoll>& rolls);
/// Effective end tension of the Eulerian view: T - m' v^2 (docs/fem.md).
double effective_tension(const fem::BeltModel& model, double tension_N);

}  // namespace beltlab::fullmodel
