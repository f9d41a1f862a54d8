#pragma once
// What every DEM scene shares: the dem.*, materials.*, pairs[] and output.* keys, building the
// DemSystem from them, and a driver that advances the system with progress, time series, VTK
// frames and the NaN guard.
#include <functional>
#include <string>

#include "core/error.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/dem/insertion.hpp"
#include "fullmodel/dem/time_step.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "phase.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

/// Declares dem.*, materials.*, pairs[] and output.* in a scene's schema.
void declare_dem_keys(io::SceneSchema& schema);
/// Declares walls.planes[] and walls.cylinders[] (explicit walls of verification scenes).
void declare_wall_keys(io::SceneSchema& schema);

/// Declares the particles of a cell periodic in x and y (the shear tests): SECTION.cell_size
/// (its side, m), SECTION.particles (at least min_particles), SECTION.diameters,
/// SECTION.mass_fractions and SECTION.material.
void declare_periodic_cell_keys(io::SceneSchema& schema, const std::string& section,
                                double cell_size_m, long long particles, long long min_particles,
                                const std::string& particles_doc);

dem::MaterialTable read_materials(const io::SceneConfig::View& root);
/// The id of the material named by `view.key`; InputError naming the key if there is none.
int material_id(const dem::MaterialTable& table, const io::SceneConfig::View& view,
                const std::string& key);
/// A size distribution from `view.diameters` and `view.mass_fractions`.
dem::SizeDistribution read_size_distribution(const io::SceneConfig::View& view);
/// Options from dem.*; the scene sets the domain and periodicity itself.
dem::DemOptions read_dem_options(const io::SceneConfig::View& root);
/// Adds the walls of walls.planes[] / walls.cylinders[].
void add_explicit_walls(const io::SceneConfig::View& root, dem::DemSystem& system);

/// Sets dt from dem.dt (or automatically) and records the time-step report in the results:
/// dt_s, dt_criterion (rayleigh, hertz or given), dt_rayleigh_s, dt_hertz_s, dt_fraction_rayleigh,
/// dt_fraction_hertz (+ warnings). A given dt above the stop limits (dem::kMaxRayleighFraction,
/// dem::kMaxHertzFraction) throws InstabilityError "time step too large for the stiffness"
/// before the first step, with the state saved (save_dem_state).
void choose_time_step(const io::SceneConfig::View& root, dem::DemSystem& system,
                      io::RunRecord& record);
/// Writes the particle state (id, position, velocity, angular velocity, radius, material; CSV)
/// to `path` (dem.failure_state) and returns the note for the diagnosis, naming the absolute
/// path ("; DEM state (N particles) saved to /abs/path"), or why nothing was saved.
std::string save_dem_state(const dem::DemSystem& system, const std::string& path,
                           const std::string& why);
/// The skin from dem.skin (0: 0.2 x the smallest particle diameter).
double skin_from(const io::SceneConfig::View& root, double min_diameter);

class DemDriver {
 public:
  /// planned_time_s: the simulated time of the whole run, for the progress percentage.
  DemDriver(dem::DemSystem& system, RunContext& context, io::RunRecord& record,
            const io::SceneConfig::View& root, double planned_time_s);
  /// Advances for `duration_s` (or until `stop` returns true, checked every 100 steps).
  /// Returns the simulated time advanced.
  double run(const std::string& phase, double duration_s,
             const std::function<bool()>& stop = nullptr);
  /// Runs the phases in order, writing restart files when the run context asks for them; in a
  /// resumed run, first loads the restart file's DEM state, record and RNG, then skips into the
  /// phase and step of its cursor. The scene binds its variables and adds its time series before.
  /// restart_files = false: the phases alone (start, steps, end), no restart file written or
  /// read (the building of a scene whose restart files are another solver's, the coupled pipe's).
  void run_phases(const std::vector<Phase>& phases, bool restart_files = true);
  /// Writes the final particle state to the record (fields final/particles/*) and stats.
  void finish();
  void write_vtk_frame();
  /// Saves the DEM state to dem.failure_state and throws `e` again with the file named in its
  /// message (a NewtonFailure stays one). Every stop of run/run_phases/finish goes through it;
  /// scenes that step the system themselves (the coupled trough) call it from their catch.
  [[noreturn]] void rethrow_with_state(const InstabilityError& e) const;

 private:
  void sample();
  /// Steps of `phase` from step `first` on; phase_index < 0: outside a phase sequence (no
  /// restart files). Returns the simulated time advanced.
  double advance(const Phase& phase, int phase_index, long long first, double phase_start_s);
  double advance_unguarded(const Phase& phase, int phase_index, long long first,
                           double phase_start_s);
  dem::DemSystem& s_;
  RunContext& ctx_;
  io::RunRecord& rec_;
  io::TimeSeries* series_;
  long long series_every_, vtk_every_;
  double planned_;
  double t_start_;
  std::string failure_state_;
};

}  // namespace beltlab::fullmodel
