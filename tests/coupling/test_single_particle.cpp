// Coupling verification: one particle resting on a pretensioned belt span.
// At rest, the coupled belt must carry the particle's weight exactly as a static FEM load at the
// contact point would: the deflection under the particle equals that of a static solve of the
// same shell under a point load m g there. The force the DEM sends must be the force the FEM
// receives, and the energy budget of the coupled run must close.
#include <catch2/catch.hpp>
#include <cmath>

#include "../fem/fem_test_support.hpp"
#include "fullmodel/coupling/belt_bulk_coupling.hpp"
#include "fullmodel/coupling/fem_step_choice.hpp"
#include "fullmodel/fem/belt_surface.hpp"
#include "fullmodel/fem/generalized_alpha.hpp"

using namespace beltlab;

namespace {

struct Span {
  static constexpr double L = 1.0, b = 0.2, T = 500.0;  // m, m, N
  fem::BeltModel model;
  fem::BeltProblem prob;
  Eigen::VectorXd pull, x;
  explicit Span(double kelvin_voigt_s)
      : model(fem::BeltMesh(fem::test::strip(L, b, 10, 4)), material(kelvin_voigt_s)), prob(model) {
    const auto& mesh = model.mesh();
    // Simply supported ends, pulled at the end.
    fem::test::simply_support(prob);
    pull = model.end_line_load(1, Vec3(T / b, 0, 0));
    x = mesh.reference();
    prob.dead_load = pull;
    fem::NewtonSolver newton;
    prob.solve_static(newton, x, 1, "pretension");
  }
  static fem::BeltMaterial material(double tau) {
    // A fabric-like membrane (E t = 2 MN/m) with a little bending stiffness; density 1000.
    auto m = fem::test::material(2.0, 2.0, 1.0, 0.0, 2e8, 0.01, 1000.0);
    m.kelvin_voigt_time_s = tau;
    return m;
  }
};

}  // namespace

TEST_CASE("coupling: a particle resting on a span deflects it as a static point load",
          "[coupling]") {
  const double R = 0.02, mass = 1.0, g = 9.81;
  // Kelvin-Voigt time 8 ms: the first span mode (about 50 rad/s) is damped at zeta = 0.2, so
  // that the coupled system settles within the simulated 1.5 s (e^-(zeta w t) ~ 1e-6).
  Span span(0.008);
  const auto& model = span.model;
  const fem::BeltSurface surface(model.mesh());
  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * model.material().thickness_m;
  const coupling::SurfaceTransfer transfer(surface, span.x, to);

  // The DEM: one particle above the centre node, resting on the top cover.
  dem::MaterialTable mt;
  const int pm = mt.add_material({"particle", 1000, 1e8, 0.3});
  const int bm = mt.add_material({"belt", 1100, 1e8, 0.3});
  dem::PairProperties pp;
  pp.restitution = 0.3;
  pp.friction = 0.5;
  mt.set_pair(pm, pm, pp);
  mt.set_pair(pm, bm, pp);
  dem::DemOptions o;
  o.gravity = Vec3(0, 0, -g);
  o.domain_min = Vec3(-0.1, -0.1, -0.5);
  o.domain_max = Vec3(1.1, 0.3, 0.5);
  o.skin = 0.004;
  dem::DemSystem bulk(o, mt);
  std::vector<Vec3> nodes, vel;
  transfer.dem_nodes(span.x, Eigen::VectorXd::Zero(span.x.size()), nodes, vel);
  auto wall = std::make_unique<dem::MeshWall>(nodes, transfer.triangles());
  wall->set_material(bm);
  const int wi = bulk.add_wall(std::move(wall));
  const double rho = mass / (4.0 / 3.0 * M_PI * R * R * R);
  // The strip's mid-surface spans y in [-b/2, b/2] (parameter eta - b/2): its centre is y = 0.
  bulk.particles().add(Vec3(0.5 * Span::L, 0.0, to.offset_m + R), Vec3::Zero(), Vec3::Zero(), R,
                       rho, pm);

  // Coupled run. The belt's own loads: the pretension (no belt weight: the particle is the
  // only load, so the comparison isolates the transfer).
  span.prob.base_load = span.pull;
  span.prob.dead_load.setZero();
  SECTION("deflection, force transfer and energy balance") {
    // rho_inf = 1 (trapezoidal rule): no numerical dissipation, so that the energy balance
    // closes on measured terms only (at 0.8 it leaves 3.5 % to the integrator).
    const double rho_inf = 1.0;
    fem::GeneralizedAlpha belt(span.prob, rho_inf);
    belt.start(span.x, Eigen::VectorXd::Zero(span.x.size()));
    fem::NewtonSolver newton;
    // Contact period 2 pi sqrt(m/k) = 16 ms at k = 1.5e5 N/m (Hertz at m g): 5e-5 s is 1/320.
    const double dem_dt = 5e-5;
    // The automatic FEM step (coupling::choose_fem_step) at the scenes' default target,
    // omega dt_F = 1 (coupling.contact_omega_dt): this run checks that the coupling is accurate
    // there. The estimate by hand: the particle lands at most at
    // dem.impact_speed 1 m/s (free fall from its 25 mm above the mid-surface: 0.7 m/s);
    // Hertz with E* = 1e8 / (2 (1 - 0.3^2)) = 5.4945e7 Pa, R = 20 mm, m = 1 kg gives
    // delta_max = (15 m v^2 / (16 E* sqrt R))^0.4 = 1.7085 mm and k = 2 E* sqrt(R delta_max) =
    // 6.4236e5 N/m; the belt's 2 kg over 55 surface nodes (plus the pretension's 0.1 % stretch)
    // gives m_node = 36.4 g, omega = 4204 rad/s, and floor(1 / omega / 5e-5) = 4 DEM steps.
    coupling::FemStepOptions fo;
    fo.omega_dt_target = 1.0;
    fo.impact_speed_m_s = 1.0;
    const coupling::FemStepChoice choice = coupling::choose_fem_step(
        bulk, wi, surface.positions(span.x), surface.node_areas(span.x),
        model.material().density_kg_m3 * model.material().thickness_m, dem_dt, fo);
    CHECK(choice.criterion == "bulk_contact");
    CHECK(choice.landing_speed_source == "dem.impact_speed");
    // One particle: one on its node (a monolayer would put 2.6 on the node's area).
    CHECK(choice.particles_per_node == 1.0);
    CHECK(choice.contact_stiffness_N_m == Approx(6.4236e5).epsilon(1e-4));  // 5 digits by hand
    // The stretch under pretension changes the area by about 1e-3 (E t = 2 MN/m, 2.5 kN/m).
    CHECK(choice.node_mass_kg == Approx(2.0 / 55).epsilon(3e-3));
    CHECK(choice.subcycles == 4);
    CHECK(choice.dt_s == Approx(2e-4).epsilon(1e-12));
    // The step at which this case chatters (1 ms: the force at rest off by 3 % at rho_inf = 0,
    // unstable at 0.5-1, measured when the test was written) is one the estimate flags.
    CHECK(choice.contact_omega_rad_s * 1e-3 > 2.0);
    coupling::CouplingOptions co;
    co.fem_dt_s = choice.dt_s;
    co.max_dem_dt_s = dem_dt;
    co.rho_infinity = rho_inf;
    coupling::BeltBulkCoupling coupled(span.prob, belt, newton, transfer, bulk, wi, co);
    coupled.start();

    for (int k = 0; k < 7500; ++k) coupled.step();

    const auto mid = model.mesh().sample(0.5 * Span::L, 0.5 * Span::b);
    const double w_coupled = model.mesh().point(belt.position(), mid).z();

    // The same span, statically loaded by m g at the contact point.
    Eigen::VectorXd xs = span.x;
    fem::BeltProblem stat(model);
    stat.fixed = span.prob.fixed;
    stat.base_load = span.pull;
    stat.dead_load = model.point_loads({mid}, {Vec3(0, 0, -mass * g)});
    fem::NewtonSolver newton_static;
    stat.solve_static(newton_static, xs, 2, "point load");
    const double w_static = model.mesh().point(xs, mid).z();
    INFO("rho_inf " << rho_inf << ": coupled " << w_coupled << " m, static " << w_static << " m");
    // Within 1 %. At rest the only difference is the residual motion (decayed to
    // ~1e-6) and where the weight lands: the particle sits over the centre node, so the lumping
    // puts its weight on that node, the static load's point.
    CHECK(w_static < -1e-3);
    CHECK(std::abs(w_coupled - w_static) <= 0.01 * std::abs(w_static));
    // The bulk force on the belt equals the particle's weight at rest (the DEM side).
    CHECK(coupled.bulk_force().z() == Approx(-mass * g).epsilon(1e-3));
    // Force sent = force received: both lumpings are partitions of unity, so only round-off.
    const auto& bal = coupled.balance();
    CHECK(bal.max_force_transfer_error < 1e-12);
    // Energy: the particle's fall into the dimple (potential) ends up in belt strain energy and
    // dissipation (a dead load applied at once: half of m g w is dissipated, as for any
    // suddenly applied load). The residual is the integrator's (numerical damping at
    // rho_inf < 1, none at 1); 2 % of the work in bounds it.
    INFO("work in " << bal.work_in_J() << " J, stored " << bal.stored_change_J()
                    << " J, dissipated " << bal.dissipated_J() << " J, transfer "
                    << bal.energy_transfer_error() << ", error " << bal.energy_error()
                    << "; belt loads " << bal.work_belt_loads_J << " gravity bulk "
                    << bal.work_gravity_bulk_J << " drive " << bal.work_drive_J << " belt kin "
                    << bal.belt_kinetic_J << " belt el " << bal.belt_elastic_J << " bulk kin "
                    << bal.bulk_kinetic_J << " bulk el " << bal.bulk_elastic_J << " belt damp "
                    << bal.belt_damping_J << " bulk diss " << bal.bulk_dissipated_J << " Wdem "
                    << bal.work_bulk_on_belt_dem_J << " Wfem " << bal.work_bulk_on_belt_fem_J);
    CHECK(std::abs(bal.energy_error()) < 0.02);
    CHECK(bal.bulk_dissipated_J >= 0);
    // The run is stable and its contact mode resolved: the diagnostic the scenes warn with
    // (above 2) must agree. Measured 0.62 here (the elastic figure; at dt_F = 1 ms the same case
    // chatters). The estimate is conservative here: it assumes a 1 m/s impact where the
    // particle drops from touching at rest (estimate 0.84 at 0.2 ms).
    INFO("contact mode omega dt_F = " << coupled.max_contact_omega_dt() << ", estimate "
                                      << choice.omega_dt());
    CHECK(coupled.max_contact_omega_dt() < 2.0);
    CHECK(coupled.max_contact_omega_dt() <= choice.omega_dt());
  }
}
