#pragma once
// The filled pipe's preload, the phases before any coupled step (docs/restart.md): the insertion
// rounds with their settling on the belt held still (pipe_bed.hpp), then the static coupling
// rounds (pipe_static_coupling.hpp). All are DEM steps; the belt moves only in the static solves.
//
// Without coupled steps after them (run.measure_time = 0) these phases are the run's solver steps
// and write its restart files; then what they carry from step to step outside the DEM state goes
// into every restart file too: the belt's state (x and the rolls' friction history, which the
// static solves commit; the closing moments, released to 0 in the forming, load nothing), the
// Newton and linear-solver counts, the insertion's and the static coupling's state. The forming
// before is repeated by a resumed run (it writes no restart file) and these are loaded over it.
// With coupled steps, those write the restart files and a resumed run repeats the preload.
#include <string>
#include <vector>

#include "fem_scene_support.hpp"
#include "fullmodel/fem/newton_solver.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "phase.hpp"
#include "pipe_bed.hpp"
#include "pipe_rig.hpp"
#include "pipe_static_coupling.hpp"

namespace beltlab::fullmodel {

class DemDriver;
class RunContext;

class PipePreload {
 public:
  /// The phases of `filling`'s rounds (the first round inserted, the DEM step chosen; each round
  /// settles for at least twice the free-fall time across the pipe) and of the static coupling.
  /// References must outlive it.
  PipePreload(const io::SceneConfig::View& root, PipeRig& rig, PipeBed& bed,
              const PipeBulkZone& zone, PipeFilling& filling, fem::NewtonSolver& newton,
              const std::string& load_case, RunContext& context, io::RunRecord& record);
  PipePreload(const PipePreload&) = delete;  // the phases refer to its members
  PipePreload& operator=(const PipePreload&) = delete;

  /// Runs the phases on `driver`. solver_steps: they are the run's solver steps, with restart
  /// files that carry the state above (a resumed run loads it); otherwise none.
  void run(DemDriver& driver, bool solver_steps);
  /// The static load path's results (PipeStaticCoupling::record); returns the roll forces of the
  /// last static solve.
  std::vector<fem::RollForces> record(io::RunRecord& record) const;
  /// Static coupling only (no coupled steps): the last static solve's roll forces are the run's
  /// roll results: roll_forces, the middle panel (record_pipe_panel), roll_reaction_sum_z_N and
  /// roll_reaction_error from their static_ values.
  void record_as_results(const io::SceneConfig::View& root,
                         const std::vector<fem::RollForces>& static_forces,
                         io::RunRecord& record) const;
  /// The solver counts of a resumed run's earlier parts (when the preload's steps are the run's).
  const BeltSolverCounts& earlier_counts() const { return counts_.earlier; }

 private:
  PipeRig& rig_;
  PipeFilling& filling_;
  RunContext& ctx_;
  PipeStaticCoupling static_coupling_;
  RollFrictionHistory friction_;
  CarriedSolverCounts counts_;
  std::vector<Phase> phases_;
};

}  // namespace beltlab::fullmodel
