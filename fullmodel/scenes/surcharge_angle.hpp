#pragma once
// The surcharge angle of a bulk on a troughed belt: the slope of its free surface across the
// belt, the roof of DIN 22101 / ISO 5048's cross section over the loaded edges. On a running belt
// it is the dynamic angle of repose (seed 001: 15 deg for Hettler's grit), measured here where
// it is defined, on the bed the belt carries.
//
// Method, the cross-section analogue of the heap fit (repose_fit.hpp): the bed is cut along the
// belt (x) into slices; in each slice the particles are binned across the belt (y) into bins one
// mean diameter wide, and a bin's surface height is the top (z + r) of its highest particle.
// Over a measuring window every (slice, bin) height is averaged over the samples. Each half of a
// slice is a flank: from the centre line out to its outermost occupied bin (the flank's width
// W); a straight line is fitted by least squares to the bins whose |y| lies between `inner` and
// `outer` of W, skipping the rounded crest and the toe on the side belt, and the flank's angle
// is the atan of its fall outwards (negative where the surface rises outwards: a valley between
// two ridges, no roof). The surcharge angle is the mean over the flanks, its
// standard error their scatter over sqrt(flanks): the slices sample the bed at every phase of
// its passage between two idler stations.
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/scene_schema.hpp"

namespace beltlab::fullmodel {

class Checkpointer;

struct SurchargeProfileOptions {
  double x_min_m = 0, x_max_m = 1;  // the bed's extent along the belt
  double slice_length_m = 0.1;
  double half_range_m = 0.5;  // bins cover |y| < half_range_m
  double bin_width_m = 0.02;  // the mean particle diameter
  double centre_y_m = 0;      // the belt's centre line
  double min_z_m = -1e300;    // particles below (fallen off the belt) are left out
  double inner = 0.2, outer = 0.8;
};

struct SurchargeFit {
  double angle_deg = 0, angle_std_error_deg = 0;
  int flanks_used = 0;
  std::vector<double> flank_angles_deg;
  std::vector<double> profile_y_m, profile_h_m;  // mean surface over the slices and samples
};

/// The averaged surface profile of the bed, sample by sample, and its fit.
class SurchargeProfile {
 public:
  /// Throws InputError for a slice or bin that does not fit the ranges.
  explicit SurchargeProfile(const SurchargeProfileOptions& options);
  /// Adds one sample of every slice's surface (positions wrapped into [x_min, x_max)).
  void sample(const std::vector<Vec3>& positions, const std::vector<double>& radii);
  long long samples() const { return samples_; }
  /// Fits every flank with at least 3 bins in its range; throws InputError when fewer than
  /// 2 flanks can be fitted (no samples, or a bed too narrow for its bins).
  SurchargeFit fit() const;
  /// Binds the accumulated profile for restart files.
  void bind(Checkpointer& checkpoints, const std::string& prefix);

 private:
  SurchargeProfileOptions o_;
  int slices_ = 0, bins_ = 0;
  std::vector<double> height_sum_;  // per (slice, bin), m
  std::vector<long long> count_;
  long long samples_ = 0;
};

/// The trough scene's measurement over its window: the surcharge_fit.* keys, sampling every
/// surcharge_fit.sample_every coupled steps, and the results surcharge_angle_deg,
/// surcharge_angle_std_error_deg, surcharge_flank_angles_deg, surcharge_flanks and the series
/// surcharge_profile (y, mean surface height).
void declare_surcharge_fit_keys(io::SceneSchema& schema);
class SurchargeAngleWindow {
 public:
  /// The bed over x in [x_min, x_max) on a belt centred at y = 0 whose surface lies within
  /// half_range of its centre line, binned by its particles' mean diameter; particles below
  /// min_z are left out.
  SurchargeAngleWindow(const io::SceneConfig::View& root, double x_min_m, double x_max_m,
                       const std::vector<double>& radii, double half_range_m, double min_z_m,
                       Checkpointer& checkpoints);
  /// Call after every step of the window: samples every sample_every-th call.
  void step(const std::vector<Vec3>& positions, const std::vector<double>& radii);
  /// Records the fit (a warning instead where it cannot be made).
  void record(io::RunRecord& record) const;

 private:
  SurchargeProfile profile_;
  long long every_ = 1, calls_ = 0;
};

}  // namespace beltlab::fullmodel
