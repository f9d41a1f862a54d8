#include "trough_phases.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "coupled_scene_support.hpp"
#include "fullmodel/dem/mesh_wall.hpp"
#include "trough_bed.hpp"

namespace beltlab::fullmodel {

TroughSchedule read_trough_schedule(const io::SceneConfig::View& root) {
  const auto run_keys = root.sub("run");
  if (run_keys.real("measure_time") > run_keys.real("transport_time"))
    throw InputError("run.measure_time = " + std::to_string(run_keys.real("measure_time")) +
                     " s: the window lies in the transport, allowed at most run.transport_time");
  if (const double t_max = run_keys.real("measure_time_max");
      t_max > 0 && t_max < run_keys.real("measure_time"))
    throw InputError("run.measure_time_max = " + std::to_string(t_max) +
                     " s: the automatic window runs at least run.measure_time = " +
                     std::to_string(run_keys.real("measure_time")) +
                     " s; allowed 0 (a fixed window) or >= run.measure_time");
  TroughSchedule s;
  s.settle_s = run_keys.real("settle_time");
  s.transport_s = run_keys.real("transport_time");
  s.measure_s = run_keys.real("measure_time");
  s.measure_max_s = run_keys.real("measure_time_max");
  s.flexure_error_target = run_keys.real("flexure_std_error_target");
  return s;
}

TroughSteps trough_steps(const TroughSchedule& s, double fem_dt_s) {
  TroughSteps n;
  n.settle = std::llround(s.settle_s / fem_dt_s);
  n.transport = std::llround(s.transport_s / fem_dt_s);
  n.measure = std::llround(s.measure_s / fem_dt_s);
  n.measure_max = s.automatic_window() ? std::llround(s.measure_max_s / fem_dt_s) : n.measure;
  n.window_start = n.settle + n.transport - n.measure;
  n.total = n.window_start + n.measure_max;
  return n;
}

std::vector<Phase> trough_phases(const TroughSchedule& schedule, const TroughSteps& n,
                                 double fem_dt_s, TroughBed& bed, CoupledBelt& cb, double v,
                                 int transport_subcycles, std::function<bool()> window_done) {
  coupling::BeltBulkCoupling& coupled = cb.coupling();
  dem::DemSystem& bulk = *bed.bulk;
  std::vector<Phase> phases{Phase("loading", schedule.settle_s),
                            Phase("transport", (n.transport - n.measure) * fem_dt_s),
                            Phase("measure", n.measure_max * fem_dt_s)};
  if (schedule.automatic_window()) phases[2].stop = std::move(window_done);
  const int wi = bed.belt_wall;
  phases[1].start = [&bulk, &coupled, wi, v, transport_subcycles](bool resumed) {
    // Step f: the belt runs. The bed is given the belt's speed (it would be accelerated to it
    // by friction within the first spans) so that the stationary state comes sooner; once (a
    // resumed run has it in the restored bulk).
    dynamic_cast<dem::MeshWall&>(bulk.wall(wi)).set_surface_velocity(Vec3(v, 0, 0));
    if (!resumed)
      for (auto& pv : bulk.particles().velocity) pv.x() += v;
    coupled.set_subcycles(transport_subcycles);
  };
  phases[2].start = [&coupled, transport_subcycles](bool) {
    coupled.set_subcycles(transport_subcycles);  // a run resumed in the window skips phase f
  };
  return phases;
}

}  // namespace beltlab::fullmodel
