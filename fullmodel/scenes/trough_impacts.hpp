#pragma once
// The DEM step of each phase of the loaded trough and the impacts it resolves. The loading's
// step is chosen for dem.impact_speed (the bulk's fall onto the belt); the transport's, if
// run.transport_impact_speed is given, for that speed: the bed moves with the belt, so its
// fastest impacts are far slower than the loading's fall, and the Hertz contact time grows as
// v^-1/5 (Johnson 1985, eq. 11.24). The FEM step stays; the sub-cycles are recounted. Each
// phase's fastest impact is tracked, to show whether its step resolved it.
#include <vector>

#include "fullmodel/coupling/belt_bulk_coupling.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"

namespace beltlab::fullmodel {

/// run.transport_impact_speed, m/s (0: the loading's DEM step throughout); InputError where
/// dem.dt fixes the step it would choose.
double read_transport_impact_speed(const io::SceneConfig::View& root);

/// DEM sub-cycles per FEM step of the two phases.
struct PhaseSubcycles {
  int loading = 0, transport = 0;
};
/// The transport's sub-cycles: the coupling's own count (CouplingOptions::subcycles) for the
/// largest DEM step at transport_impact_speed_m_s, else the loading's; records
/// transport_subcycles and transport_dem_dt_s.
PhaseSubcycles choose_phase_subcycles(const io::SceneConfig::View& root, const dem::DemSystem& bulk,
                                      const coupling::CouplingOptions& options,
                                      int loading_subcycles, double transport_impact_speed_m_s,
                                      io::RunRecord& record);

/// The fastest impact of each phase (DemSystem::max_impact_speed), m/s: loading, transport. One
/// vector, bound as such in restart files.
struct PhaseImpacts {
  std::vector<double> speed_m_s = std::vector<double>(2, 0.0);
  /// After a step of the loading (or else the transport): takes the step's fastest impact and
  /// resets the system's.
  void sample(dem::DemSystem& bulk, bool loading);
  /// Records each phase's fastest impact and the DEM steps that resolve a Hertz contact at that
  /// speed (the stiffest pair's contact time over the phase's step); warns where the transport's
  /// impacts outran run.transport_impact_speed, or where a phase resolved its fastest impact
  /// with fewer than 1 / dem::kMaxHertzFraction steps (the DEM's stop limit for a given step).
  void record(const dem::DemSystem& bulk, double rayleigh_fraction, double fem_dt_s,
              const PhaseSubcycles& subcycles, double transport_impact_speed_m_s,
              io::RunRecord& record) const;
};

}  // namespace beltlab::fullmodel
