// Modified Newton (NewtonOptions::reuse_factorisation, docs/fem.md): the chord iteration that
// reuses a factorisation over iterations and dynamic steps must converge to the same solution as
// full Newton, since both stop on the same true residual. The case: a pretensioned periodic belt
// on two frictionless rolls, shaken vertically at 40 Hz so that it lifts off and lands on them
// (the contact set changes within the steps), integrated by generalised-alpha at rho_inf = 0.8.
// Not covered here: the unsymmetric tangent of sliding roll friction with
// symmetric_iteration_matrix (a sideways-shaken belt with friction 0.5 stalled full Newton itself
// at this step); that path is compared against full Newton on the trough (bench/RESULTS.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "fem_test_support.hpp"
#include "fullmodel/fem/generalized_alpha.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "fullmodel/fem/roll_contact.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {

struct Run {
  std::vector<Eigen::VectorXd> states;  // after each dynamic step
  std::vector<double> reactions;        // z reaction of roll 0 after each step, N
  long long factorisations = 0, iterations = 0, lifted_steps = 0;
};

Run shaken_belt(const NewtonOptions& dynamic_options, int steps) {
  StripSpec spec = test::strip(1.0, 0.4, 20, 4);
  spec.periodic_x = true;
  BeltMaterial mat = test::material(5.0, 3.0, 1.0, 0.3, 6.3e8, 0.01, 1150.0);
  mat.Ey_Pa = 2e8;
  mat.Gxy_Pa = 3e7;
  mat.kelvin_voigt_time_s = 0.002;
  BeltModel model(BeltMesh(spec), mat);
  const auto& mesh = model.mesh();
  RollSize size{0.5, 0.108, 0.005};
  std::vector<IdlerRoll> rolls = flat_station(0, 0.0, size);
  rolls.push_back(flat_station(1, 0.5, size)[0]);
  ContactParameters cp;  // frictionless
  RollContact contact(model, rolls, cp);
  BeltProblem prob(model);
  prob.contributions.push_back(&contact);
  // Held in x and y at a quarter span (the station scaling about it).
  const auto g = mesh.basis_x().greville();
  int column = 0;
  while (g[column] < 0.25) ++column;
  const int held = mesh.cp(column, mesh.ny() / 2);
  prob.fix(held, 0);
  prob.fix(held, 1);
  contact.set_period_origin(g[column]);
  Eigen::VectorXd x = mesh.reference();
  for (int c = 0; c < mesh.control_points(); ++c) x[3 * c + 2] += 0.005 - 2e-4;
  NewtonOptions static_options;
  static_options.tangent_shift = 1e-6;  // as the scenes: the weightless belt floats on the rolls
  NewtonSolver newton(static_options);
  prob.dead_load = model.period_load(5000.0);
  prob.solve_static(newton, x, 1, "pretension");
  prob.base_load = prob.dead_load;
  // Weight plus 500 N/m2 of load (about 70 N on the rolls).
  prob.dead_load = model.gravity_load(Vec3(0, 0, -9.81)) + model.traction_load(Vec3(0, 0, -500));
  prob.solve_static(newton, x, 2, "load");
  prob.base_load += prob.dead_load;
  // Vertical: +-1000 N/m2 at 40 Hz through the load factor, twice the static load, so that the
  // belt lifts off the rolls in every period.
  prob.dead_load = model.traction_load(Vec3(0, 0, 1000.0));
  GeneralizedAlpha belt(prob, 0.8);
  belt.start(x, Eigen::VectorXd::Zero(x.size()));
  NewtonSolver dynamic(dynamic_options);
  Run out;
  const double dt = 2e-4;
  for (int k = 1; k <= steps; ++k) {
    const auto rep = belt.step(dynamic, dt, std::sin(2 * M_PI * 40.0 * k * dt));
    out.factorisations += rep.factorisations;
    out.iterations += rep.iterations;
    out.states.push_back(belt.position());
    const auto f = contact.roll_forces(belt.position());
    out.reactions.push_back(-f[0].total.z());
    if (f[0].contact_points == 0) ++out.lifted_steps;
  }
  return out;
}

struct Difference {
  double x = 0, reaction = 0;
};
/// Largest difference over the steps, relative to the largest displacement from the start and to
/// the largest reaction.
Difference difference(const Run& a, const Run& b) {
  Difference d;
  double disp = 0, reaction = 0;
  for (size_t k = 0; k < a.states.size(); ++k) {
    d.x = std::max(d.x, (a.states[k] - b.states[k]).lpNorm<Eigen::Infinity>());
    disp = std::max(disp, (a.states[k] - a.states.front()).lpNorm<Eigen::Infinity>());
    d.reaction = std::max(d.reaction, std::abs(a.reactions[k] - b.reactions[k]));
    reaction = std::max(reaction, std::abs(a.reactions[k]));
  }
  d.x /= disp;
  d.reaction /= reaction;
  return d;
}

}  // namespace

TEST_CASE("modified Newton: same dynamic solution as full Newton, belt lifting off its rolls",
          "[fem][newton]") {
  const int steps = 63;  // half a period of the shaking: lift-off and landing
  NewtonOptions full;
  full.tangent_shift = 1e-6;
  // Room for the steps where the contact set changes (lift-off, landing).
  full.max_iterations = 200;
  const Run reference = shaken_belt(full, steps);
  // The belt must leave the rolls and land again (a changing contact set).
  REQUIRE(reference.lifted_steps > 5);

  NewtonOptions chord = full;
  chord.reuse_factorisation = true;
  chord.reuse_contraction = 0.25;
  const Run modified = shaken_belt(chord, steps);

  // A symmetric tangent here: the symmetric iteration matrix must change nothing.
  chord.symmetric_iteration_matrix = true;
  const Run symmetric = shaken_belt(chord, steps);

  const auto dm = difference(reference, modified), ds = difference(reference, symmetric);
  std::printf(
      "modified Newton, %d steps: factorisations full %lld, modified %lld, symmetric %lld; "
      "iterations %lld / %lld / %lld; steps off roll 0 %lld; max |dx| / max displacement %.2e / "
      "%.2e, reaction %.2e / %.2e\n",
      steps, reference.factorisations, modified.factorisations, symmetric.factorisations,
      reference.iterations, modified.iterations, symmetric.iterations, reference.lifted_steps, dm.x,
      ds.x, dm.reaction, ds.reaction);
  // Both iterations stop at |r| <= 1e-9 of the step's force scale (NewtonOptions default), so
  // each step's solutions differ by about that fraction of a displacement; over the steps the
  // difference is carried on by the (dissipative) integrator, not amplified. 1e-5 of the
  // displacement and of the reaction leaves a margin of ~1e3 over that level and is far below any
  // physical effect (the time-integration error is ~1e-3).
  CHECK(dm.x < 1e-5);
  CHECK(ds.x < 1e-5);
  CHECK(dm.reaction < 1e-5);
  CHECK(ds.reaction < 1e-5);
  // The point of it: far fewer factorisations than steps.
  CHECK(modified.factorisations < reference.factorisations / 4);
  CHECK(symmetric.factorisations < reference.factorisations / 4);
}

TEST_CASE("modified Newton: options are checked", "[fem][newton]") {
  NewtonOptions o;
  std::string why;
  CHECK(o.IsValid(&why));
  o.reuse_contraction = 1.0;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("reuse_contraction") != std::string::npos);
  o = NewtonOptions{};
  o.reuse_max_solves = -1;
  CHECK_FALSE(o.IsValid(&why));
  o = NewtonOptions{};
  // The symmetric approximation alone would be a silent change of full Newton: refused.
  o.symmetric_iteration_matrix = true;
  CHECK_FALSE(o.IsValid(&why));
  o.reuse_factorisation = true;
  CHECK(o.IsValid(&why));
}
