#pragma once
// Shared helpers of the DEM verification tests (tests/dem/*.cpp): small scenes and a contact
// observer that measures an impact (max overlap, max force, duration).
#include <cmath>
#include <memory>

#include "core/thread_scope.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/dem/mesh_wall.hpp"
#include "fullmodel/dem/wall.hpp"

namespace beltlab::dem::testing {

struct Mat {
  const char* name;
  double density, E, nu;
};
// A few materials spanning four decades of stiffness.
inline constexpr Mat kSoft{"soft", 1100, 5e6, 0.45};  // rubber-like
inline constexpr Mat kGrit{"grit", 2600, 5e7, 0.25};  // coarse-grained rock
inline constexpr Mat kSteel{"steel", 7800, 2e11, 0.3};
inline constexpr Mat kMats[3] = {kSoft, kGrit, kSteel};

/// Adds `m` to `table`; its id.
inline int add_material(MaterialTable& table, const Mat& m) {
  return table.add_material({m.name, m.density, m.E, m.nu});
}

/// A pair's restitution e, sliding friction mu_s and rolling friction mu_r; the rest as
/// PairProperties has them.
inline PairProperties pair_properties(double restitution, double friction,
                                      double rolling_friction = 0.0) {
  PairProperties pp;
  pp.restitution = restitution;
  pp.friction = friction;
  pp.rolling_friction = rolling_friction;
  return pp;
}

inline double E_eff(const Mat& a, const Mat& b) {
  return 1.0 / ((1 - a.nu * a.nu) / a.E + (1 - b.nu * b.nu) / b.E);
}
inline double G_eff(const Mat& a, const Mat& b) {
  return 1.0 / (2 * (2 - a.nu) * (1 + a.nu) / a.E + 2 * (2 - b.nu) * (1 + b.nu) / b.E);
}
inline double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * M_PI * r * r * r;
}

/// Hertz theory of an elastic impact at relative normal speed v.
struct HertzTheory {
  double delta_max, force_max, duration;
  HertzTheory(double m_eff, double r_eff, double e_eff, double v) {
    delta_max = std::pow(15 * m_eff * v * v / (16 * e_eff * std::sqrt(r_eff)), 0.4);
    force_max = 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(delta_max, 1.5);
    duration = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v), 0.2);
  }
};

/// Records the single contact of an impact scene, step by step.
struct ImpactObserver : ContactObserver {
  bool touching = false;       // during the last step
  double overlap = 0, vn = 0;  // of the last evaluation
  double max_overlap = 0, max_force = 0;
  Vec3 normal = Vec3::Zero();
  int evaluations = 0;
  void record(const ContactInput& in, const ContactOutput& out) {
    touching = true;
    overlap = in.overlap;
    vn = in.v_rel.dot(in.n);
    normal = in.n;
    max_overlap = std::max(max_overlap, in.overlap);
    max_force = std::max(max_force, out.normal_force);
    ++evaluations;
  }
  void pair_contact(int, int, const ContactInput& in, const ContactOutput& out) override {
    record(in, out);
  }
  void wall_contact(int, int, const ContactInput& in, const ContactOutput& out) override {
    record(in, out);
  }
};

struct ImpactResult {
  double max_overlap = 0, max_force = 0, duration = 0;
  bool separated = false;
};

/// Steps `sys` through one impact (at most max_steps). The duration is interpolated: the
/// observer sees the contact at the end of each step; the entry (exit) instant is extrapolated
/// from the first (last) overlap with the normal speed there, which is exact to O(dt^2).
inline ImpactResult run_impact(DemSystem& sys, long max_steps, int extra_steps = 20) {
  ImpactObserver obs;
  sys.set_observer(&obs);
  ImpactResult r;
  bool started = false;
  double t_entry = 0, t_exit = 0;
  int after = 0;
  for (long s = 0; s < max_steps; ++s) {
    obs.touching = false;
    sys.step();
    if (obs.touching) {
      if (!started) {
        started = true;
        t_entry = sys.time() - obs.overlap / std::abs(obs.vn);
      }
      t_exit = sys.time() + obs.overlap / std::max(std::abs(obs.vn), 1e-300);
    } else if (started) {
      r.separated = true;
      if (++after >= extra_steps) break;
    }
  }
  sys.set_observer(nullptr);
  r.max_overlap = obs.max_overlap;
  r.max_force = obs.max_force;
  r.duration = t_exit - t_entry;
  return r;
}

/// The verification scenes hold one to a few hundred particles, where two threads only add
/// barrier cost (and on a loaded machine, spinning threads make a 1 s test take a minute); they
/// run in a ThreadScope(1). Thread equivalence is tested on its own (test_neighbour.cpp).
using beltlab::ThreadScope;

inline double rel_err(double measured, double expected) {
  return std::abs(measured - expected) / std::abs(expected);
}

}  // namespace beltlab::dem::testing
