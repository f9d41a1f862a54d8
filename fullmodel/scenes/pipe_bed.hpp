#pragma once
// The bulk of the filled pipe cases (VF40, VF80, seed 000): VF of the pipe's inner cross section
// (circle of the rolls' diameter less two belt thicknesses) over the middle panel's pitch,
// between two frictionless planes at the half spacings. In a long pipe filled uniformly these
// are mirror planes of the bulk (the panels are symmetric about their centre), so the middle
// panel carries what it carries in the long pipe; its neighbours carry only belt (they hold the
// ends of the loaded pitch).
//
// Insertion in rounds (random sequential addition in the free part of the pipe, then a settling
// on the still belt): a loose insertion fills about 0.3 of a volume, the settled bed VF times the
// solid fraction (up to 0.44 at VF80), so one round cannot place a dense fill in a closed pipe.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "belt_wall.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/dem/insertion.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "phase.hpp"
#include "pipe_rig.hpp"

namespace beltlab::fullmodel {

class Checkpointer;

/// Where the bulk of a case goes and how much of it.
struct PipeBulkZone {
  double volume_fraction = 0;  // of the inner cross section
  double inner_radius_m = 0;
  double x_start_m = 0, x_end_m = 0, pitch_m = 0;  // the middle panel's pitch
  double area_m2 = 0;                              // VF of the inner cross section
  double solid_fraction = 0, bulk_density_kg_m3 = 0, particle_density_kg_m3 = 0;
};
/// Volume fraction of the inner cross section in case VF40 / VF80.
double volume_fraction(const std::string& load_case);
/// The zone of `load_case` on the formed rig; records volume_fraction, bulk_cross_section_m2,
/// bulk_load_N_per_m, particle_density_kg_m3, bulk_zone_x_m, bulk_zone_length_m.
PipeBulkZone pipe_bulk_zone(const io::SceneConfig::View& root, const PipeRig& rig,
                            const std::string& load_case, io::RunRecord& record);

/// The DEM system of the filled pipe: the belt's mesh wall at the formed rig and the two mirror
/// planes (frictionless: no tangential or rolling resistance; restitution of the bulk's own
/// pair), no particles yet.
struct PipeBed {
  BeltWall belt;
  std::unique_ptr<dem::DemSystem> bulk;
  int belt_wall = -1;
  int particle_material = -1;
  std::unique_ptr<dem::SizeDistribution> sizes;
};
/// InputError for a bulk.material without its own pair or a particle over half the inner radius.
PipeBed build_pipe_bed(const io::SceneConfig::View& root, const PipeRig& rig,
                       const PipeBulkZone& zone);

/// The insertion rounds and the settling after each. Its state goes into restart files (bind).
class PipeFilling {
 public:
  /// References must outlive it.
  PipeFilling(PipeBed& bed, const PipeBulkZone& zone, std::mt19937_64& rng);
  /// One round's insertion; false if the bulk misses less than half a mean particle (the round
  /// and the later ones are skipped).
  bool insert();
  /// The settling rounds appended to `phases` (which must outlive them: a round with nothing to
  /// insert sets its own length to 0 there). Each settles until the bed is at rest (rms speed
  /// below rest_speed_m_s), but at least for t_fall_s (the inserted particles start at rest),
  /// and for at most its share of settle_time_s. The last records the bed: bed_rms_speed_m_s,
  /// fill_achieved, particles_inserted, bulk_weight_N (with warnings for a bed still moving or
  /// short of its volume).
  void add_settling(std::vector<Phase>& phases, int rounds, double settle_time_s, double t_fall_s,
                    double rest_speed_m_s, double gravity_m_s2, io::RunRecord& record);
  /// insertion_failed, round_start_s, bed_filled.
  void bind(Checkpointer& checkpoints);

  double rms_speed_m_s() const;
  double solid_volume_m3() const;

 private:
  PipeBed& bed_;
  const PipeBulkZone& zone_;
  std::mt19937_64& rng_;
  double solid_target_m3_;
  double clearance_m_;  // off the belt's offset surface at insertion
  long long failed_ = 0;
  double round_start_s_ = 0;
  bool filled_ = false;  // a round found nothing missing: it and the later rounds are skipped
};

}  // namespace beltlab::fullmodel
