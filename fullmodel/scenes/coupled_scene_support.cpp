#include "coupled_scene_support.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fem_scene_support.hpp"
#include "fullmodel/dem/dem_checkpoint.hpp"
#include "fullmodel/io/binary_io.hpp"
#include "scene.hpp"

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
  conveyor::add_design_key(s, "bulk.bulk_density");
  s.add(io::real_key("bulk.solid_fraction", "-", 0.55, 0.0, 0.74,
                     "solid fraction of the settled DEM bed; particle density = bulk density / "
                     "solid fraction, so the cross section carries the real bulk weight",
                     false));
}

void declare_coupling_keys(io::SceneSchema& s) {
  s.describe_section("coupling", "the FEM/DEM coupling (fullmodel/coupling)");
  s.add(io::real_key("coupling.fem_dt", "s", 0.0, 0.0, 0.1,
                     "FEM step; the DEM sub-cycles ceil(fem_dt / dem dt) steps in it. 0: "
                     "automatic, a whole number of DEM steps with the estimated bulk-on-belt "
                     "contact mode at omega dt_F = coupling.contact_omega_dt (docs/coupling.md)"));
  s.add(io::real_key("coupling.fem_dt_max", "s", 1e-3, 0.0, 0.1,
                     "largest automatic FEM step (accuracy of the belt's dynamics)", false));
  // 1: the shipped trough ran with sound physics at an estimated 1.19 (roll reactions on the
  // weight to 2e-4, roll force std 0.5 %); the single-particle test is accurate at 0.84 and
  // chatters at 4.2 (docs/coupling.md); the run warns above 2.
  s.add(io::real_key("coupling.contact_omega_dt", "-", 1.0, 0.0, 2.0,
                     "automatic FEM step: omega dt_F of the stiffest estimated bulk-on-belt "
                     "contact, omega = sqrt(k / m_node)",
                     false));
  // 1e-6: the bulk load on a node changes by tens of percent from one window to the next, so
  // a belt residual of 1e-6 of the load scale (inertia, dead loads and 1 % of the internal
  // forces that hold the pretension) is far below it. On the shipped trough (0.7 s, 27 k
  // particles) 1e-6 against 1e-8 took 8 104 instead of 12 703 Newton iterations and 117 s
  // instead of 157 s, and moved the roll forces, sag and load ratio by 0.005-0.23 % and the
  // flexure resistance by 0.6-2.9 %; another random seed at 1e-8 moved them by 0.07-0.4 % and
  // 0.4-12 % (bench/RESULTS.md, "trough: cost of a full-fidelity point").
  s.add(io::real_key("coupling.newton_tolerance", "-", 1e-6, 0.0, 1e-2,
                     "Newton tolerance of the coupled belt steps, |r| relative to the forces "
                     "(solver.tolerance is the forming stages')"));
  s.add(io::real_key("coupling.rho_infinity", "-", 1.0, 0.0, 1.0,
                     "generalised-alpha spectral radius of the coupled belt steps"));
  // On by default: 2.3 -> 0.25 factorisations per FEM step on the shipped trough, results
  // equal to full Newton's within the solver tolerance (bench/RESULTS.md).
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
  newton.options().relative_tolerance = cp.real("newton_tolerance");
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

coupling::FemStepChoice choose_coupled_fem_step(const io::SceneConfig::View& root,
                                                const fem::BeltProblem& problem,
                                                const coupling::SurfaceTransfer& transfer,
                                                const Eigen::VectorXd& x,
                                                const dem::DemSystem& bulk, int mesh_wall_index) {
  const auto cp = root.sub("coupling");
  coupling::FemStepOptions fo;
  fo.given_dt_s = cp.real("fem_dt");
  fo.max_dt_s = cp.real("fem_dt_max");
  fo.omega_dt_target = cp.real("contact_omega_dt");
  fo.impact_speed_m_s = root.sub("dem").real("impact_speed");
  std::string why;
  if (!fo.IsValid(&why)) throw InputError(why);
  return coupling::choose_fem_step(
      bulk, mesh_wall_index, transfer.surface().positions(x), transfer.surface().node_areas(x),
      problem.model().material().density_kg_m3 * problem.model().material().thickness_m,
      bulk.options().dt, fo);
}

void record_fem_step_choice(const coupling::FemStepChoice& c, io::RunRecord& rec) {
  rec.set("fem_dt_criterion", c.criterion);
  rec.set("fem_dt_contact_omega_estimate_rad_s", c.contact_omega_rad_s, "rad/s");
  rec.set("fem_dt_contact_stiffness_estimate_N_m", c.contact_stiffness_N_m, "N/m");
  rec.set("fem_dt_particles_per_node", c.particles_per_node, "-");
  rec.set("fem_dt_node_mass_kg", c.node_mass_kg, "kg");
  rec.set("fem_dt_landing_speed_m_s", c.landing_speed_m_s, "m/s");
  if (!c.landing_speed_source.empty())
    rec.set("fem_dt_landing_speed_source", c.landing_speed_source);
  rec.set("fem_dt_omega_dt_estimate", c.omega_dt(), "-");
  // The limit of the measured figure (record_coupling_balances): a given step that the estimate
  // already puts above it is worth saying before the run, not only after.
  if (c.criterion == "given" && c.omega_dt() > 2.0)
    rec.warn("coupling.fem_dt = " + std::to_string(c.dt_s) +
             " s: the estimated bulk-on-belt contact mode has omega dt_F = " +
             std::to_string(c.omega_dt()) + " > 2 (landing at " +
             std::to_string(c.landing_speed_m_s) +
             " m/s); coupling.fem_dt = 0 chooses the step (docs/coupling.md)");
}

CoupledBelt::CoupledBelt(const io::SceneConfig::View& root, fem::BeltProblem& problem,
                         fem::RollContact& contact, const Eigen::VectorXd& x,
                         fem::NewtonSolver& newton, const coupling::SurfaceTransfer& transfer,
                         dem::DemSystem& bulk, int mesh_wall_index, RunContext& context,
                         io::RunRecord& record)
    : contact_(contact), newton_(newton), bulk_(bulk), ctx_(context), rec_(record) {
  belt_ =
      std::make_unique<fem::GeneralizedAlpha>(problem, root.sub("coupling").real("rho_infinity"));
  belt_->start(x, Eigen::VectorXd::Zero(x.size()));
  const coupling::FemStepChoice step =
      choose_coupled_fem_step(root, problem, transfer, x, bulk, mesh_wall_index);
  options_.fem_dt_s = step.dt_s;
  options_.max_dem_dt_s = bulk.options().dt;
  options_.rho_infinity = root.sub("coupling").real("rho_infinity");
  apply_coupled_solver_options(root, newton);
  coupling_ = std::make_unique<coupling::BeltBulkCoupling>(problem, *belt_, newton, transfer, bulk,
                                                           mesh_wall_index, options_);
  coupling_->start();
  record_coupling_setup(*coupling_, options_.fem_dt_s, record);
  record_fem_step_choice(step, record);
}

CoupledBelt::~CoupledBelt() = default;

const coupling::CouplingStepReport& CoupledBelt::step(const DemDriver& guard) {
  try {
    last_ = coupling_->step();
  } catch (const InstabilityError& e) {
    guard.rethrow_with_state(e);
  }
  ++steps_;
  return last_;
}

void CoupledBelt::run_phases(const std::vector<Phase>& phases, const DemDriver& guard) {
  PhaseSolver solver;
  solver.load = [this](const std::string& bytes) {
    std::istringstream state(bytes);
    load(state);
  };
  solver.advance = [this, &guard](const Phase& ph, int i, long long first, double start) {
    advance(ph, i, first, start, guard);
  };
  solver.time = [this] { return belt_->time(); };
  run_phase_sequence(phases, solver, ctx_.checkpoints(), ctx_.rng(), rec_);
}

void CoupledBelt::advance(const Phase& ph, int index, long long first, double phase_start_s,
                          const DemDriver& guard) {
  const long long steps = std::llround(ph.duration_s / options_.fem_dt_s);
  auto& checkpoints = ctx_.checkpoints();
  for (long long k = first; k < steps; ++k) {
    step(guard);
    if (ph.each_step) ph.each_step();
    if (k % 100 == 0 && ph.stop && ph.stop()) break;
    // After the whole step and the scene's per-step action: the state the next step reads.
    if (checkpoints.due(steps_)) {
      std::ostringstream state;
      save(state);
      checkpoints.write({index, k + 1, phase_start_s}, rec_, ctx_.rng(), state.str(), steps_,
                        belt_->time());
    }
  }
}

namespace {
// BELTCPL3 (before the held factorisation was saved) is refused by name in load().
constexpr char kCoupledMagic[8] = {'B', 'E', 'L', 'T', 'C', 'P', 'L', '4'};

// The held factorisation if it serves the coupled steps (key: the integrator's steps of
// fem_dt, whose key names the problem by its address; the resumed run's own key replaces it).
void save_held_factorisation(io::BinaryWriter& w, const fem::HeldFactorisation* held,
                             const std::string& step_key) {
  const bool saved = held && held->key == step_key;
  w(static_cast<char>(saved));
  if (!saved) return;
  const fem::SparseMatrix& m = held->matrix;
  w(static_cast<int64_t>(held->size));
  w(held->solves);
  w(static_cast<char>(held->symmetric));
  w(static_cast<int64_t>(m.rows()));
  w(static_cast<int64_t>(m.cols()));
  w(std::vector<int>(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1));
  w(std::vector<int>(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros()));
  w(std::vector<double>(m.valuePtr(), m.valuePtr() + m.nonZeros()));
}

// Factorises the saved matrix again into `newton` (nothing held if the file held none).
void load_held_factorisation(io::BinaryReader& r, fem::NewtonSolver& newton,
                             const std::string& step_key, Eigen::Index belt_dofs) {
  if (!r.get<char>()) return;
  fem::HeldFactorisation h;
  h.key = step_key;
  h.size = static_cast<Eigen::Index>(r.get<int64_t>());
  h.solves = r.get<int>();
  h.symmetric = r.get<char>() != 0;
  const auto rows = r.get<int64_t>(), cols = r.get<int64_t>();
  const auto outer = r.get<std::vector<int>>(), inner = r.get<std::vector<int>>();
  const auto values = r.get<std::vector<double>>();
  // The structure checked before Eigen reads it: a damaged file must not index out of range.
  bool ok = rows == belt_dofs && cols == belt_dofs && h.size == belt_dofs &&
            outer.size() == static_cast<size_t>(cols) + 1 && outer.front() == 0 &&
            outer.back() == static_cast<int>(inner.size()) && inner.size() == values.size();
  for (size_t c = 0; ok && c + 1 < outer.size(); ++c) ok = outer[c] <= outer[c + 1];
  for (size_t k = 0; ok && k < inner.size(); ++k) ok = inner[k] >= 0 && inner[k] < rows;
  if (!ok)
    r.fail("the held factorisation's matrix does not fit the belt's " + std::to_string(belt_dofs) +
           " dofs");
  h.matrix = Eigen::Map<const fem::SparseMatrix>(rows, cols, static_cast<int>(values.size()),
                                                 outer.data(), inner.data(), values.data());
  if (!newton.restore_held_factorisation(std::move(h)))
    r.fail("the held factorisation's matrix does not factorise again");
}
}  // namespace

void CoupledBelt::save(std::ostream& o) const {
  o.write(kCoupledMagic, 8);
  io::BinaryWriter w(o);
  w(steps_);
  w(belt_->position());
  w(belt_->velocity());
  w(belt_->acceleration());
  w(belt_->time());
  RollFrictionHistory{contact_}.fields(w);
  coupling_->save_state(w);
  save_held_factorisation(w, newton_.held_factorisation(), belt_->reuse_key(options_.fem_dt_s));
  CarriedSolverCounts{newton_, earlier_}.fields(w);
  dem::DemCheckpoint::save(bulk_, o);
  if (!o) throw OutputError("coupled belt checkpoint: write failed");
}

void CoupledBelt::load(std::istream& i) {
  char magic[8];
  i.read(magic, 8);
  if (i && std::memcmp(magic, kCoupledMagic, 7) == 0 && magic[7] != kCoupledMagic[7])
    throw InputError(
        "restart file: its coupled belt state has layout " + std::string(magic, 8) +
        ", this beltlab reads " + std::string(kCoupledMagic, 8) +
        " (the modified Newton's held factorisation is saved since then); an older beltlab "
        "wrote it: resume it with that version or run the scene again");
  if (!i || std::memcmp(magic, kCoupledMagic, 8) != 0)
    throw InputError("restart file: its solver state is not a coupled belt's (bad magic)");
  io::BinaryReader r(i, "restart file: coupled belt state");
  r(steps_);
  Eigen::VectorXd x, v, a;
  r(x);
  r(v);
  r(a);
  const double t = r.get<double>();
  const Eigen::Index n = belt_->position().size();
  if (x.size() != n || v.size() != n || a.size() != n)
    r.fail("a belt of " + std::to_string(x.size()) + " dofs, the scene's has " + std::to_string(n));
  belt_->restore(x, v, a, t);
  RollFrictionHistory{contact_}.fields(r);
  coupling_->load_state(r);
  load_held_factorisation(r, newton_, belt_->reuse_key(options_.fem_dt_s), n);
  // What the restart file counted minus what this process counted before its first coupled
  // step (the forming steps, repeated identically, and the held matrix's factorisation just
  // done): the counts of the earlier parts.
  CarriedSolverCounts carried{newton_, {}};
  carried.fields(r);
  earlier_ = carried.earlier;
  dem::DemCheckpoint::load(bulk_, i);
}

void CoupledBelt::record_run_end(io::RunRecord& rec, const fem::BeltModel& model,
                                 const Eigen::VectorXd& x,
                                 std::chrono::steady_clock::time_point start) const {
  record_coupled_run_end(rec, model, x, newton_, start, bulk_, earlier_,
                         ctx_.checkpoints().earlier_wall_time_s());
  ctx_.progress().finish();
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
    toml::table t = roll_row(rolls[r]);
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
  rec.set("energy_work_belt_contacts_J", bal.work_belt_contacts_J, "J");
  rec.set("energy_stored_change_J", bal.stored_change_J(), "J");
  rec.set("energy_dissipated_J", bal.dissipated_J(), "J");
  rec.set("energy_bulk_dissipated_J", bal.bulk_dissipated_J, "J");
  rec.set("energy_transfer_loss_J", bal.transfer_loss_J(), "J");
  rec.set("newton_iterations_coupled", newton_iterations);
  // Where the belt's time goes: its residual (and tangent) evaluations against its linear solves.
  rec.set("fem_residual_evaluations_coupled", coupled.fem_residual_evaluations());
  rec.set("fem_assemble_time_s", coupled.newton_assemble_seconds(), "s");
  rec.set("fem_linear_solve_time_s", coupled.newton_solve_seconds(), "s");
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
                            std::chrono::steady_clock::time_point start, const dem::DemSystem& bulk,
                            const BeltSolverCounts& earlier, double earlier_wall_time_s) {
  record_belt_run_end(rec, model, x, newton, start, earlier, earlier_wall_time_s);
  const double wall_s = rec.real("wall_time_s");
  rec.stats.wall_time_s = wall_s;
  if (wall_s > 0)
    rec.stats.particle_steps_per_s =
        static_cast<double>(bulk.particles().size()) * bulk.step_count() / wall_s;
}

}  // namespace beltlab::fullmodel
