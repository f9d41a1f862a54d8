#include "fem_step_choice.hpp"

#include <algorithm>
#include <cmath>

#include "belt_bulk_coupling.hpp"
#include "core/options_validity.hpp"
#include "fullmodel/dem/contact_models.hpp"

namespace beltlab::coupling {

std::vector<double> belt_node_masses(const fem::BeltModel& model, const fem::BeltSurface& surface,
                                     const Eigen::VectorXd& x) {
  const double mass_per_area = model.material().density_kg_m3 * model.material().thickness_m;
  std::vector<double> m = surface.node_areas(x);
  for (double& v : m) v *= mass_per_area;
  return m;
}

bool FemStepOptions::IsValid(std::string* why) const {
  if (!(given_dt_s >= 0 && given_dt_s < 1))
    return invalid(why, "coupling.fem_dt = " + std::to_string(given_dt_s) +
                            " s: allowed [0, 1) s (0: automatic)");
  if (!(max_dt_s > 0 && max_dt_s < 1))
    return invalid(why,
                   "coupling.fem_dt_max = " + std::to_string(max_dt_s) + " s: allowed (0, 1) s");
  if (!(omega_dt_target > 0 && omega_dt_target <= 2))
    return invalid(why,
                   "coupling.contact_omega_dt = " + std::to_string(omega_dt_target) +
                       ": allowed (0, 2] (above 2 the contact mode chatters, docs/coupling.md)");
  if (!(impact_speed_m_s >= 0 && std::isfinite(impact_speed_m_s)))
    return invalid(why,
                   "dem.impact_speed = " + std::to_string(impact_speed_m_s) + " m/s: allowed >= 0");
  return true;
}

FemStepChoice choose_fem_step(const dem::DemSystem& bulk, int belt_wall,
                              const std::vector<Vec3>& node_positions,
                              const std::vector<double>& node_area_m2,
                              double belt_mass_per_area_kg_m2, double dem_dt_s,
                              const FemStepOptions& o) {
  FemStepChoice c;
  const auto& p = bulk.particles();
  const Vec3 g = bulk.options().gravity;
  const double g_norm = g.norm();
  const Vec3 up = g_norm > 0 ? Vec3(-g / g_norm) : Vec3::Zero();
  if (p.size() > 0 && !node_positions.empty() && !node_area_m2.empty() &&
      belt_mass_per_area_kg_m2 > 0) {
    // The belt's lowest point along gravity: no particle falls further than to it.
    double belt_low = INFINITY;
    for (const Vec3& n : node_positions) belt_low = std::min(belt_low, n.dot(up));
    double v_fall = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const double h = std::max(0.0, p.position[i].dot(up) - belt_low);
      v_fall = std::max(v_fall, std::sqrt(p.velocity[i].squaredNorm() + 2 * g_norm * h));
    }
    c.landing_speed_m_s = std::max(o.impact_speed_m_s, v_fall);
    c.landing_speed_source = v_fall > o.impact_speed_m_s ? "free fall" : "dem.impact_speed";
    // The mean area a node carries and its belt mass: the body of a fine mesh; on a coarse one
    // (4 elements across) it lies between an edge node's and an interior one's.
    double total = 0;
    for (double a : node_area_m2) total += a;
    const double node_area = total / static_cast<double>(node_area_m2.size());
    c.node_mass_kg = belt_mass_per_area_kg_m2 * node_area;
    // The stiffest node: a layer of particles of one kind landing on it at once, as many as a
    // hexagonal monolayer puts on the node's area (pi / (2 sqrt 3) = 0.907 of it covered), at
    // least one and at most all there are, each at the stiffness of its impact (the normal
    // slot's impact_stiffness; Hertz's grows as R at a given speed, the count as 1/R^2, so the
    // smallest kind gives the stiffest node).
    const int wall_material = bulk.wall(belt_wall).material();
    const bool hertz = bulk.options().law.normal == dem::NormalModel::Hertz;
    for (size_t i = 0; i < p.size(); ++i) {
      const dem::PairCoefficients& pc = bulk.materials().pair(p.material[i], wall_material);
      const double k = hertz ? dem::HertzNormal::impact_stiffness(pc, p.mass[i], p.radius[i],
                                                                  c.landing_speed_m_s)
                             : dem::HookeNormal::impact_stiffness(pc, p.mass[i], p.radius[i], 0.0);
      const double per_node = std::clamp(0.907 * node_area / (M_PI * p.radius[i] * p.radius[i]),
                                         1.0, static_cast<double>(p.size()));
      if (per_node * k > c.contact_stiffness_N_m) {
        c.contact_stiffness_N_m = per_node * k;
        c.particles_per_node = per_node;
      }
    }
    if (c.node_mass_kg > 0)
      c.contact_omega_rad_s = std::sqrt(c.contact_stiffness_N_m / c.node_mass_kg);
  }
  if (o.given_dt_s > 0) {
    c.dt_s = o.given_dt_s;
    c.criterion = "given";
    CouplingOptions given;  // the coupling's own sub-cycle count for a given step
    given.fem_dt_s = c.dt_s;
    given.max_dem_dt_s = dem_dt_s;
    c.subcycles = given.subcycles();
    return c;
  }
  double target = o.max_dt_s;
  c.criterion = c.contact_omega_rad_s > 0 ? "fem_dt_max" : "no_bulk";
  if (c.contact_omega_rad_s > 0 && o.omega_dt_target / c.contact_omega_rad_s < target) {
    target = o.omega_dt_target / c.contact_omega_rad_s;
    c.criterion = "bulk_contact";
  }
  // A whole number of DEM steps: the DEM then runs at its own step, not a shortened one.
  c.subcycles = std::max(1, static_cast<int>(std::floor(target / dem_dt_s + 1e-9)));
  c.dt_s = c.subcycles * dem_dt_s;
  return c;
}

}  // namespace beltlab::coupling
