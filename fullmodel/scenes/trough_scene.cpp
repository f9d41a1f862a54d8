#include "trough_scene.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "baselines/krause_hettler.hpp"
#include "baselines/trough_cross_section.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/core/error.hpp"
#include "fullmodel/coupling/belt_bulk_coupling.hpp"
#include "trough_rig.hpp"

namespace beltlab::fullmodel::scenes {

std::string TroughScene::summary() const {
  return "Hettler's troughed rig with bulk (seed 001 fig. 2 a-f): belt formed and pretensioned, "
         "loaded with DEM particles settled on the coupled belt, then run at belt speed; per-roll "
         "forces (mean, std over the window), load ratio, sag, bulk flexure resistance from the "
         "contact forces and from the dissipated power, force and energy balances.";
}

void TroughScene::declare_keys(io::SceneSchema& s) const {
  declare_trough_keys(s);
  declare_dem_keys(s);
  s.describe_section("bulk", "the bulk load (seed 001: Hettler's grit)");
  s.add(io::string_key("bulk.material", std::string("grit"), {}, "particle material name"));
  s.add(io::string_key("bulk.belt_material", std::string("belt"), {},
                       "material of the belt's top cover (for the particle-belt pair)"));
  s.add(io::real_list_key("bulk.diameters", "m", std::vector<double>{0.015, 0.0175, 0.02}, 0.0, 1.0,
                          "particle size classes (seed 001: 15 ... 20 mm, fines lumped)"));
  s.add(io::real_list_key("bulk.mass_fractions", "-", std::vector<double>{0.3, 0.4, 0.3}, 0.0, 1.0,
                          "mass fraction of each size class"));
  s.add(io::real_key("bulk.bulk_density", "kg/m3", 1400.0, 0.0, 2e4,
                     "bulk density of the real material", false));
  s.add(io::real_key("bulk.solid_fraction", "-", 0.55, 0.0, 0.74,
                     "solid fraction of the settled DEM bed; particle density = bulk density / "
                     "solid fraction, so the cross section carries the real bulk weight",
                     false));
  s.add(io::real_key("bulk.surcharge_angle", "deg", 15.0, 0.0, 45.0,
                     "slope of the bulk surface of the DIN 22101 cross section (dynamic angle of "
                     "repose)"));
  s.add(io::real_key("bulk.fill", "-", 1.0, 0.0, 1.5,
                     "bulk as a fraction of the full DIN 22101 cross section", false));
  s.add(io::real_key("bulk.free_edge", "m", 0.0, 0.0, 1.0,
                     "unloaded belt edge along the belt (0: DIN 22101, 0.05 B + 0.025 m)"));
  s.add(io::real_key("bulk.internal_friction_angle", "deg", 40.0, 0.0, 89.0,
                     "angle of internal friction, for the Krause-Hettler baseline only"));
  s.add(io::real_key("bulk.wall_friction_angle", "deg", 27.0, 0.0, 89.0,
                     "wall friction angle against the belt, for the Krause-Hettler baseline only"));
  s.describe_section("coupling", "the FEM/DEM coupling (fullmodel/coupling)");
  s.add(io::real_key("coupling.fem_dt", "s", 2e-4, 0.0, 0.1,
                     "FEM step; the DEM sub-cycles ceil(fem_dt / dem dt) steps in it", false));
  s.add(io::real_key("coupling.rho_infinity", "-", 1.0, 0.0, 1.0,
                     "generalised-alpha spectral radius of the coupled belt steps"));
  // On by default: 2.3 -> 0.25 factorisations per FEM step on the shipped trough, results
  // equal to full Newton's within the solver tolerance (bench/RESULTS.md, issue 4).
  s.add(io::bool_key("coupling.reuse_factorisation", true,
                     "modified Newton in the coupled belt steps: reuse the last factorisation over "
                     "iterations and steps, refactorise when the residual falls by less than "
                     "coupling.reuse_contraction per iteration (docs/coupling.md)"));
  s.add(io::real_key("coupling.reuse_contraction", "-", 0.25, 1e-6, 0.999,
                     "modified Newton: largest accepted |r_k+1|/|r_k| before refactorising"));
  s.add(io::int_key("coupling.reuse_max_steps", 0, 0, 1000000,
                    "modified Newton: FEM steps on one factorisation before a new one (0: no "
                    "limit, the contraction decides)"));
  s.add(io::bool_key("coupling.symmetric_iteration_matrix", true,
                     "modified Newton: factorise the symmetric part of the tangent (CHOLMOD) "
                     "instead of the unsymmetric tangent of sliding roll friction (UMFPACK); "
                     "requires coupling.reuse_factorisation"));
  s.describe_section("run", "phases of the coupled run (seed 001 fig. 2 e-f)");
  s.add(io::real_key("run.settle_time", "s", 0.6, 0.0, 1e4,
                     "loading (e): the inserted bulk falls and settles on the belt at rest"));
  s.add(io::real_key("run.transport_time", "s", 0.6, 0.0, 1e5,
                     "transport (f) at belt.speed, including the measuring window", false));
  s.add(io::real_key("run.measure_time", "s", 0.3, 0.0, 1e5,
                     "stationary window at the end of the transport (seed 001: 10 s, "
                     "t = 3.5 ... 13.5 s)",
                     false));
  s.add(io::int_key("run.series_every", 5, 1, 1000000, "FEM steps between time-series rows"));
}

namespace {

/// Mean and standard deviation of samples, one pass (Welford).
struct RunningStats {
  long long n = 0;
  double mean = 0, m2 = 0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  double std() const { return n > 1 ? std::sqrt(m2 / (n - 1)) : 0.0; }
};

}  // namespace

void TroughScene::run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) const {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  const Vec3 g = root.sub("loads").vec3("gravity");
  if ((root.sub("dem").vec3("gravity") - g).norm() > 1e-12 * (1 + g.norm()))
    throw InputError(
        "dem.gravity and loads.gravity differ: a coupled scene has one gravity; "
        "set loads.gravity (dem.gravity must equal it)");
  const auto bk = root.sub("bulk"), run_keys = root.sub("run"), cp = root.sub("coupling");
  if (run_keys.real("measure_time") > run_keys.real("transport_time"))
    throw InputError("run.measure_time = " + std::to_string(run_keys.real("measure_time")) +
                     " s: the window lies in the transport, allowed at most run.transport_time");
  auto rig = build_trough_rig(root);
  const fem::BeltModel& model = *rig->model;
  const double B = rig->width_m, lT = rig->idler_spacing_m, v = root.sub("belt").real("speed");
  if (!rig->periodic)
    throw InputError(
        "trough.periodic = false: the loaded trough needs the periodic belt (the "
        "bulk runs through the seam); allowed: true");

  // Steps a-d.
  fem::NewtonSolver newton(read_solver(root));
  ctx.progress().begin("trough");
  form_trough(*rig, newton, static_cast<int>(root.sub("solver").integer("load_steps")), ctx, rec,
              0.0, 0.05);
  const double period = model.mesh().period(rig->x);

  // The bulk: the DIN 22101 cross section of the rig (baselines/trough_cross_section.hpp) times
  // the fill, carried by particles whose density makes the bed's weight the real one.
  baselines::TroughGeometry geo;
  geo.belt_width_m = B;
  geo.centre_roll_length_m = geo.side_roll_length_m = rig->station.roll.length_m;
  geo.roll_gap_m = rig->station.gap_m;
  geo.troughing_angle_deg = rig->station.troughing_angle_rad * 180.0 / M_PI;
  geo.free_belt_edge_m =
      bk.real("free_edge") > 0 ? bk.real("free_edge") : baselines::din_free_belt_edge_m(B);
  geo.surcharge_angle_deg = bk.real("surcharge_angle");
  const auto section = baselines::trough_cross_section(geo);
  const double area = bk.real("fill") * section.area_m2;
  const double phi = bk.real("solid_fraction"), rho_bulk = bk.real("bulk_density");
  const double rho_particle = rho_bulk / phi;
  rec.set("bulk_cross_section_m2", area, "m2");
  rec.set("bulk_load_N_per_m", rho_bulk * area * g.norm(), "N/m");
  rec.set("particle_density_kg_m3", rho_particle, "kg/m3");

  dem::MaterialTable mt = read_materials(root);
  const int pm = material_id(mt, bk, "material"), bm = material_id(mt, bk, "belt_material");
  const dem::SizeDistribution psd = read_size_distribution(bk);
  const double dmax = psd.max_diameter();

  // Where the belt is: the lowest and highest points of its top surface.
  const fem::BeltSurface surface(model.mesh());
  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * model.material().thickness_m;
  to.period_x_m = period;
  to.image_margin_m = 2 * dmax;
  const coupling::SurfaceTransfer transfer(surface, rig->x, to);
  std::vector<Vec3> nodes, node_v;
  transfer.dem_nodes(rig->x, Eigen::VectorXd::Zero(rig->x.size()), nodes, node_v);
  double zmin = INFINITY, zmax = -INFINITY;
  for (const auto& p : nodes) zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());

  // Insertion (step e): random sequential addition in a box over the loaded width, tall enough
  // that a loose packing (~0.3) holds the bed; particles below the side belts are dropped.
  const double solid = phi * area * period;
  const double y_in = section.edge_y_m - 0.5 * dmax, z0 = zmin + 0.5 * dmax;
  const double wedge = (section.edge_y_m - section.flat_half_width_m) *
                       (section.edge_y_m - section.flat_half_width_m) * section.tan_lambda;
  const double height = (solid / 0.3 / period + wedge) / (2 * y_in);
  dem::DemOptions opt = read_dem_options(root);
  opt.gravity = g;
  opt.periodic = {true, false, false};
  opt.domain_min = Vec3(0.0, -0.5 * B - 0.2, zmin - 0.3);
  opt.domain_max = Vec3(period, 0.5 * B + 0.2, z0 + height + 0.2);
  opt.skin = skin_from(root, psd.min_diameter());
  dem::DemSystem bulk(opt, mt);
  auto wall = std::make_unique<dem::MeshWall>(nodes, transfer.triangles());
  wall->set_material(bm);
  wall->set_name("belt");
  const int wi = bulk.add_wall(std::move(wall));
  dem::InsertionRegion region;
  region.lo = Vec3(0.5 * dmax, -y_in, z0);
  region.hi = Vec3(period - 0.5 * dmax, y_in, z0 + height);
  const auto packed = dem::pack_spheres(region, psd.diameters_for_volume(solid), ctx.rng());
  // The belt's centre height at the flat part, for the side-belt test below.
  const double z_flat = zmin;
  long long dropped = 0;
  for (size_t i = 0; i < packed.positions.size(); ++i) {
    const Vec3& p = packed.positions[i];
    const double r = packed.radii[i];
    const double over_side = std::abs(p.y()) - section.flat_half_width_m;
    if (over_side > 0 && p.z() - r < z_flat + over_side * section.tan_lambda + 0.5 * dmax) {
      ++dropped;
      continue;
    }
    bulk.particles().add(p, Vec3::Zero(), Vec3::Zero(), r, rho_particle, pm);
  }
  if (packed.failed > 0 || dropped > 0)
    rec.warn(std::to_string(packed.failed + dropped) + " of " + std::to_string(packed.requested) +
             " particles not inserted (" + std::to_string(dropped) +
             " below the side belts): the bed is lighter than the cross section by that share");
  const double bulk_mass = bulk.particles().total_mass();
  rec.set("particles_inserted", static_cast<long long>(bulk.particles().size()));
  rec.set("bulk_weight_N", bulk_mass * g.norm(), "N");
  choose_time_step(root, bulk, rec);

  // The coupled belt.
  fem::BeltProblem& prob = *rig->problem;
  fem::GeneralizedAlpha belt(prob, cp.real("rho_infinity"));
  belt.start(rig->x, Eigen::VectorXd::Zero(rig->x.size()));
  coupling::CouplingOptions co;
  co.fem_dt_s = cp.real("fem_dt");
  co.max_dem_dt_s = bulk.options().dt;
  co.rho_infinity = cp.real("rho_infinity");
  // The solver options of the coupled steps (steps a-d above use the solver.* keys only).
  newton.options().reuse_factorisation = cp.boolean("reuse_factorisation");
  newton.options().reuse_contraction = cp.real("reuse_contraction");
  newton.options().reuse_max_solves = static_cast<int>(cp.integer("reuse_max_steps"));
  newton.options().symmetric_iteration_matrix = cp.boolean("symmetric_iteration_matrix");
  {
    std::string why;
    if (!newton.options().IsValid(&why)) throw InputError("coupling: " + why);
  }
  coupling::BeltBulkCoupling coupled(prob, belt, newton, transfer, bulk, wi, co);
  coupled.start();
  rec.set("subcycles", static_cast<long long>(coupled.subcycles()));
  rec.set("dem_dt_s", coupled.dem_dt(), "s");
  rec.set("fem_dt_s", co.fem_dt_s, "s");
  rec.stats.dt_s = coupled.dem_dt();

  const double t_settle = run_keys.real("settle_time"),
               t_transport = run_keys.real("transport_time");
  const double t_measure = run_keys.real("measure_time");
  const long long n_settle = std::llround(t_settle / co.fem_dt_s);
  const long long n_transport = std::llround(t_transport / co.fem_dt_s);
  const long long n_measure = std::llround(t_measure / co.fem_dt_s);
  const long long n_total = n_settle + n_transport;
  const long long series_every = run_keys.integer("series_every");
  auto& series = rec.add_series(
      "coupled",
      {"time", "phase", "bulk_force_x", "bulk_force_z", "drive_power", "middle_normal",
       "side_normal", "roll_force_sum_z", "sag_max", "bulk_kinetic_energy", "newton_iterations"},
      {"s", "-", "N", "N", "W", "N", "N", "N", "m", "J", "-"});
  DemDriver vtk_frames(bulk, ctx, rec, root, t_settle + t_transport);
  const long long vtk_every = std::max<long long>(1, n_total / 50);
  const int mid = rig->measured;
  const size_t nrolls = rig->rolls.size();
  std::vector<RunningStats> normal(nrolls), inner(nrolls), outer(nrolls);
  RunningStats ratio, sag, sag_pos, drive, roll_sum, bulk_fx;
  long long newton_total = 0;
  for (long long k = 0; k < n_total; ++k) {
    if (k == n_settle) {
      // Step f: the belt runs. The bed is given the belt's speed (it would be accelerated to it
      // by friction within the first spans) so that the stationary state comes sooner.
      dynamic_cast<dem::MeshWall&>(bulk.wall(wi)).set_surface_velocity(Vec3(v, 0, 0));
      for (auto& pv : bulk.particles().velocity) pv.x() += v;
    }
    if (k == n_total - n_measure) coupled.reset_balance();
    const auto step = coupled.step();
    newton_total += step.newton_iterations;
    const Eigen::VectorXd& x = belt.position();
    const bool measuring = k >= n_total - n_measure;
    if (measuring || (k + 1) % series_every == 0) {
      const auto f = rig->contact->roll_forces(x);
      const auto s = measure_sag(model, x, rig->station_x, 0.5 * B);
      const double side = 0.5 * (f[3 * mid].normal_N + f[3 * mid + 2].normal_N);
      const Vec3 total = total_roll_force(f);
      if (measuring) {
        for (size_t r = 0; r < nrolls; ++r) {
          normal[r].add(f[r].normal_N);
          inner[r].add(f[r].bearing_inner_N);
          outer[r].add(f[r].bearing_outer_N);
        }
        ratio.add(load_ratio(*rig, f));
        sag.add(s.sag_max_m);
        sag_pos.add(s.position_over_span);
        drive.add(coupled.drive_power());
        roll_sum.add(-total.z());
        bulk_fx.add(coupled.bulk_force().x());
      }
      if ((k + 1) % series_every == 0)
        series.append({belt.time(), k < n_settle ? 0.0 : 1.0, coupled.bulk_force().x(),
                       coupled.bulk_force().z(), coupled.drive_power(), f[3 * mid + 1].normal_N,
                       side, -total.z(), s.sag_max_m, bulk.energy().kinetic,
                       static_cast<double>(step.newton_iterations)});
    }
    if ((k + 1) % vtk_every == 0) vtk_frames.write_vtk_frame();
    std::ostringstream os;
    os.precision(3);
    os << (k < n_settle ? "loading" : "transport") << " t=" << belt.time() << " s";
    ctx.progress().update(0.05 + 0.95 * static_cast<double>(k + 1) / n_total, os.str());
  }
  rig->x = belt.position();

  // Stationary results over the window.
  toml::array rolls;
  for (size_t r = 0; r < nrolls; ++r) {
    toml::table t;
    t.insert("station", static_cast<int64_t>(rig->rolls[r].station));
    t.insert("roll", static_cast<int64_t>(rig->rolls[r].position));
    t.insert("name", rig->rolls[r].name);
    t.insert("normal_N", normal[r].mean);
    t.insert("normal_std_N", normal[r].std());
    t.insert("bearing_inner_N", inner[r].mean);
    t.insert("bearing_inner_std_N", inner[r].std());
    t.insert("bearing_outer_N", outer[r].mean);
    t.insert("bearing_outer_std_N", outer[r].std());
    rolls.push_back(std::move(t));
  }
  const std::map<std::string, std::string> roll_units = {
      {"normal_N", "N"},        {"normal_std_N", "N"},
      {"bearing_inner_N", "N"}, {"bearing_inner_std_N", "N"},
      {"bearing_outer_N", "N"}, {"bearing_outer_std_N", "N"}};
  rec.set_node("roll_forces", std::move(rolls), roll_units);
  rec.set("load_ratio", ratio.mean, "-");
  // The analytic baseline of seed 001's comparison (baselines/krause_hettler.hpp), with the belt
  // weight, for the full DIN cross section (compare at bulk.fill = 1).
  {
    baselines::KrauseHettlerInput kh;
    kh.trough = geo;
    kh.bulk.bulk_density_kg_m3 = rho_bulk;
    kh.bulk.internal_friction_angle_deg = bk.real("internal_friction_angle");
    kh.bulk.wall_friction_angle_deg = bk.real("wall_friction_angle");
    kh.idler_spacing_m = lT;
    kh.include_belt_weight = true;
    kh.belt_mass_per_area_kg_m2 = model.material().density_kg_m3 * model.material().thickness_m;
    kh.gravity_m_s2 = g.norm();
    const auto k = baselines::krause_hettler_loads(kh);
    rec.set("krause_hettler_middle_normal_N", k.middle_roll_normal_n, "N");
    rec.set("krause_hettler_side_normal_N", k.side_roll_normal_n, "N");
    rec.set("krause_hettler_side_inner_bearing_N", k.side_inner_bearing_n, "N");
    rec.set("krause_hettler_load_ratio", k.load_ratio, "-");
    const size_t c = 3 * mid + 1, l = 3 * mid, r = 3 * mid + 2;
    rec.set("middle_normal_over_krause_hettler", normal[c].mean / k.middle_roll_normal_n, "-");
    rec.set("side_inner_bearing_over_krause_hettler",
            0.5 * (inner[l].mean + inner[r].mean) / k.side_inner_bearing_n, "-");
  }
  rec.set("load_ratio_std", ratio.std(), "-");
  rec.set("sag_max_m", sag.mean, "m");
  rec.set("sag_ratio", sag.mean / lT, "-");
  rec.set("sag_position_x_over_lT", sag_pos.mean, "-");
  rec.set("roll_reaction_sum_N", roll_sum.mean, "N");
  rec.set("belt_weight_N", -rig->weight.sum(), "N");
  // Particles that fell off the belt edges (below the belt's lowest point) carry no load.
  double on_belt_mass = 0;
  long long fallen = 0;
  for (size_t i = 0; i < bulk.particles().size(); ++i) {
    if (bulk.particles().position[i].z() > zmin - 0.05)
      on_belt_mass += bulk.particles().mass[i];
    else
      ++fallen;
  }
  rec.set("particles_fallen_off", fallen);
  rec.set("bulk_weight_on_belt_N", on_belt_mass * g.norm(), "N");
  rec.set("roll_reaction_error",
          (roll_sum.mean - (on_belt_mass * g.norm() - rig->weight.sum())) /
              (on_belt_mass * g.norm() - rig->weight.sum()),
          "-");
  // Flexure resistance per idler spacing: the drive's power on the bulk over v (the force the
  // belt's surface motion must overcome), per span of the period; and the bulk's dissipated
  // power over v. In a stationary state they agree; their difference is the departure from it.
  const int spans = rig->stations - 1;
  const auto& bal = coupled.balance();
  const double window = n_measure * co.fem_dt_s;
  if (v > 0) {
    rec.set("bulk_flexure_resistance_N", drive.mean / v / spans, "N");
    rec.set("bulk_flexure_resistance_energy_N", bal.bulk_dissipated_J / window / v / spans, "N");
  } else {
    rec.warn("belt.speed = 0: no flexure resistance (it is a force against the belt's motion)");
  }
  rec.set("bulk_force_x_mean_N", bulk_fx.mean, "N");
  const Vec3 sent = bal.impulse_sent_N_s, received = bal.impulse_received_N_s;
  rec.set("force_balance_error", bal.max_force_transfer_error, "-");
  rec.set("impulse_balance_error", sent.norm() > 0 ? (sent - received).norm() / sent.norm() : 0.0,
          "-");
  rec.set("energy_balance_error", bal.energy_error(), "-");
  rec.set("energy_transfer_error", bal.energy_transfer_error(), "-");
  rec.set("energy_work_in_J", bal.work_in_J(), "J");
  rec.set("energy_stored_change_J", bal.stored_change_J(), "J");
  rec.set("energy_dissipated_J", bal.dissipated_J(), "J");
  rec.set("energy_bulk_dissipated_J", bal.bulk_dissipated_J, "J");
  rec.set("energy_transfer_loss_J", bal.transfer_loss_J(), "J");
  rec.set("newton_iterations_coupled", newton_total);
  rec.set("contact_mode_omega_dt", coupled.max_contact_omega_dt(), "-");
  // Stable at 0.94, chattering at 4.7 in the single-particle test (belt_bulk_coupling.hpp).
  if (coupled.max_contact_omega_dt() > 2.0)
    rec.warn("coupling.fem_dt = " + std::to_string(co.fem_dt_s) +
             " s does not resolve the bulk-on-belt contact mode (omega dt_F = " +
             std::to_string(coupled.max_contact_omega_dt()) +
             " > 2): expect chatter; lower coupling.fem_dt (docs/coupling.md)");
  const double fem_s = coupled.fem_seconds(), dem_s = coupled.dem_seconds(),
               xfer_s = coupled.transfer_seconds(), all = fem_s + dem_s + xfer_s;
  rec.set("time_share_fem", all > 0 ? fem_s / all : 0.0, "-");
  rec.set("time_share_dem", all > 0 ? dem_s / all : 0.0, "-");
  rec.set("time_share_transfer", all > 0 ? xfer_s / all : 0.0, "-");
  record_period(rec, model, rig->x);
  vtk_frames.finish();
  record_belt_run_end(rec, model, rig->x, newton, t_start);
  const double wall_s = rec.real("wall_time_s");
  rec.stats.wall_time_s = wall_s;
  if (wall_s > 0)
    rec.stats.particle_steps_per_s =
        static_cast<double>(bulk.particles().size()) * bulk.step_count() / wall_s;
  ctx.progress().finish();
}

}  // namespace beltlab::fullmodel::scenes
