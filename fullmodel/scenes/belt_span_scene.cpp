#include "builtin_scenes.hpp"

#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "fem_scene_support.hpp"
#include "static_stages.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "A flat belt pretensioned over flat idler rolls, loaded by its weight and a uniform line "
    "load (Eulerian view at belt.speed); sag of each span against the string formula "
    "q lT^2/(8 (T - m' v^2)) and the roll reactions.";

void declare_results(io::ResultSchema& r) {
  r.add("sag_max_m", "m", "largest sag of the belt's centre line below the rolls' top");
  r.add("sag_ratio", "-", "sag_max_m / lT");
  r.add("sag_position_x_over_lT", "-", "position of the largest sag in the span");
  r.add("sag_din_m", "m", "DIN 22101 sag (q lT^2 / 8 T) of the same span");
  r.add("sag_relative_to_din", "-", "sag_max_m / sag_din_m");
  r.add("effective_tension_N", "N", "T - m' v^2");
  r.add("roll_reaction_sum_N", "N", "vertical roll reactions");
  r.add("equilibrium_error", "-", "|roll reactions - weight - load| / (weight + load)");
}

void declare_keys(io::SceneSchema& s) {
  declare_fem_keys(s);
  s.describe_section("span", "the belt span");
  s.add(io::int_key("span.spans", 3, 1, 100, "number of spans (stations = spans + 1)"));
  s.add(io::real_key("span.idler_spacing", "m", 1.0, 0.0, 100.0, "station spacing lT", false));
  declare_periodic_key(s, "span", false);
  s.add(io::real_key("span.pretension", "N", 10000.0, 0.0, 1e8,
                     "belt tension T (at the ends or through the periodic coupling)", false));
  s.add(io::real_key("span.load", "N/m", 0.0, 0.0, 1e6,
                     "uniform load per belt length (bulk), spread over the width"));
  declare_roll_keys(s, "span.roll", 0.108, 1.0);
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  const auto sp = root.sub("span");
  const fem::BeltMaterial mat = read_belt_material(root);
  const double B = root.sub("belt").real("width"), lT = sp.real("idler_spacing");
  const int spans = static_cast<int>(sp.integer("spans"));
  const fem::RollSize roll = read_roll_size(sp.sub("roll"));
  if (roll.length_m < B)
    rec.warn("span.roll.length is shorter than the belt width: the belt edges overhang the rolls");

  // Periodic: the spans are the period, the station at x = spans lT is the one at 0's image
  // (not modelled again); the stress-free period is shortened by the pretension's stretch so
  // that the stations, which scale with the period, end at the spacing lT.
  const bool periodic = sp.boolean("periodic");
  const double T = sp.real("pretension");
  fem::StripSpec spec;
  spec.periodic_x = periodic;
  spec.length_m = periodic ? unstretched_period(mat, B, T, spans * lT) : spans * lT;
  const double spacing = periodic ? spec.length_m / spans : lT;  // reference spacing
  spec.width_m = B;
  const double h = root.sub("mesh").real("element_length");
  spec.degree = static_cast<int>(root.sub("mesh").integer("degree"));
  spec.elements_x = periodic ? periodic_elements_along(spans, spacing, h, spec.degree)
                             : elements_along(spec.length_m, h);
  spec.elements_y = elements_along(B, root.sub("mesh").real("element_width"), true);
  const fem::BeltModel model(fem::BeltMesh(spec), mat, root.sub("belt").real("speed"));

  std::vector<fem::IdlerRoll> rolls;
  std::vector<double> station_x;
  for (int k = 0; k <= spans; ++k) {
    station_x.push_back(k * spacing);
    if (!periodic || k < spans)
      for (auto& r : fem::flat_station(k, k * spacing, roll)) rolls.push_back(r);
  }
  fem::RollContact contact(model, rolls, read_contact(root));
  check_rolls(model, contact, 0.05, "mesh.element_length");

  fem::BeltProblem prob(model);
  prob.contributions.push_back(&contact);
  const double Teff = effective_tension(model, T);
  if (!(Teff > 0))
    throw InputError("span.pretension = " + std::to_string(T) +
                     " N is below m' v^2 = " + std::to_string(T - Teff) +
                     " N at belt.speed: the effective tension T - m' v^2 "
                     "must be positive (allowed T > m' v^2)");
  // Periodic: held at mid-span of the first span, a mirror plane of the stations.
  const Eigen::VectorXd pull = periodic ? hold_periodic_belt(prob, contact, Teff, 0.5 * spacing)
                                        : hold_and_pull_ends(prob, Teff);
  const Vec3 g = root.sub("loads").vec3("gravity");
  const double q_load = sp.real("load");
  const Eigen::VectorXd weight =
      model.gravity_load(g) + model.traction_load(Vec3(0, 0, -q_load / B));

  // Start: flat, its lower surface on the roll tops (z = 0), pressed into them by
  // initial_penetration so that contact (and with it a non-singular tangent) exists at once.
  Eigen::VectorXd x = model.mesh().reference();
  for (int i = 0; i < model.mesh().control_points(); ++i)
    x[3 * i + 2] += 0.5 * mat.thickness_m - initial_penetration(model, rolls);
  fem::NewtonSolver newton(read_solver(root));
  const int steps = static_cast<int>(root.sub("solver").integer("load_steps"));
  ctx.progress().begin("belt_span");
  StaticStages forming(prob, newton, x, ctx, &rec);
  forming.keep_history(contact);
  forming.add_ramp(
      "pretension", steps, [&] { prob.dead_load = pull; },
      [&](double l) { ctx.progress().update(0.5 * l, "pretension"); });
  forming.add_ramp(
      "belt weight and load", steps,
      [&] {
        prob.base_load = pull;
        prob.dead_load = weight;
      },
      [&](double l) { ctx.progress().update(0.5 + 0.5 * l, "belt weight and load"); });
  forming.run();

  const auto sag = measure_sag(model, x, station_x, 0.5 * B);
  const double m_belt = mat.mass_per_area() * B;  // kg/m
  const double q = m_belt * std::abs(g.z()) + q_load;
  const double sag_din = q * lT * lT / (8 * Teff);
  rec.set("sag_max_m", sag.sag_max_m, "m");
  rec.set("sag_ratio", sag.sag_max_m / lT, "-");
  rec.set("sag_position_x_over_lT", sag.position_over_span, "-");
  rec.set("sag_span", static_cast<long long>(sag.span));
  rec.set("sag_din_m", sag_din, "m");
  rec.set("sag_relative_to_din", sag.sag_max_m / sag_din, "-");
  rec.set("effective_tension_N", Teff, "N");
  const auto forces = contact.roll_forces(x);
  record_roll_forces(rec, rolls, forces);
  const Vec3 total = total_roll_force(forces);
  const double applied = -weight.sum() / 1.0;  // only z components are non-zero
  rec.set("roll_reaction_sum_N", -total.z(), "N");
  rec.set("weight_plus_load_N", applied, "N");
  rec.set("equilibrium_error", std::abs(-total.z() - applied) / applied, "-");
  record_period(rec, model, x);
  record_belt_run_end(rec, model, x, newton, t_start, forming.earlier_counts(),
                      ctx.checkpoints().earlier_wall_time_s());
  ctx.progress().finish();
}

}  // namespace

SceneDefinition belt_span_scene() {
  // Its solver steps are the forming's converged load increments (StaticStages).
  return {"belt_span", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
