#include "coupled_scene_support.hpp"

#include <cmath>

#include "fem_scene_support.hpp"
#include "fullmodel/core/error.hpp"

namespace beltlab::fullmodel {

void declare_bulk_keys(io::SceneSchema& s, const std::vector<double>& diameters,
                       const std::vector<double>& fractions, const std::string& help) {
  s.describe_section("bulk", help);
  s.add(io::string_key("bulk.material", std::string("grit"), {}, "particle material name"));
  s.add(io::string_key("bulk.belt_material", std::string("belt"), {},
                       "material of the belt's top cover (for the particle-belt pair)"));
  s.add(io::real_list_key("bulk.diameters", "m", diameters, 0.0, 1.0, "particle size classes"));
  s.add(io::real_list_key("bulk.mass_fractions", "-", fractions, 0.0, 1.0,
                          "mass fraction of each size class"));
  s.add(io::real_key("bulk.bulk_density", "kg/m3", 1400.0, 0.0, 2e4,
                     "bulk density of the real material", false));
  s.add(io::real_key("bulk.solid_fraction", "-", 0.55, 0.0, 0.74,
                     "solid fraction of the settled DEM bed; particle density = bulk density / "
                     "solid fraction, so the cross section carries the real bulk weight",
                     false));
}

void declare_coupling_keys(io::SceneSchema& s) {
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
}

void apply_coupled_solver_options(const io::SceneConfig::View& root, fem::NewtonSolver& newton) {
  const auto cp = root.sub("coupling");
  newton.options().reuse_factorisation = cp.boolean("reuse_factorisation");
  newton.options().reuse_contraction = cp.real("reuse_contraction");
  newton.options().reuse_max_solves = static_cast<int>(cp.integer("reuse_max_steps"));
  newton.options().symmetric_iteration_matrix = cp.boolean("symmetric_iteration_matrix");
  std::string why;
  if (!newton.options().IsValid(&why)) throw InputError("coupling: " + why);
}

void check_one_gravity(const io::SceneConfig::View& root) {
  const Vec3 g = root.sub("loads").vec3("gravity");
  if ((root.sub("dem").vec3("gravity") - g).norm() > 1e-12 * (1 + g.norm()))
    throw InputError(
        "dem.gravity and loads.gravity differ: a coupled scene has one gravity; "
        "set loads.gravity (dem.gravity must equal it)");
}

coupling::CouplingOptions read_coupling_options(const io::SceneConfig::View& root,
                                                double dem_dt_s) {
  const auto cp = root.sub("coupling");
  coupling::CouplingOptions co;
  co.fem_dt_s = cp.real("fem_dt");
  co.max_dem_dt_s = dem_dt_s;
  co.rho_infinity = cp.real("rho_infinity");
  return co;
}

void RunningStats::add(double x) {
  ++n;
  const double d = x - mean;
  mean += d / n;
  m2 += d * (x - mean);
}

double RunningStats::std() const {
  return n > 1 ? std::sqrt(m2 / (n - 1)) : 0.0;
}

void RollForceWindow::add(const fem::RollForces& f) {
  normal.add(f.normal_N);
  inner.add(f.bearing_inner_N);
  outer.add(f.bearing_outer_N);
}

void record_roll_force_windows(const std::vector<fem::IdlerRoll>& rolls,
                               const std::vector<RollForceWindow>& windows, io::RunRecord& rec) {
  toml::array list;
  for (size_t r = 0; r < rolls.size(); ++r) {
    toml::table t;
    t.insert("station", static_cast<int64_t>(rolls[r].station));
    t.insert("roll", static_cast<int64_t>(rolls[r].position));
    t.insert("name", rolls[r].name);
    t.insert("normal_N", windows[r].normal.mean);
    t.insert("normal_std_N", windows[r].normal.std());
    t.insert("bearing_inner_N", windows[r].inner.mean);
    t.insert("bearing_inner_std_N", windows[r].inner.std());
    t.insert("bearing_outer_N", windows[r].outer.mean);
    t.insert("bearing_outer_std_N", windows[r].outer.std());
    list.push_back(std::move(t));
  }
  rec.set_node("roll_forces", std::move(list),
               {{"normal_N", "N"},
                {"normal_std_N", "N"},
                {"bearing_inner_N", "N"},
                {"bearing_inner_std_N", "N"},
                {"bearing_outer_N", "N"},
                {"bearing_outer_std_N", "N"}});
}

void record_coupling_setup(const coupling::BeltBulkCoupling& coupled, double fem_dt_s,
                           io::RunRecord& rec) {
  rec.set("subcycles", static_cast<long long>(coupled.subcycles()));
  rec.set("dem_dt_s", coupled.dem_dt(), "s");
  rec.set("fem_dt_s", fem_dt_s, "s");
  rec.stats.dt_s = coupled.dem_dt();
}

void record_coupling_balances(const coupling::BeltBulkCoupling& coupled, double fem_dt_s,
                              long long newton_iterations, io::RunRecord& rec) {
  const auto& bal = coupled.balance();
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
  rec.set("newton_iterations_coupled", newton_iterations);
  rec.set("contact_mode_omega_dt", coupled.max_contact_omega_dt(), "-");
  // Stable at 0.94, chattering at 4.7 in the single-particle test (belt_bulk_coupling.hpp).
  if (coupled.max_contact_omega_dt() > 2.0)
    rec.warn("coupling.fem_dt = " + std::to_string(fem_dt_s) +
             " s does not resolve the bulk-on-belt contact mode (omega dt_F = " +
             std::to_string(coupled.max_contact_omega_dt()) +
             " > 2): expect chatter; lower coupling.fem_dt (docs/coupling.md)");
  const double fem_s = coupled.fem_seconds(), dem_s = coupled.dem_seconds(),
               xfer_s = coupled.transfer_seconds(), all = fem_s + dem_s + xfer_s;
  rec.set("time_share_fem", all > 0 ? fem_s / all : 0.0, "-");
  rec.set("time_share_dem", all > 0 ? dem_s / all : 0.0, "-");
  rec.set("time_share_transfer", all > 0 ? xfer_s / all : 0.0, "-");
}

void record_coupled_run_end(io::RunRecord& rec, const fem::BeltModel& model,
                            const Eigen::VectorXd& x, fem::NewtonSolver& newton,
                            std::chrono::steady_clock::time_point start,
                            const dem::DemSystem& bulk) {
  record_belt_run_end(rec, model, x, newton, start);
  const double wall_s = rec.real("wall_time_s");
  rec.stats.wall_time_s = wall_s;
  if (wall_s > 0)
    rec.stats.particle_steps_per_s =
        static_cast<double>(bulk.particles().size()) * bulk.step_count() / wall_s;
}

}  // namespace beltlab::fullmodel
