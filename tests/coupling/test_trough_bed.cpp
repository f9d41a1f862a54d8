// Coupling verification: Hettler's rig loaded with a bed of particles at
// belt speed 0. Once the bed has settled, the rolls carry the belt and the bulk and nothing
// else: the sum of the roll reactions equals the belt's weight plus the weight of the particles
// on it. The force the DEM sends equals the load the FEM receives (round-off), and the energy
// budget closes. The scene is the shipped data/scenes/trough.toml, made cheap: 40 mm particles,
// half the DIN cross section (about 1000 particles), frictionless roll axes (a symmetric tangent:
// CHOLMOD), restitution 0.2 (the bed comes to rest sooner), 0.4 s of settling and a 0.1 s window
// (about 150 s on 2 cores).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "fullmodel/fullmodel.hpp"
#include "fullmodel/scenes/trough_bulk.hpp"

using namespace beltlab;

namespace {

/// The cheap variant of the shipped trough scene shared by these tests, with `extra` overrides.
std::shared_ptr<const io::SceneConfig> small_trough(std::vector<io::Override> extra) {
  std::vector<io::Override> o = {{"contact.friction", "0"},        {"bulk.diameters", "[0.04]"},
                                 {"bulk.mass_fractions", "[1.0]"}, {"bulk.fill", "0.5"},
                                 {"pairs.0.restitution", "0.2"},   {"pairs.1.restitution", "0.2"},
                                 {"coupling.fem_dt", "5e-4"}};
  o.insert(o.end(), extra.begin(), extra.end());
  return fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/trough.toml", o);
}

}  // namespace

TEST_CASE("coupling: a settled bed on the trough loads the rolls with belt and bulk weight",
          "[coupling][trough][two_cores]") {
  auto s = small_trough({{"belt.speed", "0"},
                         {"run.settle_time", "0.4"},
                         {"run.transport_time", "0.1"},
                         {"run.measure_time", "0.1"}});
  const io::RunRecord r = fullmodel::run_scene(s, {.threads = 2});
  const double belt = r.real("belt_weight_N"), bulk = r.real("bulk_weight_on_belt_N");
  INFO("rolls " << r.real("roll_reaction_sum_N") << " N, belt " << belt << " N, bulk " << bulk
                << " N, particles " << r.stats.particles);
  CHECK(r.real("particles_fallen_off") == 0);
  CHECK(bulk > 0.9 * r.real("bulk_weight_N"));
  // Within 0.5 %. The residual is the bed's motion left after 0.4 s (its settling and
  // the belt's oscillation, averaged over the 0.1 s window): measured 0.14 % here, 0.025 % with
  // 0.6 s of settling and a 0.2 s window.
  CHECK(std::abs(r.real("roll_reaction_error")) < 0.005);
  // Both lumpings are partitions of unity: round-off only.
  CHECK(r.real("force_balance_error") < 1e-12);
  // The energy budget over the window, the rolls' work on the belt counted: the residual is the
  // belt integrator's (rho_inf = 1: none) and round-off. Measured 1.9e-5 (-0.34 % before the
  // rolls' penalty energy and friction were counted); 1e-3 flags any term missing from the
  // budget that is 0.1 % of the largest.
  CHECK(std::abs(r.real("energy_balance_error")) < 1e-3);
  // Krause-Hettler at the bed's own load: the DIN section (here twice the inserted half section)
  // at the density that gives the bed's weight per metre of the 2 m period (round-off: 1e-12).
  const double section_m2 = r.real("bulk_cross_section_m2") / 0.5;
  const double rho = r.config->root().sub("bulk").real("bulk_density");
  const double g = 9.81;  // the scene's gravity (data/scenes/trough.toml)
  CHECK(r.real("krause_hettler_bulk_density_at_bed_load_kg_m3") ==
        Approx(rho * (bulk / 2.0) / (rho * g * section_m2)).epsilon(1e-12));
}

TEST_CASE("coupling: force and energy balances of a short loaded trough run at 1 m/s",
          "[coupling][trough][two_cores]") {
  // Loading for 0.25 s (the bed need not be at rest: the balances hold in any state), then the
  // belt runs at 1 m/s for 0.1 s, all of it the window, with the transport's own DEM step
  // (run.transport_impact_speed, as the shipped scene): the balances must close across the
  // change of sub-cycles.
  const double v_impact = 0.2;  // m/s
  auto s = small_trough({{"belt.speed", "1"},
                         {"run.settle_time", "0.25"},
                         {"run.transport_time", "0.1"},
                         {"run.measure_time", "0.1"},
                         {"run.transport_impact_speed", std::to_string(v_impact)}});
  const io::RunRecord r = fullmodel::run_scene(s, {.threads = 2});
  {
    // The transport's step against Hertz theory (Johnson 1985, eq. 11.24): the fewest whole
    // sub-cycles of the FEM step with dt_D <= min(0.2 dt_R, t_c(v) / 20), t_c of the stiffest
    // pair, grit on grit (40 mm spheres; grit on belt lasts longer, softer E* / m* ratio).
    const auto root = r.config->root();
    const double E = root.sub("materials").sub("grit").real("youngs_modulus"),
                 nu = root.sub("materials").sub("grit").real("poisson_ratio");
    const double radius = 0.02, rho = r.real("particle_density_kg_m3");
    const double m_eff = 0.5 * rho * 4.0 / 3.0 * M_PI * std::pow(radius, 3), r_eff = 0.5 * radius;
    const double E_eff = E / (2 * (1 - nu * nu));
    const double t_c = 2.868 * std::pow(m_eff * m_eff / (r_eff * E_eff * E_eff * v_impact), 0.2);
    const double limit = std::min(0.2 * r.real("dt_rayleigh_s"), t_c / 20);
    const double k = r.real("transport_subcycles"), fem_dt = r.real("fem_dt_s");
    INFO("sub-cycles: loading " << r.real("subcycles") << ", transport " << k << "; limit " << limit
                                << " s, t_c " << t_c << " s");
    CHECK(k < r.real("subcycles"));  // 0.2 m/s against the loading's 1 m/s: a longer step
    // 1e-9: the step's round-off against the limit; k - 1 sub-cycles would exceed it.
    CHECK(fem_dt / k <= limit * (1 + 1e-9));
    CHECK(fem_dt / (k - 1) > limit);
    CHECK(r.real("transport_dem_dt_s") == Approx(fem_dt / k).epsilon(1e-12));
    CHECK(r.real("dem_max_impact_speed_loading_m_s") > 0);
    CHECK(r.real("dem_max_impact_speed_transport_m_s") > 0);
    // The run warns exactly when the transport's fastest impact outran the declared speed.
    bool warned = false;
    for (const auto& w : r.warnings)
      warned = warned || w.find("exceeds run.transport_impact_speed") != std::string::npos;
    INFO("fastest transport impact " << r.real("dem_max_impact_speed_transport_m_s") << " m/s");
    CHECK(warned == (r.real("dem_max_impact_speed_transport_m_s") > v_impact));
  }
  INFO("energy error " << r.real("energy_balance_error") << ", transfer error "
                       << r.real("energy_transfer_error") << ", impulse error "
                       << r.real("impulse_balance_error"));
  CHECK(r.real("force_balance_error") < 1e-12);  // partitions of unity: round-off
  // Work in (gravity, drive, pretension, the rolls on the belt) = stored + dissipated: the
  // residual is round-off. Measured 1.1e-6 (-0.09 % before the rolls' work was counted); 1e-3
  // flags a missing term of 0.1 % of the largest.
  CHECK(std::abs(r.real("energy_balance_error")) < 1e-3);
  // The impulse the FEM received against what the DEM sent over the window differs by the
  // one-step lag and the linearisation: measured 0.34 %; 2 % flags a lost or doubled load.
  CHECK(r.real("impulse_balance_error") < 0.02);
  // The transfer loss (the K dt dashpot of the staggered step) stays a small part of the work
  // the bulk does on the belt: measured 4 %; 20 % would mean an unresolved contact mode.
  CHECK(r.real("energy_transfer_error") < 0.2);
  CHECK(r.real("energy_transfer_loss_J") >= -1e-9);  // a dashpot only removes energy
}

TEST_CASE("trough: the inserted bulk starts clear of the belt", "[coupling][trough][two_cores]") {
  // The shipped trough's 27 k particles (15-20 mm), run for a few coupled steps with the
  // stability guard's overlap limit at 2 % of R*: a particle placed into the belt (where it rises
  // over the middle roll's edge, which the side-belt line misses) starts with an overlap of
  // several per cent of R* and stops the run ("overlap blow-up"; before the wall test in
  // insert_trough_bulk the shipped trough stopped at 0.40 R* after 150 steps even at a 0.2
  // limit). Particles inserted at rest and touching overlap by g dt^2 ~ 1e-8 m after a step.
  auto s = fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/trough.toml",
                                 {{"dem.max_overlap_ratio", "0.02"},
                                  {"run.settle_time", "0.002"},
                                  {"run.transport_time", "0.001"},
                                  {"run.measure_time", "0.0005"}});
  const io::RunRecord r = fullmodel::run_scene(s, {.threads = 2});
  CHECK(r.real("particles_inserted") > 25000);
  CHECK(r.real("lost_particles") == 0);
  bool warned = false;
  for (const auto& w : r.warnings)
    warned = warned || w.find("touching the belt") != std::string::npos;
  CHECK(warned);  // the candidates it left out are reported
}

TEST_CASE("trough: particles fallen off the belt are parked, their x motion kept",
          "[coupling][trough][two_cores]") {
  // park_fallen_particles (trough and slice): below the level, the vertical and lateral
  // velocity and the spin go (in free fall they would outrun the neighbour-list skin and force
  // a rebuild every step); the x velocity stays, so the bulk's x momentum is untouched. Above
  // the level nothing changes.
  dem::ParticleArrays p;
  p.add(Vec3(0.1, 0.0, -0.5), Vec3(2.0, 0.3, -4.0), Vec3(1, 2, 3), 0.01, 2500, 0);  // fallen
  p.add(Vec3(0.2, 0.0, 0.1), Vec3(2.0, 0.3, -4.0), Vec3(1, 2, 3), 0.01, 2500, 0);   // on belt
  CHECK(fullmodel::park_fallen_particles(p, -0.2) == 1);
  CHECK(p.velocity[0] == Vec3(2.0, 0.0, 0.0));
  CHECK(p.omega[0] == Vec3::Zero());
  CHECK(p.velocity[1] == Vec3(2.0, 0.3, -4.0));
  CHECK(p.omega[1] == Vec3(1, 2, 3));
}
