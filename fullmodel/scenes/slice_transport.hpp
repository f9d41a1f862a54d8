#pragma once
// The slice's two phases and what its transport measures. The settling: the inserted bulk at
// rest on the belt until no particle on it moves faster than slice.rest_speed (after 0.05 s), or
// slice.settle_time. The transport: walls and bulk set moving at the walls' speed until the
// slice's centre reaches the next station; after every step the x force of the particles on the
// belt (Fx, seed 001 section 2.3: positive = motion resistance) and the walls' x force on the
// bulk, binned over t_norm (slice.bins per idler spacing, from the run-in on) and summed over the
// span, with the bulk's momentum and energy budget. Particles that fall off the belt edges have
// left the slice; they are parked (park_fallen_particles: x kept, so the bulk's x momentum
// balance is untouched), counted and warned about.
#include <vector>

#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "phase.hpp"
#include "slice_rig.hpp"

namespace beltlab::fullmodel {

class Checkpointer;

class SliceTransport {
 public:
  /// Per-bin sums of the forces sampled after each step.
  struct Bin {
    double fx = 0, fx2 = 0, fz = 0, fw = 0;
    long long n = 0;
  };
  /// What the transport carries from step to step: sums over the span, the energy budget's
  /// marks, the steps (one trivially copyable value, bound as such in restart files).
  struct Sums {
    Bin span;  // every step with t_norm in [0, 1]
    double px0 = 0, impulse = 0, impulse_scale = 0;
    bool in_span = false, span_done = false;
    double energy_start = 0, energy_end = 0, work_in = 0;
    long long steps = 0;
  };

  /// Binds the bins and sums into every restart file (the walls' positions and speeds are in
  /// the DEM state). References must outlive it.
  SliceTransport(const io::SceneConfig::View& root, SliceRig& rig, Checkpointer& checkpoints);

  /// The settling phase (its length recorded as settle_time_s).
  Phase settling(io::RunRecord& record) const;
  /// The transport phase.
  Phase transport();

  /// Fx against t_norm (seed 001 figs. 5-8): the "slice" series of bin means; the peak over the
  /// span's bins (fx_peak_N, fx_peak_t_norm, its runner-up and margin), the span's means, the
  /// bulk flexure resistance it implies from Fx and from the dissipated energy, the momentum
  /// balance, the particles fallen off, the transport's steps.
  void record(io::RunRecord& record);

 private:
  void after_step();
  double momentum_x() const;
  SliceRig& rig_;
  double z_fallen_m_, rest_speed_m_s_, settle_time_s_, transport_time_s_;
  int bins_per_span_, bins_run_in_;
  double gravity_x_m_s2_;
  std::vector<Bin> bins_;
  Sums sums_;
};

}  // namespace beltlab::fullmodel
