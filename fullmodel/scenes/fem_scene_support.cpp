#include "fem_scene_support.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

using io::int_key;
using io::real_key;
using io::string_key;
using io::vec3_key;

void declare_fem_keys(io::SceneSchema& s) {
  const double inf = INFINITY;
  s.describe_section("belt", "the belt: orthotropic shell (x along, y across the belt)");
  conveyor::add_design_key(s, "belt.width");
  conveyor::add_design_key(s, "belt.thickness");
  conveyor::add_design_key(s, "belt.density");
  conveyor::add_design_key(s, "belt.Ex");
  conveyor::add_design_key(s, "belt.Ey");
  conveyor::add_design_key(s, "belt.Gxy");
  conveyor::add_design_key(s, "belt.vxy");
  s.add(string_key("belt.bending", std::string("direct"), {"direct", "layers"},
                   "bending stiffness from belt.Dx/Dy/Dxy or integrated over belt.layers[]"));
  conveyor::add_design_key(s, "belt.Dx");
  conveyor::add_design_key(s, "belt.Dy");
  conveyor::add_design_key(s, "belt.Dxy");
  s.add(real_key("belt.edge_width", "m", 0.0, 0.0, inf,
                 "width of each edge zone of reduced Dy (0: none)"));
  s.add(real_key("belt.edge_factor", "-", 1.0, 0.0, 1.0, "Dy factor in the edge zones", false));
  conveyor::add_design_key(s, "belt.kelvin_voigt_time");
  s.add(real_key("belt.mass_damping", "1/s", 0.0, 0.0, inf, "mass-proportional damping factor"));
  conveyor::add_design_key(s, "belt.speed");
  s.describe_section("belt.layers[]", "plies from the bottom up (belt.bending = \"layers\")");
  s.add(real_key("belt.layers[].thickness", "m", std::nullopt, 0.0, 1.0, "ply thickness", false));
  s.add(real_key("belt.layers[].Ex", "Pa", std::nullopt, 0.0, 1e13, "ply modulus along", false));
  s.add(real_key("belt.layers[].Ey", "Pa", std::nullopt, 0.0, 1e13, "ply modulus across", false));
  s.add(real_key("belt.layers[].Gxy", "Pa", std::nullopt, 0.0, 1e13, "ply shear modulus", false));
  s.add(real_key("belt.layers[].vxy", "-", 0.3, 0.0, 10.0, "ply Poisson ratio"));

  s.describe_section("mesh", "isogeometric shell mesh (B-spline elements)");
  s.add(
      real_key("mesh.element_length", "m", 0.025, 0.0, 10.0, "element size along the belt", false));
  s.add(
      real_key("mesh.element_width", "m", 0.025, 0.0, 10.0, "element size across the belt", false));
  s.add(int_key("mesh.degree", 2, 2, 4, "B-spline degree (2: C1 quadratic)"));

  s.describe_section("contact", "belt-roll penalty contact");
  s.add(real_key("contact.normal_penalty", "Pa/m", 1e9, 0.0, inf,
                 "normal penalty k_n (pressure per penetration)", false));
  s.add(real_key("contact.tangential_penalty", "Pa/m", 1e8, 0.0, inf, "axial stick penalty k_t",
                 false));
  s.add(real_key("contact.friction", "-", 0.3, 0.0, 5.0, "belt-roll friction along the roll axis"));

  s.describe_section("solver", "static load stepping / Newton");
  s.add(real_key("solver.tolerance", "-", 1e-8, 0.0, 1e-2,
                 "Newton tolerance, |r| relative to the forces", false));
  s.add(int_key("solver.max_iterations", 40, 1, 10000, "Newton iterations per load step"));
  s.add(int_key("solver.load_steps", 4, 1, 100000, "load steps of each phase"));
  s.add(real_key("solver.tangent_shift", "-", 1e-6, 0.0, 1.0,
                 "pseudo-transient tangent shift mu0 (x mean diagonal)"));
  // Off by default: on the slack belt_span (T = 975 N) the limited path ends in another
  // equilibrium of the frictional contact (sag ratio 0.072 against 0.043, both converged), so it
  // is set where it was measured to change the path only: the trough files (docs/fem.md).
  s.add(real_key("solver.max_increment", "m", 0.0, 0.0, inf,
                 "largest Newton increment |dx|_inf per iteration, a longer step is shortened "
                 "to it (0: no limit)"));
  s.add(string_key("solver.failure_state", std::string("fem_failure_state.csv"), {},
                   "file the state is saved to when Newton fails (empty: none)"));

  s.describe_section("loads", "loads on the belt");
  s.add(vec3_key("loads.gravity", "m/s2", std::vector<double>{0, 0, -9.81}, "gravity"));
}

void declare_roll_keys(io::SceneSchema& s, const std::string& p, double diameter, double length) {
  s.add(real_key(p + ".diameter", "m", diameter, 0.0, 5.0, "roll diameter", false));
  s.add(real_key(p + ".length", "m", length, 0.0, 10.0, "roll length (bearing span)", false));
  s.add(real_key(p + ".edge_radius", "m", 0.005, 0.0, 1.0, "rounding radius of the roll edges",
                 false));
}

fem::BeltMaterial read_belt_material(const io::SceneConfig::View& root) {
  const auto b = root.sub("belt");
  fem::BeltMaterial m;
  m.Ex_Pa = b.real("Ex");
  m.Ey_Pa = b.real("Ey");
  m.Gxy_Pa = b.real("Gxy");
  m.vxy = b.real("vxy");
  m.thickness_m = b.real("thickness");
  m.density_kg_m3 = b.real("density");
  m.Dx_Nm = b.real("Dx");
  m.Dy_Nm = b.real("Dy");
  m.Dxy_Nm = b.real("Dxy");
  m.edge_width_m = b.real("edge_width");
  m.edge_factor = b.real("edge_factor");
  m.kelvin_voigt_time_s = b.real("kelvin_voigt_time");
  m.mass_damping_1_s = b.real("mass_damping");
  if (b.string("bending") == "layers") {
    std::vector<fem::BeltLayer> layers;
    for (const auto& l : b.list("layers"))
      layers.push_back(
          {l.real("thickness"), l.real("Ex"), l.real("Ey"), l.real("Gxy"), l.real("vxy")});
    m.set_bending_from_layers(layers, "belt");
  }
  m.validate("belt");
  if (2 * m.edge_width_m >= b.real("width"))
    throw InputError(
        "belt.edge_width = " + std::to_string(m.edge_width_m) +
        " m: the two edge zones must be narrower than the belt, allowed [0, belt.width/2)");
  return m;
}

fem::RollSize read_roll_size(const io::SceneConfig::View& s) {
  fem::RollSize r{s.real("length"), s.real("diameter"), s.real("edge_radius")};
  if (!(2 * r.edge_radius_m < r.length_m && 2 * r.edge_radius_m < r.diameter_m))
    throw InputError(s.path_of("edge_radius") + " = " + std::to_string(r.edge_radius_m) +
                     " m: allowed (0, min(diameter, length)/2)");
  return r;
}

fem::ContactParameters read_contact(const io::SceneConfig::View& root) {
  const auto c = root.sub("contact");
  return {c.real("normal_penalty"), c.real("tangential_penalty"), c.real("friction")};
}

fem::NewtonOptions read_solver(const io::SceneConfig::View& root) {
  const auto s = root.sub("solver");
  fem::NewtonOptions o;
  o.relative_tolerance = s.real("tolerance");
  o.max_iterations = static_cast<int>(s.integer("max_iterations"));
  o.tangent_shift = s.real("tangent_shift");
  o.max_increment = s.real("max_increment");
  // Absolute, so that the diagnosis names the file wherever the run was started.
  const std::string state = s.string("failure_state");
  o.failure_state_path = state.empty() ? state : std::filesystem::absolute(state).string();
  return o;
}

int elements_along(double length, double h, bool odd) {
  int n = std::max(1, static_cast<int>(std::lround(length / h)));
  if (odd && n % 2 == 0) ++n;
  return n;
}

void check_rolls(const fem::BeltModel& model, const fem::RollContact& contact, double max_gap,
                 const std::string& key) {
  const auto& mesh = model.mesh();
  const double h = mesh.length() / mesh.basis_x().elements();
  const auto gaps = contact.min_gaps(mesh.reference());
  for (size_t r = 0; r < contact.rolls().size(); ++r) {
    const auto& roll = contact.rolls()[r];
    // Three contact points per element along the belt: an element longer than the roll radius
    // leaves the contact patch over a roll to one or two points, and the reaction jumps as the
    // belt deforms (the penalty force lumps onto too few points).
    if (h > roll.radius_m)
      throw InputError(key + " = " + std::to_string(h) +
                       " m is too coarse for the contact with roll '" + roll.name + "' (diameter " +
                       std::to_string(2 * roll.radius_m) + " m): allowed (0, roll radius] = (0, " +
                       std::to_string(roll.radius_m) + "] m");
    const Vec3 c = roll.inner_end + 0.5 * roll.length_m * roll.axis;
    const bool outside_x =
        c.x() + roll.radius_m < mesh.x0() || c.x() - roll.radius_m > mesh.x0() + mesh.length();
    if (outside_x || gaps[r] > max_gap)
      throw InputError("roll '" + roll.name + "' cannot touch the belt: " +
                       (outside_x ? std::string("it lies outside the belt's length")
                                  : "its gap to the belt is " + std::to_string(gaps[r]) +
                                        " m, allowed at most " + std::to_string(max_gap) + " m"));
  }
}

toml::table roll_row(const fem::IdlerRoll& roll) {
  toml::table t;
  t.insert("station", static_cast<int64_t>(roll.station));
  t.insert("roll", static_cast<int64_t>(roll.position));
  t.insert("name", roll.name);
  return t;
}

void record_roll_forces(io::RunRecord& rec, const std::vector<fem::IdlerRoll>& rolls,
                        const std::vector<fem::RollForces>& f) {
  toml::array a;
  for (size_t r = 0; r < rolls.size(); ++r) {
    toml::table t = roll_row(rolls[r]);
    t.insert("normal_N", f[r].normal_N);
    t.insert("bearing_inner_N", f[r].bearing_inner_N);
    t.insert("bearing_outer_N", f[r].bearing_outer_N);
    t.insert("axial_N", f[r].axial_N);
    t.insert("contact_points", static_cast<int64_t>(f[r].contact_points));
    a.push_back(std::move(t));
  }
  rec.set_node(
      "roll_forces", std::move(a),
      {{"normal_N", "N"}, {"bearing_inner_N", "N"}, {"bearing_outer_N", "N"}, {"axial_N", "N"}});
}

void record_belt_shape(io::RunRecord& rec, const fem::BeltModel& model, const Eigen::VectorXd& x) {
  const auto& mesh = model.mesh();
  // The control points only (a periodic belt's last dof, its period, is recorded apart).
  io::Field cp{"final/belt/control_points", static_cast<size_t>(mesh.control_points()), 3,
               std::vector<double>(x.data(), x.data() + 3 * mesh.control_points()), "m"};
  rec.fields.push_back(std::move(cp));
  io::Field surf{"final/belt/nodes", 0, 3, {}, "m"};
  for (double eta : mesh.knot_lines_y())
    for (double xi : mesh.knot_lines_x()) {
      const Vec3 p = mesh.point(x, mesh.sample(xi, eta));
      surf.data.insert(surf.data.end(), {p.x(), p.y(), p.z()});
      ++surf.rows;
    }
  rec.fields.push_back(std::move(surf));
}

BeltSolverCounts BeltSolverCounts::of(fem::NewtonSolver& newton) {
  const auto& t = newton.linear_solver().timings();
  return {newton.total_iterations(),
          t.cholmod_factorisations,
          t.umfpack_factorisations,
          t.cholmod_not_positive_definite,
          t.factorise_s,
          t.analyse_s};
}

BeltSolverCounts BeltSolverCounts::operator+(const BeltSolverCounts& o) const {
  return {newton_iterations + o.newton_iterations,
          cholmod_factorisations + o.cholmod_factorisations,
          umfpack_factorisations + o.umfpack_factorisations,
          cholmod_not_positive_definite + o.cholmod_not_positive_definite,
          factorise_s + o.factorise_s,
          analyse_s + o.analyse_s};
}

BeltSolverCounts BeltSolverCounts::operator-(const BeltSolverCounts& o) const {
  return *this + BeltSolverCounts{-o.newton_iterations,
                                  -o.cholmod_factorisations,
                                  -o.umfpack_factorisations,
                                  -o.cholmod_not_positive_definite,
                                  -o.factorise_s,
                                  -o.analyse_s};
}

void CarriedSolverCounts::fields(io::BinaryWriter& w) const {
  w(BeltSolverCounts::of(newton) + earlier);
}

void CarriedSolverCounts::fields(io::BinaryReader& r) {
  earlier = r.get<BeltSolverCounts>() - BeltSolverCounts::of(newton);
}

void RollFrictionHistory::fields(io::BinaryWriter& w) const {
  const auto friction = contact.committed_state();
  w(friction.slip);
  w(friction.positions);
  w(friction.tangents);
  w(friction.period);
}

void RollFrictionHistory::fields(io::BinaryReader& r) {
  fem::RollContact::CommittedState friction;
  r(friction.slip);
  r(friction.positions);
  r(friction.tangents);
  r(friction.period);
  const auto here = contact.committed_state();
  if (friction.slip.size() != here.slip.size() ||
      friction.positions.size() != here.positions.size() ||
      friction.tangents.size() != here.positions.size())
    r.fail("the roll contact's friction history does not fit the scene's rolls");
  contact.restore_committed_state(std::move(friction));
}

void record_solver_stats(io::RunRecord& rec, fem::NewtonSolver& newton,
                         const BeltSolverCounts& earlier) {
  const BeltSolverCounts c = BeltSolverCounts::of(newton) + earlier;
  rec.set("newton_iterations", c.newton_iterations);
  rec.set("cholmod_factorisations", c.cholmod_factorisations);
  rec.set("umfpack_factorisations", c.umfpack_factorisations);
  // A symmetric matrix (symmetric_iteration_matrix, a frictionless tangent) goes to UMFPACK when
  // CHOLMOD finds it not positive definite (compressed belt regions, contact opening): counted,
  // so that the switch, and its cost, are visible.
  rec.set("cholmod_not_positive_definite", c.cholmod_not_positive_definite);
  rec.set("factorise_time_s", c.factorise_s, "s");
  rec.set("analyse_time_s", c.analyse_s, "s");
}

void record_belt_run_end(io::RunRecord& rec, const fem::BeltModel& model, const Eigen::VectorXd& x,
                         fem::NewtonSolver& newton, std::chrono::steady_clock::time_point start,
                         const BeltSolverCounts& earlier, double earlier_wall_time_s) {
  record_belt_shape(rec, model, x);
  record_solver_stats(rec, newton, earlier);
  rec.set("dofs", static_cast<long long>(model.dofs()));
  record_wall_time(rec, start, earlier_wall_time_s);
}

Vec3 total_roll_force(const std::vector<fem::RollForces>& forces) {
  Vec3 total = Vec3::Zero();
  for (const auto& f : forces) total += f.total;
  return total;
}

}  // namespace beltlab::fullmodel

namespace beltlab::fullmodel {

SpanSag measure_sag(const fem::BeltModel& model, const Eigen::VectorXd& x,
                    const std::vector<double>& sx, double eta) {
  const auto& mesh = model.mesh();
  auto z_at = [&](double xi) { return mesh.point(x, mesh.sample(xi, eta)).z(); };
  SpanSag out;
  for (size_t k = 0; k + 1 < sx.size(); ++k) {
    const double a = sx[k], b = sx[k + 1], za = z_at(a), zb = z_at(b);
    double best = 0, pos = 0.5;
    for (int i = 1; i < 200; ++i) {
      const double t = i / 200.0, sag = za + t * (zb - za) - z_at(a + t * (b - a));
      if (sag > best) best = sag, pos = t;
    }
    out.per_span_m.push_back(best);
    if (best > out.sag_max_m) {
      out.sag_max_m = best;
      out.position_over_span = pos;
      out.span = static_cast<int>(k);
    }
  }
  return out;
}

}  // namespace beltlab::fullmodel

namespace beltlab::fullmodel {

Eigen::VectorXd hold_and_pull_ends(fem::BeltProblem& prob, double force) {
  const auto& mesh = prob.model().mesh();
  if (mesh.periodic_x())
    throw std::logic_error("hold_and_pull_ends: a periodic belt has no ends (hold_periodic_belt)");
  for (int j = 0; j < mesh.ny(); ++j) prob.fix(mesh.cp(0, j), 0);
  prob.fix(mesh.cp(0, mesh.ny() / 2), 1);
  return prob.model().end_line_load(1, Vec3(force / mesh.width(), 0, 0));
}

Eigen::VectorXd hold_periodic_belt(fem::BeltProblem& prob, fem::RollContact& contact, double force,
                                   double x_hold) {
  const auto& mesh = prob.model().mesh();
  const auto g = mesh.basis_x().greville();
  int column = 0;
  for (int i = 1; i < mesh.nx(); ++i)
    if (std::abs(g[i] - x_hold) < std::abs(g[column] - x_hold)) column = i;
  const int held = mesh.cp(column, mesh.ny() / 2);
  prob.fix(held, 0);
  prob.fix(held, 1);
  // The belt stretches about the held point; stations scaling about another point would slide
  // past the belt by (x_held - origin)(P/L - 1).
  contact.set_period_origin(mesh.reference()[3 * held]);
  return prob.model().period_load(force);
}

int periodic_elements_along(int spans, double spacing, double h, int degree) {
  // Greville abscissae of a uniform periodic basis: element midpoints for even degree, knots
  // for odd degree.
  int n = elements_along(spacing, h);
  if ((n % 2 == 0) == (degree % 2 == 0)) ++n;
  return spans * n;
}

double initial_penetration(const fem::BeltModel& model, const std::vector<fem::IdlerRoll>& rolls) {
  // Gauss points lie at least (1 - 0.7746) h/2 = 0.113 h from a knot (3-point rule); twice
  // the gap there is enough for every roll.
  const auto& m = model.mesh();
  const double h = m.length() / m.basis_x().elements(), dx = 0.1127 * h;
  double R = INFINITY;
  for (const auto& r : rolls) R = std::min(R, r.radius_m);
  return 2.0 * dx * dx / (2.0 * R);
}

double effective_tension(const fem::BeltModel& model, double T) {
  const double v = model.belt_speed();
  return T - model.material().mass_per_area() * model.mesh().width() * v * v;
}

}  // namespace beltlab::fullmodel

namespace beltlab::fullmodel {

double unstretched_period(const fem::BeltMaterial& m, double B, double T, double period) {
  // Newton on g(lambda) = lambda (lambda^2 - 1)/2 - T/(Ex t B), monotone for lambda > 1/sqrt(3).
  const double e = T / (m.Ex_Pa * m.thickness_m * B);
  double lambda = 1.0 + e;
  for (int it = 0; it < 50; ++it) {
    const double g = 0.5 * lambda * (lambda * lambda - 1.0) - e, dg = 1.5 * lambda * lambda - 0.5;
    lambda -= g / dg;
    if (std::abs(g) < 1e-15) break;
  }
  return period / lambda;
}

void declare_periodic_key(io::SceneSchema& s, const std::string& section, bool dflt) {
  s.add(io::bool_key(section + ".periodic", dflt,
                     "belt periodic in x: the stations' extent is the period and the last "
                     "station is the first one's image (docs/fem.md); false: the belt ends are "
                     "held on the first and last station"));
}

void record_period(io::RunRecord& rec, const fem::BeltModel& model, const Eigen::VectorXd& x) {
  const auto& mesh = model.mesh();
  if (!mesh.periodic_x()) return;
  rec.set("period_m", mesh.period(x), "m");
  rec.set("period_stretch", mesh.period(x) / mesh.length() - 1.0, "-");
}

}  // namespace beltlab::fullmodel
