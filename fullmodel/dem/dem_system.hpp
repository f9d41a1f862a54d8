#pragma once
// The DEM engine: particles, walls, neighbour lists and the velocity-Verlet integrator.
//
// Neighbour search: linked cells (cell_grid.hpp) + a Verlet half list with a skin, rebuilt when
// a particle's displacement relative to the others' common motion exceeds half the skin
// (rebuild_need). The wall candidate lists are rebuilt on their own when a particle's
// displacement plus a wall's exceeds the skin: a bulk carried past a fixed wall (the bulk on an
// Eulerian belt mesh) renews its wall candidates every skin / v, but keeps its pair list.
// Particles are reordered by cell every `reorder_every` pair rebuilds for locality.
// Contact histories survive rebuilds and reorders (matched by particle id).
// Threads: OpenMP over particles; each thread sums pair forces into its own buffer (no atomics),
// reduced once per step.
#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "cell_grid.hpp"
#include "contact_law.hpp"
#include "contact_models.hpp"
#include "material.hpp"
#include "particles.hpp"
#include "wall.hpp"

namespace beltlab::dem {

struct DemOptions {
  Vec3 gravity = Vec3(0, 0, -9.81);                                // m/s2
  double dt = 0;                                                   // s (> 0 before the first step)
  double skin = 1e-3;                                              // neighbour-list skin, m
  Vec3 domain_min = Vec3(-1, -1, -1), domain_max = Vec3(1, 1, 1);  // m
  std::array<bool, 3> periodic = {false, false, false};
  ContactLawSpec law;
  int reorder_every = 10;          // neighbour rebuilds between spatial reorders (0: never)
  int guard_every = 1000;          // steps between state checks (NaN, overlap blow-up)
  double max_overlap_ratio = 0.2;  // overlap / R* above which the run stops (a blow-up)
  // Share of the particles outside the domain (non-periodic axes) above which the run stops
  // with "lost particles"; 1: never.
  double max_lost_fraction = 1.0;
  // Below this many particles the step runs on one thread: waking the team costs more than the
  // work (a two-particle scene was 80x slower with two threads on a busy machine).
  int min_parallel_particles = 1000;
};

/// Receives every contact evaluated (impact analysis). Called from inside an OpenMP critical
/// section: meant for small verification scenes, not production runs.
class ContactObserver {
 public:
  virtual ~ContactObserver() = default;
  virtual void pair_contact(int i, int j, const ContactInput& in, const ContactOutput& out) {}
  virtual void wall_contact(int i, int wall, const ContactInput& in, const ContactOutput& out) {}
};

struct EnergyReport {
  double kinetic = 0, rotational = 0, potential = 0, elastic = 0;  // J
  double total() const { return kinetic + rotational + potential + elastic; }
};

struct NeighbourStats {
  long long rebuilds = 0;       // pair list rebuilds (each renews the wall lists too)
  long long wall_rebuilds = 0;  // rebuilds of the wall candidate lists alone
  long long pairs = 0;          // entries of the pair list
  long long contacts = 0;       // pairs touching at the last force evaluation
  long long wall_entries = 0;
};

class DemSystem {
 public:
  DemSystem(DemOptions options, MaterialTable materials);
  ~DemSystem();

  ParticleArrays& particles() { return p_; }
  const ParticleArrays& particles() const { return p_; }
  const MaterialTable& materials() const { return materials_; }
  const DemOptions& options() const { return opt_; }
  int add_wall(std::unique_ptr<Wall> wall);
  Wall& wall(int i) { return *walls_[i]; }
  const Wall& wall(int i) const { return *walls_[i]; }
  int wall_count() const { return static_cast<int>(walls_.size()); }
  /// Readies the walls' feature search for sphere_overlaps_wall (after walls moved or were
  /// added; a neighbour rebuild does it too).
  void prepare_wall_queries();
  /// True if a sphere at centre (m) of radius r (m) would overlap any wall: a placement check
  /// (insertion), before the particle exists. Needs prepare_wall_queries() since the walls last
  /// changed.
  bool sphere_overlaps_wall(const Vec3& centre, double radius) const;
  void set_observer(ContactObserver* o) { observer_ = o; }
  void set_dt(double dt) { opt_.dt = dt; }
  void set_gravity(const Vec3& g) { opt_.gravity = g; }

  /// Advances one velocity-Verlet step.
  void step();
  double time() const { return time_; }
  long long step_count() const { return steps_; }
  /// Forces a neighbour rebuild at the next step (after particles were added or moved).
  void invalidate() { forces_valid_ = false; }

  /// Largest normal approach speed -(v_i - v_j) . n at the onset of a contact (an impact),
  /// over particle pairs and walls, since the last reset_impact_speed(), m/s: the speed the
  /// Hertz time-step criterion (dem.impact_speed) must cover.
  double max_impact_speed() const { return max_impact_speed_; }
  void reset_impact_speed() { max_impact_speed_ = 0; }

  EnergyReport energy() const;
  /// The particles' translational kinetic energy, sum 1/2 m v^2, J: energy().kinetic without
  /// the contacts' elastic energy (a pass over every contact).
  double kinetic_energy() const;
  NeighbourStats neighbour_stats() const;
  /// Particles outside the domain on a non-periodic axis.
  long long particles_outside_domain() const;
  /// Throws InstabilityError with a named diagnosis ("non-finite state", "overlap blow-up",
  /// "lost particles") if any state is non-finite, an overlap blew up or too many particles
  /// left the domain (DemOptions::max_lost_fraction).
  void check_state() const;
  /// Largest overlap / R* over current contacts.
  double max_overlap_ratio() const;
  /// Mean number of contacts per particle (pairs counted twice, walls once).
  double coordination_number() const;
  /// Minimum-image displacement x_i - x_j.
  Vec3 displacement(const Vec3& a, const Vec3& b) const;
  size_t memory_bytes() const;

 private:
  friend class DemCheckpoint;
  using Kernel = void (DemSystem::*)();
  template <class N, class D, class T, class R>
  void compute_forces_impl();
  static Kernel select_kernel(const ContactLawSpec& law);
  template <class N>
  double elastic_energy_impl() const;
  void compute_forces();
  /// Sets pair_range_ and wall_range_ for nthreads, unless they are set for the current lists.
  void update_thread_ranges(int nthreads);
  /// Rebuilds the pair list and the wall candidate lists.
  void rebuild();
  /// Contact histories of touching contacts, by particle index (CSR), with their partner:
  /// the other particle's id, or wall * 2^32 + feature.
  struct KeptHistories {
    std::vector<int> offset;  // empty: none kept
    std::vector<int64_t> partner;
    std::vector<ContactHistory> history;
    /// The history kept for particle old_i with this partner, if any.
    bool find(int old_i, int64_t partner, ContactHistory& h) const;
  };
  /// The touching entries of a CSR contact list (offset, touch, history), partner_of(k) the
  /// partner of entry k.
  template <class PartnerOf>
  static KeptHistories touching_histories(int n, const std::vector<int>& offset,
                                          const std::vector<unsigned char>& touch,
                                          const std::vector<ContactHistory>& history,
                                          PartnerOf partner_of);
  KeptHistories touching_pair_histories() const;
  KeptHistories touching_wall_histories() const;
  /// Rebuilds the wall candidate lists; old_of[i] is particle i's index when `kept` was taken.
  void build_wall_lists(const KeptHistories& kept, const std::vector<int>& old_of);
  /// Displacements since the last builds, gathered in the drift (one pass over the particles).
  struct Drift {
    double pair_max2 = 0;                                 // largest |x - x_pair_built|^2, m^2
    Vec3 pair_lo = Vec3::Zero(), pair_hi = Vec3::Zero();  // their bounding box, m
    double wall_max2 = 0;                                 // largest |x - x_wall_built|^2, m^2
  };
  enum class RebuildNeed { None, WallLists, All };
  RebuildNeed rebuild_need(const Drift& drift) const;
  void check_pairs_defined() const;
  void wrap(Vec3& x) const;

  DemOptions opt_;
  MaterialTable materials_;
  ParticleArrays p_;
  std::vector<std::unique_ptr<Wall>> walls_;
  ContactObserver* observer_ = nullptr;
  Kernel kernel_ = nullptr;
  double time_ = 0;
  long long steps_ = 0;
  bool forces_valid_ = false;
  Vec3 box_ = Vec3::Zero(), inv_box_ = Vec3::Zero();  // periodic lengths (0 on other axes)
  bool any_periodic_ = false;

  // Verlet half list (i < j in the current order), CSR by particle.
  CellGrid grid_;
  std::vector<int> pair_offset_, pair_j_;
  std::vector<ContactHistory> pair_hist_;
  std::vector<unsigned char> pair_touch_;
  // Wall candidates per particle, grouped by wall, CSR by particle.
  std::vector<int> wall_offset_, wall_id_, wall_feature_;
  std::vector<ContactHistory> wall_hist_;
  std::vector<unsigned char> wall_touch_;
  std::vector<Vec3> built_position_;       // at the last pair list build
  std::vector<Vec3> wall_built_position_;  // at the last wall list build
  long long rebuilds_ = 0, wall_rebuilds_ = 0;
  double max_impact_speed_ = 0;
  double max_radius_ = 0;
  // The force loops' particle ranges per thread (thread_ranges.hpp), for ranges_threads_ threads;
  // 0 after a rebuild of either list. The work per entry against a particle's own loop overhead
  // of 1: a pair list entry costs a distance test and, for the touching ones (most of a bed's
  // entries), a contact evaluation; a wall candidate costs a closest point on a triangle and
  // its grouping, a particle without candidates almost nothing. Measured on the trough's
  // transport (2 threads, perf): with a wall weight of 4, 16, 32 and 48 the worker waited for
  // 8.4, 7.3, 7.1 and 6.5 % of the samples, and at 48 the two threads' force loops took 26.4 and
  // 26.5 % (bench/RESULTS.md "trough: the DEM force loops' balance").
  static constexpr int kPairEntryWork = 4;
  static constexpr int kWallEntryWork = 48;
  std::vector<int> pair_range_, wall_range_;
  int ranges_threads_ = 0;
  // Per-thread force and torque buffers for threads 1..T-1 (thread 0 writes the particle arrays).
  std::vector<std::vector<Vec3>> thread_force_, thread_torque_;
};

/// Time-step limits after DESIGN.md section 3.
struct TimeStepReport {
  double rayleigh_s = 0;  // dt_R = pi R sqrt(rho/G) / (0.1631 v + 0.8766), smallest sphere
  double hertz_s = 0;     // contact time at the largest expected impact speed
  double dt_s = 0;        // the step used
  double fraction_rayleigh = 0, fraction_hertz = 0;
  // What set the step: "rayleigh" or "hertz" (automatic, the smaller limit), "given" (dem.dt).
  std::string criterion;
  std::vector<std::string> warnings;
  // Non-empty when a given step exceeds the stop limits below: the diagnosis, starting with
  // "time step too large for the stiffness".
  std::string too_large;
};
/// Safe fractions: dt <= 0.2 dt_R and dt <= t_contact / 20 (at least 20 steps per contact).
inline constexpr double kSafeRayleighFraction = 0.2;
inline constexpr double kSafeHertzFraction = 0.05;
/// Stop limits of a given step. Above one Rayleigh time the step is longer than an elastic
/// (Rayleigh) wave takes to cross the smallest sphere; above t_contact / 10 fewer than 10 steps
/// resolve the stiffest binary contact at the impact speed (velocity Verlet on a linear spring
/// is unstable above t_contact / 1.57; at 10 steps the rebound energy is already off by
/// several percent). Between the safe and the stop limits the run warns.
inline constexpr double kMaxRayleighFraction = 1.0;
inline constexpr double kMaxHertzFraction = 0.1;
/// Computes the limits for the particles and walls of `system`. dt > 0: that step, reported;
/// dt = 0: automatic, min(rayleigh_fraction * dt_R, kSafeHertzFraction * t_contact).
TimeStepReport time_step_report(const DemSystem& system, double dt, double impact_speed,
                                double rayleigh_fraction);
/// Rayleigh time of a sphere, s.
double rayleigh_time(double radius, double density, double shear_modulus, double poisson);

}  // namespace beltlab::dem
