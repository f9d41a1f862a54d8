#pragma once
// The DEM engine: particles, walls and their contacts, advanced by velocity Verlet. Its parts,
// each in its own file (the way LAMMPS separates neighbor, pair, fix nve and compute):
//   neighbour_list.hpp   which pairs and wall features a particle may touch (cells + skin)
//   force_kernel.cpp     the contact forces over those lists (one kernel per contact law)
//   velocity_verlet.cpp  the time step: kicks, drift, list rebuilds, the state guard
//   dem_diagnostics.cpp  energies, neighbour statistics, coordination, the state checks
//   time_step.hpp        the time-step limits (Rayleigh, Hertz) and their report
// Threads: OpenMP over particles; each thread sums pair forces into its own buffer (no atomics),
// reduced once per step.
#include <memory>
#include <optional>
#include <vector>

#include "contact_law.hpp"
#include "contact_models.hpp"
#include "dem_domain.hpp"
#include "dem_options.hpp"
#include "material.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"
#include "wall.hpp"

namespace beltlab::dem {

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

  /// Advances one velocity-Verlet step (velocity_verlet.cpp).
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

  // Diagnostics (dem_diagnostics.cpp).
  /// motion_energy() and elastic_energy().
  EnergyReport energy() const;
  /// Kinetic, rotational and potential energy, J (elastic 0): the particles' state alone.
  EnergyReport motion_energy() const;
  /// The contacts' elastic energy, J: the normal springs of every touching pair and wall
  /// contact at the current positions (a pass over every contact, as long as a force
  /// evaluation's distance tests).
  double elastic_energy() const;
  /// The next step's force evaluation (the one at the step's end positions) also sums the
  /// contacts' elastic energy, as elastic_energy() would, for elastic_energy_of_last_step(). One
  /// request serves one step: a caller that needs the energy after some steps only (the coupling,
  /// after its last sub-cycle) pays nothing in the others.
  void request_elastic_energy() { elastic_requested_ = true; }
  /// That sum, J, if the last step's force evaluation was asked for it and the particle count
  /// has not changed since; nullopt otherwise. It is elastic_energy() at the current positions
  /// (to the round-off of another summation order) as long as nothing moved the particles
  /// after that step.
  std::optional<double> elastic_energy_of_last_step() const;
  /// elastic_energy_of_last_step() where the last step summed it, elastic_energy() (a pass over
  /// every contact) where it did not: for a caller that reads the energy right after a step it
  /// may have asked for the sum in.
  double elastic_energy_after_step() const;
  /// The largest particle speed |v|, m/s (0 without particles).
  double max_speed() const;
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
  Vec3 displacement(const Vec3& a, const Vec3& b) const { return domain_.displacement(a, b); }
  size_t memory_bytes() const;

 private:
  friend class DemCheckpoint;
  using Kernel = void (DemSystem::*)();
  // The force kernel (force_kernel.cpp): one instantiation per combination of the contact
  // law's slots, chosen once.
  template <class N, class D, class T, class R>
  void compute_forces_impl();
  static Kernel select_kernel(const ContactLawSpec& law);
  void compute_forces();
  template <class N>
  double elastic_energy_impl() const;
  /// Throws InputError if particles of a material can touch a material (a particle's or a
  /// wall's) that has no [[pairs]] entry with it.
  void check_pairs_defined() const;

  DemOptions opt_;
  MaterialTable materials_;
  DemDomain domain_;
  ParticleArrays p_;
  std::vector<std::unique_ptr<Wall>> walls_;
  NeighbourList neighbours_;
  ContactObserver* observer_ = nullptr;
  Kernel kernel_ = nullptr;
  double time_ = 0;
  long long steps_ = 0;
  bool forces_valid_ = false;
  double max_impact_speed_ = 0;
  // request_elastic_energy: asked for the next step; asked for the force evaluation running now
  // (read by the kernel); the sum, with the step count and particle count it belongs to.
  bool elastic_requested_ = false, sum_elastic_now_ = false;
  double elastic_sum_ = 0;
  long long elastic_step_ = -1;
  size_t elastic_particles_ = 0;
  // Per-thread force and torque buffers for threads 1..T-1 (thread 0 writes the particle arrays).
  std::vector<std::vector<Vec3>> thread_force_, thread_torque_;
};

}  // namespace beltlab::dem
