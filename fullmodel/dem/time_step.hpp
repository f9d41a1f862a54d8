#pragma once
// The DEM time step's limits after DESIGN.md section 3: the Rayleigh time of the smallest sphere
// and the Hertz contact time at the largest expected impact speed; the automatic step, and the
// warnings and stop diagnosis of a given one.
#include <string>
#include <vector>

#include "dem_system.hpp"

namespace beltlab::dem {

struct TimeStepReport {
  double rayleigh_s = 0;  // dt_R = pi R sqrt(rho/G) / (0.1631 v + 0.8766), smallest sphere
  double hertz_s = 0;     // contact time at the largest expected impact speed
  double dt_s = 0;        // the step used
  double fraction_rayleigh = 0, fraction_hertz = 0;
  // What set the step: "rayleigh" or "hertz" (automatic, the smaller limit), "given" (dem.dt).
  std::string criterion;
  std::vector<std::string> warnings;
  // Non-empty when a given step exceeds the stop limits below: the diagnosis, starting with
  // "time step too large for the stiffness".
  std::string too_large;
};
/// Safe fractions: dt <= 0.2 dt_R and dt <= t_contact / 20 (at least 20 steps per contact).
inline constexpr double kSafeRayleighFraction = 0.2;
inline constexpr double kSafeHertzFraction = 0.05;
/// Stop limits of a given step. Above one Rayleigh time the step is longer than an elastic
/// (Rayleigh) wave takes to cross the smallest sphere; above t_contact / 10 fewer than 10 steps
/// resolve the stiffest binary contact at the impact speed (velocity Verlet on a linear spring
/// is unstable above t_contact / 1.57; at 10 steps the rebound energy is already off by
/// several percent). Between the safe and the stop limits the run warns.
inline constexpr double kMaxRayleighFraction = 1.0;
inline constexpr double kMaxHertzFraction = 0.1;
/// Computes the limits for the particles and walls of `system`. dt > 0: that step, reported;
/// dt = 0: automatic, min(rayleigh_fraction * dt_R, kSafeHertzFraction * t_contact).
TimeStepReport time_step_report(const DemSystem& system, double dt, double impact_speed,
                                double rayleigh_fraction);
/// Rayleigh time of a sphere, s.
double rayleigh_time(double radius, double density, double shear_modulus, double poisson);

}  // namespace beltlab::dem
