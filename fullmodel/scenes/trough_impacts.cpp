#include "trough_impacts.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "fullmodel/dem/time_step.hpp"

namespace beltlab::fullmodel {

double read_transport_impact_speed(const io::SceneConfig::View& root) {
  const double transport_impact_speed = root.sub("run").real("transport_impact_speed");
  if (transport_impact_speed > 0 && root.sub("dem").real("dt") > 0)
    throw InputError("run.transport_impact_speed = " + std::to_string(transport_impact_speed) +
                     " m/s chooses the transport's DEM step, which dem.dt = " +
                     std::to_string(root.sub("dem").real("dt")) +
                     " s fixes: set one of them to 0 (allowed with a transport impact speed: "
                     "dem.dt = 0)");
  return transport_impact_speed;
}

PhaseSubcycles choose_phase_subcycles(const io::SceneConfig::View& root, const dem::DemSystem& bulk,
                                      const coupling::CouplingOptions& co, int loading_subcycles,
                                      double transport_impact_speed, io::RunRecord& rec) {
  PhaseSubcycles n{loading_subcycles, loading_subcycles};
  if (transport_impact_speed > 0) {
    // The coupling's own count (CouplingOptions::subcycles) for the transport's largest step.
    coupling::CouplingOptions transport = co;
    transport.max_dem_dt_s = dem::time_step_report(bulk, 0.0, transport_impact_speed,
                                                   root.sub("dem").real("rayleigh_fraction"))
                                 .dt_s;
    n.transport = transport.subcycles();
  }
  rec.set("transport_subcycles", static_cast<long long>(n.transport));
  rec.set("transport_dem_dt_s", co.fem_dt_s / n.transport, "s");
  return n;
}

void PhaseImpacts::sample(dem::DemSystem& bulk, bool loading) {
  double& phase_impact = speed_m_s[loading ? 0 : 1];
  phase_impact = std::max(phase_impact, bulk.max_impact_speed());
  bulk.reset_impact_speed();
}

void PhaseImpacts::record(const dem::DemSystem& bulk, double rayleigh_fraction, double fem_dt_s,
                          const PhaseSubcycles& subcycles, double transport_impact_speed_m_s,
                          io::RunRecord& rec) const {
  const std::vector<double>& impact_speed_m_s = speed_m_s;
  const std::vector<double> dem_dt_s = {fem_dt_s / subcycles.loading,
                                        fem_dt_s / subcycles.transport};
  const char* names[2] = {"loading", "transport"};
  double steps_per_impact[2] = {0, 0};
  for (int ph = 0; ph < 2; ++ph) {
    const double v = impact_speed_m_s[ph];
    rec.set(std::string("dem_max_impact_speed_") + names[ph] + "_m_s", v, "m/s");
    if (!(v > 0)) continue;
    const double t_contact = dem::time_step_report(bulk, 0.0, v, rayleigh_fraction).hertz_s;
    const double steps = steps_per_impact[ph] = t_contact / dem_dt_s[ph];
    rec.set(std::string("dem_steps_per_fastest_impact_") + names[ph], steps, "-");
    if (steps < 1.0 / dem::kMaxHertzFraction)
      rec.warn(std::string("the ") + names[ph] + "'s fastest impact, " + std::to_string(v) +
               " m/s, lasted " + std::to_string(steps) + " DEM steps (at least " +
               std::to_string(1.0 / dem::kMaxHertzFraction) +
               " resolve it): lower dem.rayleigh_fraction or raise " +
               (ph == 0 ? "dem.impact_speed" : "run.transport_impact_speed"));
  }
  if (transport_impact_speed_m_s > 0 && impact_speed_m_s[1] > transport_impact_speed_m_s)
    rec.warn(
        "the transport's fastest impact, " + std::to_string(impact_speed_m_s[1]) +
        " m/s, exceeds run.transport_impact_speed = " + std::to_string(transport_impact_speed_m_s) +
        " m/s, for which its DEM step was chosen: it lasted " +
        std::to_string(steps_per_impact[1]) +
        " DEM steps (safe: " + std::to_string(1.0 / dem::kSafeHertzFraction) +
        "); raise run.transport_impact_speed for the safe step");
}

}  // namespace beltlab::fullmodel
