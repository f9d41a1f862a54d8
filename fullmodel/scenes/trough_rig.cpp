#include "trough_rig.hpp"

#include <algorithm>
#include <cmath>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "fullmodel/fem/bending_continuation.hpp"

namespace beltlab::fullmodel {

void declare_trough_keys(io::SceneSchema& s) {
  declare_fem_keys(s);
  s.describe_section("trough", "the troughed idler stations");
  s.add(io::int_key("trough.stations", 3, 2, 100,
                    "number of stations (belt length (stations-1) lT)"));
  declare_periodic_key(s, "trough", true);
  conveyor::add_design_key(s, "trough.idler_spacing");
  conveyor::add_design_key(s, "trough.troughing_angle");
  conveyor::add_design_key(s, "trough.roll_gap");
  conveyor::add_design_key(s, "trough.pretension");
  for (const char* k : {"trough.roll.diameter", "trough.roll.length", "trough.roll.edge_radius"})
    conveyor::add_design_key(s, k);
}

fem::TroughedStation trough_station(const io::SceneConfig::View& root) {
  const auto tr = root.sub("trough");
  fem::TroughedStation station;
  station.troughing_angle_rad = tr.real("troughing_angle") * M_PI / 180.0;
  station.roll = read_roll_size(tr.sub("roll"));
  station.gap_m = tr.real("roll_gap");
  return station;
}

fem::StripSpec trough_strip_spec(const io::SceneConfig::View& root) {
  const auto tr = root.sub("trough");
  const fem::BeltMaterial mat = read_belt_material(root);
  const double B = root.sub("belt").real("width"), lT = tr.real("idler_spacing");
  const int nst = static_cast<int>(tr.integer("stations"));
  const bool periodic = tr.boolean("periodic");
  fem::StripSpec spec;
  spec.periodic_x = periodic;
  spec.length_m =
      periodic ? unstretched_period(mat, B, tr.real("pretension"), (nst - 1) * lT) : (nst - 1) * lT;
  const double spacing = periodic ? spec.length_m / (nst - 1) : lT;  // reference spacing
  spec.width_m = B;
  const double h = root.sub("mesh").real("element_length");
  spec.degree = static_cast<int>(root.sub("mesh").integer("degree"));
  spec.elements_x = periodic ? periodic_elements_along(nst - 1, spacing, h, spec.degree)
                             : elements_along(spec.length_m, h);
  spec.elements_y = elements_along(B, root.sub("mesh").real("element_width"), true);
  return spec;
}

std::unique_ptr<TroughRig> build_trough_rig(const io::SceneConfig::View& root) {
  auto rig = std::make_unique<TroughRig>();
  const auto tr = root.sub("trough");
  const fem::BeltMaterial mat = read_belt_material(root);
  const double B = root.sub("belt").real("width"), lT = tr.real("idler_spacing");
  const int nst = static_cast<int>(tr.integer("stations"));
  fem::TroughedStation& station = rig->station;
  station = trough_station(root);
  const double reach = station.roll.length_m * 2 + 2 * station.gap_m + station.roll.length_m;
  if (B > reach)
    throw InputError("belt.width = " + std::to_string(B) +
                     " m is wider than the station's three "
                     "rolls (" +
                     std::to_string(reach) +
                     " m): the belt edges would hang free; "
                     "allowed at most 3 trough.roll.length + 2 trough.roll_gap");
  if (B < station.roll.length_m)
    throw InputError("belt.width = " + std::to_string(B) +
                     " m: the belt must be wider than the "
                     "centre roll (trough.roll.length), allowed (roll length, 3 roll lengths]");

  if (0.5 * B <= 0.5 * station.roll.length_m + station.gap_m)
    throw InputError(
        "rolls 'left' and 'right' of each station cannot touch the belt: the belt's "
        "half width " +
        std::to_string(0.5 * B) + " m ends before the wing rolls start at " +
        std::to_string(0.5 * station.roll.length_m + station.gap_m) +
        " m (trough.roll_gap, trough.roll.length); allowed belt.width > roll length + 2 gap");
  // Periodic (seed 001): the belt section (stations-1) lT is the period; the last station is the
  // first one's image, so stations 0 .. stations-2 are modelled, the one at 0 carrying the belt
  // on both sides of the seam. The stress-free period is shortened by the pretension's stretch
  // so that the stations (which scale with the period) end at the spacing lT.
  const bool periodic = tr.boolean("periodic");
  const int modelled = periodic ? nst - 1 : nst;
  rig->width_m = B;
  rig->idler_spacing_m = lT;
  rig->stations = nst;
  rig->modelled = modelled;
  rig->measured = std::min(nst / 2, modelled - 1);
  rig->periodic = periodic;
  const double T = tr.real("pretension");
  const fem::StripSpec spec = trough_strip_spec(root);
  const double spacing = periodic ? spec.length_m / (nst - 1) : lT;  // reference spacing
  rig->spacing_m = spacing;
  rig->model =
      std::make_unique<fem::BeltModel>(fem::BeltMesh(spec), mat, root.sub("belt").real("speed"));
  const fem::BeltModel& model = *rig->model;
  auto& rolls = rig->rolls;
  auto& station_x = rig->station_x;
  for (int k = 0; k < nst; ++k) {
    station_x.push_back(k * spacing);
    if (k < modelled)
      for (auto& r : station.rolls(k, k * spacing)) rolls.push_back(r);
  }
  rig->contact = std::make_unique<fem::RollContact>(model, rolls, read_contact(root));
  fem::RollContact& contact = *rig->contact;
  check_rolls(model, contact, 0.05, "mesh.element_length");

  rig->problem = std::make_unique<fem::BeltProblem>(model);
  fem::BeltProblem& prob = *rig->problem;
  prob.contributions.push_back(&contact);
  const double Teff = effective_tension(model, T);
  if (!(Teff > 0))
    throw InputError("trough.pretension = " + std::to_string(T) + " N is not above m' v^2 = " +
                     std::to_string(T - Teff) + " N (allowed T > m' v^2 at belt.speed)");
  // Periodic: held at mid-span of the first span, a mirror plane of the stations.
  rig->pull = periodic ? hold_periodic_belt(prob, contact, Teff, 0.5 * spacing)
                       : hold_and_pull_ends(prob, Teff);
  rig->weight = model.gravity_load(root.sub("loads").vec3("gravity"));
  // Step a: the flat (stress-free) belt pre-deformed to the troughing geometry, as seed 001
  // does, and pressed onto the rolls by the initial penetration so that every roll has contact
  // (steps b-c). Its transverse bending stiffness then opens the trough between stations.
  rig->x = model.mesh().shaped(station.cross_section(B, mat.thickness_m));
  const double pen = initial_penetration(model, rolls);
  for (int i = 0; i < model.mesh().control_points(); ++i) rig->x[3 * i + 2] -= pen;

  return rig;
}

void form_trough(TroughRig& rig, fem::NewtonSolver& newton, int steps, RunContext& ctx,
                 io::RunRecord& rec, double p0, double p1) {
  StaticStages stages(*rig.problem, newton, rig.x, ctx, nullptr);
  add_trough_forming(rig, stages, steps, ctx, rec, p0, p1);
  stages.run();
}

void add_trough_forming(TroughRig& rig, StaticStages& stages, int steps, RunContext& ctx,
                        io::RunRecord& rec, double p0, double p1) {
  auto& prob = *rig.problem;
  stages.keep_history(*rig.contact);
  auto& series = rec.add_series("steps",
                                {"load_factor_weight", "load_factor_pretension", "sag_max_m",
                                 "middle_normal_N", "side_normal_N"},
                                {"-", "-", "m", "N", "N"});
  // The stages run after this function returns: what they capture must outlive it.
  auto sample = [&rig, &series](double lw, double lp) {
    const int mid = rig.measured;
    const auto s = measure_sag(*rig.model, rig.x, rig.station_x, 0.5 * rig.width_m);
    const auto f = rig.contact->roll_forces(rig.x);
    series.append({lw, lp, s.sag_max_m, f[3 * mid + 1].normal_N,
                   0.5 * (f[3 * mid].normal_N + f[3 * mid + 2].normal_N)});
  };
  // Where load stepping fails (a transversely stiff belt, fem/bending_continuation.hpp), the
  // ramp is finished by continuation in the bending stiffness. Only then: a ramp that load
  // stepping finishes takes the same path as without the fallback.
  const auto fallback = [&rig](std::string label) -> StaticStages::RampFallback {
    return [&rig, label](fem::NewtonSolver& newton, Eigen::VectorXd& x, fem::LoadRamp& ramp,
                         const fem::NewtonFailure& failure) {
      try {
        fem::finish_ramp_by_bending_continuation(*rig.problem, *rig.model, newton, x, ramp, label);
      } catch (const fem::NewtonFailure& again) {
        throw fem::NewtonFailure(
            std::string(failure.what()) +
                "; the continuation in the bending stiffness failed too: " + again.what(),
            failure.report());
      }
    };
  };
  // Steps a-c: belt weight with the roll contacts; a small pretension (1 %) keeps the ends
  // from folding while the weight comes on.
  stages.add_ramp(
      "belt weight (steps a-c)", steps,
      [&rig, &prob] {
        prob.base_load = 0.01 * rig.pull;
        prob.dead_load = rig.weight;
      },
      [sample, &ctx, p0, p1](double l) {
        sample(l, 0.01);
        ctx.progress().update(p0 + 0.5 * (p1 - p0) * l, "weight");
      },
      fallback("belt weight (steps a-c)"));
  // Step d: pretension.
  stages.add_ramp(
      "pretension (step d)", steps,
      [&rig, &prob] {
        prob.base_load = rig.weight + 0.01 * rig.pull;
        prob.dead_load = 0.99 * rig.pull;
      },
      [sample, &ctx, p0, p1](double l) {
        sample(1.0, 0.01 + 0.99 * l);
        ctx.progress().update(p0 + (0.5 + 0.5 * l) * (p1 - p0), "pretension");
      },
      fallback("pretension (step d)"));
}

double load_ratio(const TroughRig& rig, const std::vector<fem::RollForces>& f) {
  const int mid = rig.measured;
  const double side = 0.5 * (f[3 * mid].normal_N + f[3 * mid + 2].normal_N);
  return side > 0 ? f[3 * mid + 1].normal_N / side : 0.0;
}

void record_trough_state(const TroughRig& rig, const Eigen::VectorXd& x, io::RunRecord& rec) {
  const auto sag = measure_sag(*rig.model, x, rig.station_x, 0.5 * rig.width_m);
  rec.set("sag_max_m", sag.sag_max_m, "m");
  rec.set("sag_ratio", sag.sag_max_m / rig.idler_spacing_m, "-");
  rec.set("sag_position_x_over_lT", sag.position_over_span, "-");
  const auto forces = rig.contact->roll_forces(x);
  record_roll_forces(rec, rig.rolls, forces);
  rec.set("load_ratio", load_ratio(rig, forces), "-");
}

}  // namespace beltlab::fullmodel
