#include "pipe_rig.hpp"

#include <chrono>
#include <cmath>

#include "core/error.hpp"

namespace beltlab::fullmodel {

void declare_pipe_keys(io::SceneSchema& s, const std::vector<std::string>& cases,
                       const std::string& case_help) {
  declare_fem_keys(s);
  s.describe_section("pipe", "the pipe conveyor section");
  s.add(io::string_key("pipe.case", cases.front(), cases, case_help));
  s.add(io::real_key("pipe.diameter", "m", 0.2, 0.0, 2.0,
                     "pipe diameter (circle touched by the rolls)", false));
  s.add(io::int_key("pipe.panels", 3, 1, 100, "number of 6-roll panels"));
  s.add(io::real_key("pipe.panel_spacing", "m", 1.2, 0.0, 100.0, "panel spacing", false));
  s.add(io::real_key("pipe.stagger", "m", 0.15, 0.0, 10.0,
                     "x offset of the panel's two planes of rolls"));
  s.add(io::real_key("pipe.rotation_angle", "deg", 0.0, -360.0, 360.0,
                     "pipe rotation: overlap position from the top, about +x"));
  s.add(io::real_key("pipe.pretension", "N", 10000.0, 0.0, 1e8, "belt tension T", false));
  s.add(io::real_key("pipe.clearance", "m", 0.002, 0.0, 0.1,
                     "radial clearance of the formed belt inside the rolls before release"));
  s.add(io::bool_key("pipe.self_contact", false,
                     "contact of the overlapping belt layers (frictionless penalty with "
                     "contact.normal_penalty, docs/fem.md); off: they may pass through each "
                     "other"));
  declare_roll_keys(s, "pipe.roll", 0.108, 0.15);
}

void declare_pipe_results(io::ResultSchema& r) {
  r.add("middle_panel_normal_sum_N", "N", "sum of the middle panel's six roll normal forces");
  r.add("overlap_m", "m", "overlap of the belt edges");
  r.add("roll_reaction_sum_z_N", "N", "vertical roll reactions");
  r.add("belt_weight_N", "N", "the belt's weight");
}

std::unique_ptr<PipeRig> build_pipe_rig(const io::SceneConfig::View& root) {
  auto rig = std::make_unique<PipeRig>();
  const auto pp = root.sub("pipe");
  const fem::BeltMaterial mat = read_belt_material(root);
  const double W = root.sub("belt").real("width"), D = pp.real("diameter");
  const double t = mat.thickness_m;
  const double r_mid = 0.5 * D - 0.5 * t - pp.real("clearance");
  if (!(r_mid > 0))
    throw InputError("pipe.diameter = " + std::to_string(D) +
                     " m is too small for the belt "
                     "thickness and pipe.clearance: allowed diameter > thickness + 2 clearance");
  if (W / r_mid <= 2 * M_PI)
    throw InputError("belt.width = " + std::to_string(W) + " m does not close a pipe of diameter " +
                     std::to_string(D) + " m (circumference " + std::to_string(2 * M_PI * r_mid) +
                     " m at the mid-surface): allowed belt.width > pi (pipe.diameter - thickness)");
  rig->width_m = W;
  rig->mid_radius_m = r_mid;
  rig->panels = static_cast<int>(pp.integer("panels"));
  rig->measured = rig->panels / 2;
  rig->panel_spacing_m = pp.real("panel_spacing");
  fem::PipePanel& panel = rig->panel;
  panel.pipe_diameter_m = D;
  panel.roll = read_roll_size(pp.sub("roll"));
  panel.stagger_m = pp.real("stagger");
  panel.axis_z_m = 0.0;
  if (panel.stagger_m >= rig->panel_spacing_m)
    throw InputError("pipe.stagger must be below pipe.panel_spacing; allowed [0, panel_spacing)");

  fem::StripSpec spec;
  spec.length_m = rig->panels * rig->panel_spacing_m;
  spec.width_m = W;
  spec.elements_x = elements_along(spec.length_m, root.sub("mesh").real("element_length"));
  spec.elements_y = elements_along(W, root.sub("mesh").real("element_width"), true);
  spec.degree = static_cast<int>(root.sub("mesh").integer("degree"));
  fem::BeltMesh belt_mesh(spec);
  // The overlap: the layer along the upper edge (eta = W) lies inside the one along the lower
  // edge, one turn 2 pi r_mid further across the belt. The zones reach beyond the overlap by a
  // quarter of it or one element across, so that a point still touching after the pipe opens
  // onto the rolls (r grows by the clearance) stays inside them.
  const double overlap = rig->overlap_m();
  fem::OverlapZone zone;
  zone.turn_length_m = 2 * M_PI * r_mid;
  zone.column_reach = 1;  // the layers stay within an element of each other along x
  zone.outer_width_m = zone.inner_width_m =
      overlap + std::max(0.25 * overlap, root.sub("mesh").real("element_width"));
  const bool self_contact = pp.boolean("self_contact");
  std::vector<std::pair<int, int>> coupled;
  if (self_contact) coupled = fem::BeltSelfContact::coupled_control_points(belt_mesh, zone);
  rig->model = std::make_unique<fem::BeltModel>(std::move(belt_mesh), mat,
                                                root.sub("belt").real("speed"), coupled);
  const fem::BeltModel& model = *rig->model;
  const auto& mesh = model.mesh();
  for (int k = 0; k < rig->panels; ++k)
    for (auto& r : panel.rolls(k, rig->panel_x(k))) rig->rolls.push_back(r);
  rig->contact = std::make_unique<fem::RollContact>(model, rig->rolls, read_contact(root));
  check_rolls(model, *rig->contact, INFINITY, "mesh.element_length");

  // Start: the belt rolled up (overlap at the top, turned by the rotation angle), a slight
  // spiral so the overlapping edges do not coincide. Without self-contact the radius falls by
  // one thickness across the width, centred on r_mid. With it, by 1.02 thicknesses per turn
  // from r_mid at the lower (outer) edge: the inner layer starts just clear of the outer one
  // (no initial penetration) and the outer layer at the radius the rolls' clearance was set
  // for. Flat is the stress-free reference.
  const double rot = pp.real("rotation_angle") * M_PI / 180.0;
  const auto rolled = [&](double eta) {
    const double phi = -0.5 * M_PI + (eta - 0.5 * W) / r_mid + rot;
    const double r =
        self_contact ? r_mid - 1.02 * t * eta / (2 * M_PI * r_mid) : r_mid - t * (eta / W - 0.5);
    return Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
  };
  rig->x = mesh.shaped(rolled);
  rig->problem = std::make_unique<fem::BeltProblem>(model);
  fem::BeltProblem& prob = *rig->problem;
  prob.contributions.push_back(rig->contact.get());
  rig->self_contact =
      std::make_unique<fem::BeltSelfContact>(model, zone, read_contact(root).normal_penalty_Pa_m);
  if (self_contact) prob.contributions.push_back(rig->self_contact.get());
  // Closing moments on the long edges, about the pipe axis (+x): +m on eta = W, -m on eta = 0,
  // the moment that bends the flat belt to the radius r_mid (m = Dy / r per unit length).
  const double m_hold = mat.Dy_Nm / r_mid;
  rig->close_upper = std::make_unique<fem::EndMoment>(model, Vec3::UnitX(), m_hold * mesh.length(),
                                                      fem::StripEdge::SideUpper);
  rig->close_lower = std::make_unique<fem::EndMoment>(model, Vec3::UnitX(), -m_hold * mesh.length(),
                                                      fem::StripEdge::SideLower);
  prob.contributions.push_back(rig->close_upper.get());
  prob.contributions.push_back(rig->close_lower.get());
  const double Teff = effective_tension(model, pp.real("pretension"));
  if (!(Teff > 0))
    throw InputError("pipe.pretension: the effective tension T - m' v^2 must be positive");
  rig->pull = hold_and_pull_ends(prob, Teff);
  rig->weight = Eigen::VectorXd::Zero(model.dofs());
  return rig;
}

void form_pipe(PipeRig& rig, fem::NewtonSolver& newton, int steps, bool belt_weight,
               const Vec3& gravity, RunContext& ctx, double from, double to) {
  StaticStages stages(*rig.problem, newton, rig.x, ctx, nullptr);
  add_pipe_forming(rig, stages, steps, belt_weight, gravity, ctx, from, to);
  stages.run();
}

void add_pipe_forming(PipeRig& rig, StaticStages& stages, int steps, bool belt_weight,
                      const Vec3& gravity, RunContext& ctx, double from, double to) {
  const fem::BeltModel& model = *rig.model;
  const auto& mesh = model.mesh();
  fem::BeltProblem& prob = *rig.problem;
  stages.keep_history(*rig.contact);
  stages.keep_history(*rig.close_upper);
  stages.keep_history(*rig.close_lower);
  const double m_hold = model.material().Dy_Nm / rig.mid_radius_m;
  // The stages run after this function returns: what they capture must outlive it.
  const auto progress = [&ctx, from, to](double f, const std::string& what) {
    ctx.progress().update(from + (to - from) * f, what);
  };
  // Supports while forming: the belt's centre line (bottom, turned by the rotation) in y and z;
  // released once the rolls carry the belt.
  const int jc = mesh.ny() / 2;
  // 1. Rolled belt held by the closing moments, pretensioned.
  stages.add_ramp("forming: pretension of the rolled belt", steps, [&rig, &prob, &mesh, jc] {
    for (int i = 0; i < mesh.nx(); ++i) {
      prob.fix(mesh.cp(i, jc), 1);
      prob.fix(mesh.cp(i, jc), 2);
    }
    prob.dead_load = rig.pull;
  });
  // 2. Release the closing moments in steps: the belt opens onto the rolls.
  const int release_steps = 4 * steps;
  stages.add_solves(
      "forming: release of the closing moments", release_steps,
      [&rig, &prob] {
        prob.base_load = rig.pull;
        prob.dead_load.setZero();
      },
      [&rig, &mesh, m_hold, release_steps](int k) {
        const double f = 1.0 - double(k) / release_steps;
        rig.close_upper->set_moment(f * m_hold * mesh.length());
        rig.close_lower->set_moment(-f * m_hold * mesh.length());
      },
      [progress, release_steps](int k) { progress(0.6 * k / release_steps, "forming"); });
  // 3. Free the centre line (rolls and friction hold the belt; one point keeps y against the
  //    rigid rotation the friction penalty alone leaves soft) and apply the case's gravity.
  stages.add_solves(
      "pipe held by the rolls", 1,
      [&prob, &mesh, jc] {
        for (int i = 0; i < mesh.nx(); ++i) {
          prob.fixed[3 * mesh.cp(i, jc) + 1] = 0;
          prob.fixed[3 * mesh.cp(i, jc) + 2] = 0;
        }
        prob.fix(mesh.cp(0, jc), 1);
      },
      nullptr);
  stages.add_ramp(
      belt_weight ? "belt weight" : "no gravity (ZG)", steps,
      [&rig, &prob, &model, belt_weight, gravity] {
        rig.weight =
            belt_weight ? model.gravity_load(gravity) : Eigen::VectorXd::Zero(model.dofs());
        prob.dead_load = rig.weight;
      },
      [progress](double l) { progress(0.6 + 0.4 * l, "loading"); });
}

std::vector<double> middle_panel_normals_N(const PipeRig& rig,
                                           const std::vector<fem::RollForces>& forces) {
  std::vector<double> mid;
  for (int k = 0; k < 6; ++k) mid.push_back(forces[6 * rig.measured + k].normal_N);
  return mid;
}

void record_pipe_panel(const PipeRig& rig, const std::vector<double>& normals,
                       const io::SceneConfig::View& root, io::RunRecord& rec) {
  toml::array mid;
  double sum = 0;
  for (double f : normals) {
    mid.push_back(f);
    sum += f;
  }
  rec.set_node("middle_panel_normal_N", std::move(mid), {{"", "N"}});
  rec.set("middle_panel_normal_sum_N", sum, "N");
  rec.set("overlap_m", rig.overlap_m(), "m");
  rec.set("rotation_angle_deg", root.sub("pipe").real("rotation_angle"), "deg");
  const auto s = rig.self_contact->summary(rig.x);
  rec.set("overlap_min_distance_m", s.min_distance_m, "m");
  if (root.sub("pipe").boolean("self_contact")) {
    rec.set("overlap_contact_force_N", s.normal_force_N, "N");
    rec.set("overlap_max_penetration_m", s.max_penetration_m, "m");
    if (s.points_out_of_reach > 0)
      rec.warn("belt self-contact: " + std::to_string(s.points_out_of_reach) +
               " points of the inner layer lie over the outer layer more than " +
               "OverlapZone::column_reach elements along x from their own position: the layers "
               "slid apart along the belt (the tangent misses those contacts)");
  }
}

void run_pipe_without_bulk(const io::SceneConfig::View& root, RunContext& ctx, io::RunRecord& rec,
                           const std::string& label) {
  const auto t_start = std::chrono::steady_clock::now();
  auto rig = build_pipe_rig(root);
  fem::NewtonSolver newton(read_solver(root));
  ctx.progress().begin(label);
  const std::string load_case = root.sub("pipe").string("case");
  if (load_case != "ZG" && load_case != "VF0")
    throw std::logic_error("run_pipe_without_bulk: case " + load_case + " has bulk");
  const bool gravity = load_case == "VF0";
  StaticStages forming(*rig->problem, newton, rig->x, ctx, &rec);
  add_pipe_forming(*rig, forming, static_cast<int>(root.sub("solver").integer("load_steps")),
                   gravity, root.sub("loads").vec3("gravity"), ctx, 0.0, 1.0);
  forming.run();
  const auto forces = rig->contact->roll_forces(rig->x);
  record_roll_forces(rec, rig->rolls, forces);
  record_pipe_panel(*rig, middle_panel_normals_N(*rig, forces), root, rec);
  const Vec3 total = total_roll_force(forces);
  const double w = -rig->weight.sum();
  rec.set("roll_reaction_sum_z_N", -total.z(), "N");
  rec.set("roll_reaction_sum_y_N", -total.y(), "N");
  rec.set("belt_weight_N", w, "N");
  if (gravity) rec.set("equilibrium_error", std::abs(-total.z() - w) / w, "-");
  record_belt_run_end(rec, *rig->model, rig->x, newton, t_start, forming.earlier_counts(),
                      ctx.checkpoints().earlier_wall_time_s());
  ctx.progress().finish();
}

}  // namespace beltlab::fullmodel
