#include "belt_bulk_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/options_validity.hpp"
#include "fem_step_choice.hpp"

namespace beltlab::coupling {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

bool CouplingOptions::IsValid(std::string* why) const {
  if (!(fem_dt_s > 0 && fem_dt_s < 1))
    return invalid(why,
                   "coupling FEM time step " + std::to_string(fem_dt_s) + " s: allowed (0, 1) s");
  if (!(max_dem_dt_s > 0))
    return invalid(why, "coupling: the DEM time step must be known (> 0 s) before coupling");
  if (!(rho_infinity >= 0 && rho_infinity <= 1))
    return invalid(why, "coupling: generalised-alpha rho_inf " + std::to_string(rho_infinity) +
                            ": allowed [0, 1]");
  if (fem_dt_s / max_dem_dt_s > 1e6)
    return invalid(why, "coupling: more than 1e6 DEM sub-cycles per FEM step (dt_F / dt_D = " +
                            std::to_string(fem_dt_s / max_dem_dt_s) + "); lower the FEM step");
  return true;
}

int CouplingOptions::subcycles() const {
  // The 1e-9 guards against ceil(4.0000000001): a ratio that is whole up to round-off.
  return std::max(1, static_cast<int>(std::ceil(fem_dt_s / max_dem_dt_s - 1e-9)));
}

double CouplingBalance::work_in_J() const {
  return work_belt_loads_J + work_gravity_bulk_J + work_drive_J + work_other_walls_J +
         work_belt_contacts_J;
}
double CouplingBalance::stored_change_J() const {
  return belt_kinetic_J + belt_elastic_J + bulk_kinetic_J + bulk_elastic_J;
}
double CouplingBalance::dissipated_J() const {
  return belt_damping_J + bulk_dissipated_J + transfer_loss_J();
}

double CouplingBalance::energy_error() const {
  const double terms[] = {work_belt_loads_J,  work_gravity_bulk_J,  work_drive_J,
                          work_other_walls_J, work_belt_contacts_J, belt_kinetic_J,
                          belt_elastic_J,     bulk_kinetic_J,       bulk_elastic_J,
                          belt_damping_J,     bulk_dissipated_J};
  double sum = 0;
  for (double t : terms) sum += std::abs(t);
  const double scale = std::max({std::abs(work_in_J()), 0.1 * sum, 1e-12});
  return (work_in_J() - stored_change_J() - dissipated_J()) / scale;
}

double CouplingBalance::energy_transfer_error() const {
  const double s =
      std::max({std::abs(work_bulk_on_belt_dem_J), std::abs(work_bulk_on_belt_fem_J), 1e-12});
  return transfer_loss_J() / s;
}

BeltBulkCoupling::BeltBulkCoupling(fem::BeltProblem& problem, fem::GeneralizedAlpha& belt,
                                   fem::NewtonSolver& newton, const SurfaceTransfer& transfer,
                                   dem::DemSystem& bulk, int mesh_wall_index,
                                   CouplingOptions options)
    : prob_(problem),
      belt_(belt),
      newton_(newton),
      transfer_(transfer),
      bulk_(bulk),
      wall_(dynamic_cast<dem::MeshWall&>(bulk.wall(mesh_wall_index))),
      wall_index_(mesh_wall_index),
      opt_(options),
      load_(problem.model(), transfer.surface().samples()) {
  std::string why;
  if (!opt_.IsValid(&why)) throw InputError(why);
  if (wall_.nodes().size() != transfer.node_count())
    throw std::invalid_argument("BeltBulkCoupling: the mesh wall has " +
                                std::to_string(wall_.nodes().size()) + " nodes, the transfer " +
                                std::to_string(transfer.node_count()));
  subcycles_ = opt_.subcycles();
  dem_dt_ = opt_.fem_dt_s / subcycles_;
}

void BeltBulkCoupling::set_subcycles(int k) {
  if (k < 1)
    throw std::invalid_argument("BeltBulkCoupling::set_subcycles: " + std::to_string(k) +
                                " sub-cycles, allowed 1 or more");
  subcycles_ = k;
  dem_dt_ = opt_.fem_dt_s / k;
  bulk_.set_dt(dem_dt_);
}

BeltBulkCoupling::~BeltBulkCoupling() {
  auto& c = prob_.contributions;
  c.erase(std::remove(c.begin(), c.end(), &load_), c.end());
  // The works measured for this coupling's balance are not the integrator's to pay for after it.
  belt_.measure_work_of({});
  belt_.measure_damping_work(false);
}

BeltBulkCoupling::BeltEnergy BeltBulkCoupling::belt_energy() const {
  const auto& model = prob_.model();
  const Eigen::VectorXd &x = belt_.position(), &v = belt_.velocity();
  BeltEnergy e;
  e.kinetic = 0.5 * v.dot(model.mass() * v);
  Eigen::VectorXd f_elastic;
  e.elastic = model.internal_forces(x, nullptr, f_elastic, nullptr);
  return e;
}

BeltBulkCoupling::BulkEnergy BeltBulkCoupling::bulk_energy() const {
  const auto e = bulk_.motion_energy();
  // The contacts' elastic energy as the last sub-cycle's force evaluation summed it (step()
  // asks for it), at the positions the step ended with; a pass over every contact where no
  // step has summed it yet (start(), a resumed run's first balance).
  return {e.kinetic + e.rotational, bulk_.elastic_energy_after_step(), e.potential};
}

void BeltBulkCoupling::reset_balance() {
  bal_ = CouplingBalance{};
  belt_e_ = belt_energy();
  bulk_e_ = bulk_energy();
}

CouplingBalance BeltBulkCoupling::balance() const {
  // bal_ holds the path integrals (works, damping, the bulk's dissipation without its stored
  // change); belt_e_ and bulk_e_ the energies at the reset.
  CouplingBalance b = bal_;
  const BeltEnergy be = belt_energy();
  const BulkEnergy ke = bulk_energy();
  b.belt_kinetic_J = be.kinetic - belt_e_.kinetic;
  b.belt_elastic_J = be.elastic - belt_e_.elastic;
  b.bulk_kinetic_J = ke.kinetic - bulk_e_.kinetic;
  b.bulk_elastic_J = ke.elastic - bulk_e_.elastic;
  b.work_gravity_bulk_J = -(ke.potential - bulk_e_.potential);
  b.bulk_dissipated_J = bulk_dissipated_J(ke);
  return b;
}

double BeltBulkCoupling::bulk_dissipated_J(const BulkEnergy& now) const {
  // The bulk's budget: work of the belt (its deformation and surface motion), of the other
  // walls and of gravity, minus its change of energy, is what its contacts dissipated.
  const double work_gravity = -(now.potential - bulk_e_.potential);
  return bal_.bulk_dissipated_J +
         (work_gravity - (now.kinetic - bulk_e_.kinetic) - (now.elastic - bulk_e_.elastic));
}

template <class Self, class Visit>
void BeltBulkCoupling::visit_state(Self& c, Visit&& visit) {
  visit(c.bulk_load_);
  visit(c.nodes_);
  visit(c.node_velocity_);
  visit(c.window_node_forces_);
  visit(c.window_force_);
  visit(c.window_drive_power_);
  auto& b = c.bal_;
  for (auto* d :
       {&b.max_force_transfer_error, &b.work_bulk_on_belt_dem_J, &b.work_bulk_on_belt_fem_J,
        &b.work_belt_loads_J, &b.work_gravity_bulk_J, &b.work_drive_J, &b.work_other_walls_J,
        &b.work_belt_contacts_J, &b.belt_kinetic_J, &b.belt_elastic_J, &b.bulk_kinetic_J,
        &b.bulk_elastic_J, &b.belt_damping_J, &b.bulk_dissipated_J})
    visit(*d);
  visit(b.impulse_sent_N_s);
  visit(b.impulse_received_N_s);
  visit(c.belt_e_);
  visit(c.bulk_e_);
  for (auto* d : {&c.fem_s_, &c.dem_s_, &c.transfer_s_, &c.newton_assemble_s_, &c.newton_solve_s_,
                  &c.max_omega_dt_})
    visit(*d);
  visit(c.factorisations_);
  visit(c.residual_evaluations_);
}

void BeltBulkCoupling::save_state(io::BinaryWriter& out) const {
  visit_state(*this, out);
  load_.save_state(out);
}

void BeltBulkCoupling::load_state(io::BinaryReader& in) {
  visit_state(*this, in);
  const std::size_t nn = transfer_.node_count(), ns = transfer_.surface().node_count();
  if (nodes_.size() != nn || node_velocity_.size() != nn || window_node_forces_.size() != ns ||
      bulk_load_.size() != own_load_.size())
    in.fail("the coupling state does not fit this scene's belt (" + std::to_string(nodes_.size()) +
            " mesh nodes, the scene " + std::to_string(nn) + ")");
  load_.load_state(in);
}

void BeltBulkCoupling::start() {
  own_load_ = prob_.base_load + prob_.dead_load;
  bulk_load_ = Eigen::VectorXd::Zero(own_load_.size());
  const std::size_t ns = transfer_.surface().node_count();
  window_node_forces_.assign(ns, Vec3::Zero());
  window_force_ = Vec3::Zero();
  std::vector<Eigen::Matrix3d> stiffness(ns, Eigen::Matrix3d::Zero());
  // A bed already resting on the still belt (the scene stepped the DEM on this mesh before
  // start): its last step's forces and contact stiffness are the first window's load, so that
  // the belt does not start unloaded under it (the pipe scene measured a +-30 % swing of the
  // roll forces, lightly damped, when it did). Zero where no particle touches the belt yet.
  if (wall_.nodal_forces().size() == transfer_.node_count() &&
      wall_.nodal_stiffness().size() == transfer_.node_count()) {
    for (const auto& f : wall_.nodal_forces()) window_force_ += f;
    window_node_forces_ = transfer_.fold(wall_.nodal_forces());
    stiffness = transfer_.fold(wall_.nodal_stiffness());
    bulk_load_ = transfer_.surface().nodal_loads(prob_.model(), window_node_forces_);
  }
  load_.set(window_node_forces_, stiffness, transfer_.surface().positions(belt_.position()));
  node_mass_ = belt_node_masses(prob_.model(), transfer_.surface(), belt_.position());
  if (!load_registered_) prob_.contributions.push_back(&load_);
  load_registered_ = true;
  // The work of every other contribution (rolls, self-contact, end moments) enters the balance;
  // the bulk load's is the transfer's (work_bulk_on_belt_fem_J).
  std::vector<const fem::ForceContribution*> measured;
  for (const auto* c : prob_.contributions)
    if (c != &load_) measured.push_back(c);
  belt_.measure_work_of(std::move(measured));
  // The belt's damping work enters as the bulk's dissipation does. On a moving belt f(x, v) -
  // f(x, 0) also holds the Coriolis force, whose work is zero on a periodic belt and, with open
  // ends, the kinetic energy the belt carries out through them.
  belt_.measure_damping_work(true);
  transfer_.dem_nodes(belt_.position(), belt_.velocity(), nodes_, node_velocity_);
  wall_.set_nodes(nodes_, node_velocity_);
  bulk_.set_dt(dem_dt_);
  bulk_.invalidate();
  reset_balance();
}

CouplingStepReport BeltBulkCoupling::step() {
  CouplingStepReport rep;
  const double dt = opt_.fem_dt_s;

  // 1. The belt, under its own loads and the bulk load of the last window (load_).
  auto t0 = std::chrono::steady_clock::now();
  const Eigen::VectorXd x0 = belt_.position(), v0 = belt_.velocity();
  const auto& surface = transfer_.surface();
  const std::vector<Vec3> mid0 = surface.positions(x0);
  const std::vector<Vec3> f0 = load_.node_forces(x0);
  prob_.base_load = own_load_;
  const auto nr = belt_.step(newton_, dt, 0.0);
  rep.newton_iterations = nr.iterations;
  rep.factorisations = nr.factorisations;
  rep.residual_evaluations = nr.residual_evaluations;
  factorisations_ += nr.factorisations;
  residual_evaluations_ += nr.residual_evaluations;
  newton_assemble_s_ += nr.assemble_s;
  newton_solve_s_ += nr.solve_s;
  const Eigen::VectorXd dx = belt_.position() - x0;
  bal_.work_belt_loads_J += own_load_.dot(dx);
  {
    // The linearised bulk load changes linearly with the node positions over the step, so the
    // trapezoidal rule gives its work and impulse exactly.
    const std::vector<Vec3> mid1 = surface.positions(belt_.position());
    const std::vector<Vec3> f1 = load_.node_forces(belt_.position());
    for (std::size_t k = 0; k < mid1.size(); ++k) {
      const Vec3 fm = 0.5 * (f0[k] + f1[k]);
      bal_.work_bulk_on_belt_fem_J += fm.dot(mid1[k] - mid0[k]);
      bal_.impulse_received_N_s += fm * dt;
    }
  }
  bal_.belt_damping_J += belt_.damping_work_J();
  bal_.work_belt_contacts_J += belt_.measured_work_J();
  rep.fem_s = seconds_since(t0);

  // 2. The bulk sub-cycles over the same interval, the mesh moving at constant velocity.
  t0 = std::chrono::steady_clock::now();
  std::vector<Vec3> p1, v1_unused;
  transfer_.dem_nodes(belt_.position(), belt_.velocity(), p1, v1_unused);
  const std::size_t nn = p1.size();
  std::vector<Vec3> mesh_velocity(nn), pos(nn), force_sum(nn, Vec3::Zero());
  std::vector<Eigen::Matrix3d> stiffness_sum(nn, Eigen::Matrix3d::Zero());
  std::vector<double> elastic_sum(nn, 0.0);
  for (std::size_t k = 0; k < nn; ++k) mesh_velocity[k] = (p1[k] - nodes_[k]) / dt;
  double other_walls_power_dt = 0, drive_power_dt = 0, deform_work = 0;
  Vec3 impulse = Vec3::Zero();
  const double h = dem_dt_;
  for (int s = 1; s <= subcycles_; ++s) {
    const double a = static_cast<double>(s) / subcycles_;
    for (std::size_t k = 0; k < nn; ++k) pos[k] = nodes_[k] + a * (p1[k] - nodes_[k]);
    wall_.set_nodes(pos, mesh_velocity);
    if (s == subcycles_) bulk_.request_elastic_energy();  // for bulk_energy() after the step
    bulk_.step();
    const auto& f = wall_.nodal_forces();
    const auto& stiff = wall_.nodal_stiffness();
    const auto& elastic = wall_.nodal_elastic_stiffness();
    double deform_power = 0;
    for (std::size_t k = 0; k < nn; ++k) {
      force_sum[k] += f[k];
      stiffness_sum[k] += stiff[k];
      elastic_sum[k] += elastic[k];
      deform_power += f[k].dot(mesh_velocity[k]);
    }
    deform_work += deform_power * h;
    // wall.power() = F . (mesh velocity + surface velocity) over the contacts: what remains
    // after the mesh's own motion is the power on the belt's surface motion (the drive's).
    drive_power_dt += (wall_.power() - deform_power) * h;
    impulse += wall_.force() * h;
    for (int w = 0; w < bulk_.wall_count(); ++w)
      if (w != wall_index_) other_walls_power_dt += bulk_.wall(w).power() * h;
  }
  rep.dem_steps = subcycles_;
  nodes_ = p1;
  node_velocity_ = mesh_velocity;
  bal_.work_bulk_on_belt_dem_J += deform_work;
  // Power of the particles on a wall is minus the wall's power on the particles.
  bal_.work_drive_J += -drive_power_dt;
  bal_.work_other_walls_J += -other_walls_power_dt;
  bal_.impulse_sent_N_s += impulse;
  window_drive_power_ = -drive_power_dt / dt;
  // The bulk's dissipation without its stored change and gravity's work, which balance() adds
  // from the energies at the reset and now.
  bal_.bulk_dissipated_J += -deform_work - drive_power_dt - other_walls_power_dt;
  rep.dem_s = seconds_since(t0);

  // 3. The window's mean node forces and stiffness become the next FEM step's bulk load.
  t0 = std::chrono::steady_clock::now();
  for (auto& f : force_sum) f /= subcycles_;
  for (auto& k : stiffness_sum) k /= subcycles_;
  window_force_ = Vec3::Zero();
  for (const auto& f : force_sum) window_force_ += f;
  window_node_forces_ = transfer_.fold(force_sum);
  bulk_load_ = surface.nodal_loads(prob_.model(), window_node_forces_);
  // Force sent (the DEM's node forces) against received (the control-point loads).
  Vec3 received;
  for (int c = 0; c < 3; ++c)
    received[c] = bulk_load_(Eigen::seqN(c, bulk_load_.size() / 3, 3)).sum();
  const double sent = window_force_.norm();
  if (sent > 0)
    bal_.max_force_transfer_error =
        std::max(bal_.max_force_transfer_error, (received - window_force_).norm() / sent);
  if (!bulk_load_.allFinite()) {
    std::ostringstream os;
    os << "coupling: non-finite bulk load on the belt at t = " << belt_.time()
       << " s (DEM state diverged)";
    throw InstabilityError(os.str());
  }
  // The window's mean force belongs to the window's mean mesh position, which for the linear
  // motion is the midpoint of its ends: referring it there (not to the end) removes the
  // half-step lag of a mean.
  std::vector<Vec3> mid_window = surface.positions(belt_.position());
  for (std::size_t k = 0; k < mid_window.size(); ++k)
    mid_window[k] = 0.5 * (mid_window[k] + mid0[k]);
  const std::vector<Eigen::Matrix3d> stiffness = transfer_.fold(stiffness_sum);
  // The contact mode from the elastic stiffness (the window's mean, as the FEM sees the load):
  // the linearised load's 1.5 F_n / delta holds the dashpot too, which at the onset of an
  // impact reads hundreds of times any elastic stiffness (docs/coupling.md).
  const std::vector<double> elastic = transfer_.fold(elastic_sum);
  for (std::size_t k = 0; k < elastic.size(); ++k)
    if (node_mass_[k] > 0)
      max_omega_dt_ =
          std::max(max_omega_dt_, std::sqrt(elastic[k] / subcycles_ / node_mass_[k]) * dt);
  load_.set(window_node_forces_, stiffness, std::move(mid_window));
  rep.transfer_s = seconds_since(t0);
  fem_s_ += rep.fem_s;
  dem_s_ += rep.dem_s;
  transfer_s_ += rep.transfer_s;
  return rep;
}

}  // namespace beltlab::coupling
