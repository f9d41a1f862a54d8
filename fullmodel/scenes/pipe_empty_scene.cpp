#include "pipe_empty_scene.hpp"

#include <chrono>
#include <cmath>

#include "fem_scene_support.hpp"
#include "fullmodel/core/error.hpp"
#include "fullmodel/fem/end_moment.hpp"

namespace beltlab::fullmodel::scenes {

std::string PipeEmptyScene::summary() const {
  return "A flat belt rolled into a pipe by closing moments on its long edges inside staggered "
         "hexagonal 6-roll panels, the moments released onto the rolls, then loaded by its weight "
         "(case VF0) or not (ZG); per-roll forces against the pipe rotation angle. No self-contact "
         "in the overlap.";
}

void PipeEmptyScene::declare_keys(io::SceneSchema& s) const {
  declare_fem_keys(s);
  s.describe_section("pipe", "the pipe conveyor section");
  s.add(io::string_key("pipe.case", std::string("VF0"), {"ZG", "VF0"},
                       "ZG: zero gravity; VF0: belt weight"));
  s.add(io::real_key("pipe.diameter", "m", 0.2, 0.0, 2.0,
                     "pipe diameter (circle touched by the rolls)", false));
  s.add(io::int_key("pipe.panels", 3, 1, 100, "number of 6-roll panels"));
  s.add(io::real_key("pipe.panel_spacing", "m", 1.2, 0.0, 100.0, "panel spacing", false));
  s.add(io::real_key("pipe.stagger", "m", 0.15, 0.0, 10.0,
                     "x offset of the panel's two planes of rolls"));
  s.add(io::real_key("pipe.rotation_angle", "deg", 0.0, -180.0, 180.0,
                     "pipe rotation: overlap position from the top, about +x"));
  s.add(io::real_key("pipe.pretension", "N", 10000.0, 0.0, 1e8, "belt tension T", false));
  s.add(io::real_key("pipe.clearance", "m", 0.002, 0.0, 0.1,
                     "radial clearance of the formed belt inside the rolls before release"));
  declare_roll_keys(s, "pipe.roll", 0.108, 0.15);
}

void PipeEmptyScene::run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) const {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  const auto pp = root.sub("pipe");
  const fem::BeltMaterial mat = read_belt_material(root);
  const double W = root.sub("belt").real("width"), D = pp.real("diameter");
  const double t = mat.thickness_m;
  const double r_mid = 0.5 * D - 0.5 * t - pp.real("clearance");  // formed mid-surface radius
  if (!(r_mid > 0))
    throw InputError("pipe.diameter = " + std::to_string(D) +
                     " m is too small for the belt "
                     "thickness and pipe.clearance: allowed diameter > thickness + 2 clearance");
  const double wrap = W / r_mid;  // wrap angle of the formed belt, rad
  if (wrap <= 2 * M_PI)
    throw InputError("belt.width = " + std::to_string(W) + " m does not close a pipe of diameter " +
                     std::to_string(D) + " m (circumference " + std::to_string(2 * M_PI * r_mid) +
                     " m at the mid-surface): allowed belt.width > pi (pipe.diameter - thickness)");
  const int np = static_cast<int>(pp.integer("panels"));
  const double lp = pp.real("panel_spacing");
  fem::PipePanel panel;
  panel.pipe_diameter_m = D;
  panel.roll = read_roll_size(pp.sub("roll"));
  panel.stagger_m = pp.real("stagger");
  panel.axis_z_m = 0.0;
  if (panel.stagger_m >= lp)
    throw InputError("pipe.stagger must be below pipe.panel_spacing; allowed [0, panel_spacing)");

  fem::StripSpec spec;
  spec.length_m = np * lp;
  spec.width_m = W;
  spec.elements_x = elements_along(spec.length_m, root.sub("mesh").real("element_length"));
  spec.elements_y = elements_along(W, root.sub("mesh").real("element_width"), true);
  spec.degree = static_cast<int>(root.sub("mesh").integer("degree"));
  const fem::BeltModel model(fem::BeltMesh(spec), mat, root.sub("belt").real("speed"));
  const auto& mesh = model.mesh();

  std::vector<fem::IdlerRoll> rolls;
  for (int k = 0; k < np; ++k)
    for (auto& r : panel.rolls(k, (k + 0.5) * lp)) rolls.push_back(r);
  fem::RollContact contact(model, rolls, read_contact(root));
  check_rolls(model, contact, INFINITY, "mesh.element_length");

  // Start: the belt rolled up (overlap at the top, turned by the rotation angle), a slight
  // spiral (radius falling by one thickness across the width) so the overlapping edges do not
  // coincide. Flat is the stress-free reference.
  const double rot = pp.real("rotation_angle") * M_PI / 180.0;
  const auto rolled = [&](double eta) {
    const double phi = -0.5 * M_PI + (eta - 0.5 * W) / r_mid + rot;
    const double r = r_mid - t * (eta / W - 0.5);
    return Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
  };
  Eigen::VectorXd x = mesh.shaped(rolled);

  fem::BeltProblem prob(model);
  prob.contributions.push_back(&contact);
  // Closing moments on the long edges, about the pipe axis (+x): +m on eta = W, -m on eta = 0.
  const double m_hold = mat.Dy_Nm / r_mid;
  fem::EndMoment close_hi(model, Vec3::UnitX(), m_hold * mesh.length(), fem::StripEdge::SideUpper);
  fem::EndMoment close_lo(model, Vec3::UnitX(), -m_hold * mesh.length(), fem::StripEdge::SideLower);
  prob.contributions.push_back(&close_hi);
  prob.contributions.push_back(&close_lo);
  // Supports while forming: the belt's centre line (bottom, turned by the rotation) in y and z,
  // one end in x; released once the rolls carry the belt.
  const int jc = mesh.ny() / 2;
  for (int i = 0; i < mesh.nx(); ++i) {
    prob.fix(mesh.cp(i, jc), 1);
    prob.fix(mesh.cp(i, jc), 2);
  }
  const double Teff = effective_tension(model, pp.real("pretension"));
  if (!(Teff > 0))
    throw InputError("pipe.pretension: the effective tension T - m' v^2 must be positive");
  const Eigen::VectorXd pull = hold_and_pull_ends(prob, Teff);
  fem::NewtonSolver newton(read_solver(root));
  const int steps = static_cast<int>(root.sub("solver").integer("load_steps"));
  ctx.progress().begin("pipe_empty");
  // 1. Rolled belt held by the closing moments, pretensioned.
  prob.dead_load = pull;
  prob.solve_static(newton, x, steps, "forming: pretension of the rolled belt");
  // 2. Release the closing moments in steps: the belt opens onto the rolls.
  prob.base_load = pull;
  prob.dead_load.setZero();
  const int release_steps = 4 * steps;
  for (int k = 1; k <= release_steps; ++k) {
    const double f = 1.0 - double(k) / release_steps;
    close_hi.set_moment(f * m_hold * mesh.length());
    close_lo.set_moment(-f * m_hold * mesh.length());
    newton.solve(prob.static_system(0.0), x,
                 "forming: release of the closing moments " + std::to_string(k));
    prob.commit(x);
    ctx.progress().update(0.6 * k / release_steps, "forming");
  }
  // 3. Free the centre line (rolls and friction hold the belt; one point keeps y against the
  //    rigid rotation the friction penalty alone leaves soft) and apply the case's gravity.
  for (int i = 0; i < mesh.nx(); ++i) {
    prob.fixed[3 * mesh.cp(i, jc) + 1] = 0;
    prob.fixed[3 * mesh.cp(i, jc) + 2] = 0;
  }
  prob.fix(mesh.cp(0, jc), 1);
  newton.solve(prob.static_system(0.0), x, "pipe held by the rolls");
  prob.commit(x);
  const bool gravity = pp.string("case") == "VF0";
  const Eigen::VectorXd weight = gravity ? model.gravity_load(root.sub("loads").vec3("gravity"))
                                         : Eigen::VectorXd::Zero(model.dofs());
  prob.dead_load = weight;
  prob.solve_static(newton, x, steps, "belt weight (" + pp.string("case") + ")", 0.0,
                    [&](double l) { ctx.progress().update(0.6 + 0.4 * l, "loading"); });

  const auto forces = contact.roll_forces(x);
  record_roll_forces(rec, rolls, forces);
  const int mid = np / 2;
  toml::array mid_normals;
  double sum_mid = 0;
  for (int k = 0; k < 6; ++k) {
    mid_normals.push_back(forces[6 * mid + k].normal_N);
    sum_mid += forces[6 * mid + k].normal_N;
  }
  rec.set_node("middle_panel_normal_N", std::move(mid_normals), {{"", "N"}});
  rec.set("middle_panel_normal_sum_N", sum_mid, "N");
  const Vec3 total = total_roll_force(forces);
  const double w = -weight.sum();
  rec.set("roll_reaction_sum_z_N", -total.z(), "N");
  rec.set("roll_reaction_sum_y_N", -total.y(), "N");
  rec.set("belt_weight_N", w, "N");
  if (gravity) rec.set("equilibrium_error", std::abs(-total.z() - w) / w, "-");
  rec.set("overlap_m", W - 2 * M_PI * r_mid, "m");
  rec.set("rotation_angle_deg", pp.real("rotation_angle"), "deg");
  record_belt_run_end(rec, model, x, newton, t_start);
  ctx.progress().finish();
}

}  // namespace beltlab::fullmodel::scenes
