#pragma once
// The loaded trough's bulk over its formed, periodic belt (step e of seed 001 fig. 2): the belt's
// DEM wall over one period (its images a largest particle's reach beyond), the DEM domain
// periodic in x over that period, and the bed of one period inserted over the loaded width
// (insert_trough_bulk), with its weight and the DEM step.
#include <memory>

#include "belt_wall.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "scene.hpp"
#include "trough_bulk.hpp"
#include "trough_rig.hpp"

namespace beltlab::fullmodel {

struct TroughBed {
  double period_m = 0;  // the formed belt's period
  BeltWall belt;
  std::unique_ptr<dem::DemSystem> bulk;
  int belt_wall = -1;  // the mesh wall's index in bulk
  /// Below this height a particle has fallen off the belt's edges, m.
  double z_fallen_m() const { return belt.z_min_m - kFallenBelowBelt_m; }
};

/// Builds the bed on the formed rig (rig.x); records bulk_weight_N and the DEM step
/// (choose_time_step).
TroughBed build_trough_bed(const io::SceneConfig::View& root, const TroughRig& rig,
                           const TroughBulk& bulk, const dem::MaterialTable& materials,
                           RunContext& context, io::RunRecord& record);

/// The particles still on the belt (above z_fallen_m): their mass, kg, and how many fell off.
struct BedOnBelt {
  double mass_kg = 0;
  long long fallen = 0;
};
BedOnBelt bed_on_belt(const dem::ParticleArrays& particles, double z_fallen_m);

}  // namespace beltlab::fullmodel
