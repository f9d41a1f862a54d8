#pragma once
// The DEM's neighbour search (LAMMPS's "neighbor"): which particle pairs and which wall features
// a particle may touch before the next rebuild, each entry with its contact's history.
//
// Linked cells (cell_grid.hpp) and a Verlet half list of particle pairs with a skin, rebuilt
// when a particle's displacement relative to the others' common motion exceeds half the skin
// (need()). The wall candidate lists are rebuilt on their own when a particle's displacement
// plus a wall's exceeds the skin: a bulk carried past a fixed wall (the bulk on an Eulerian belt
// mesh) renews its wall candidates every skin / v, but keeps its pair list. Particles are
// reordered by cell every `reorder_every` pair rebuilds for locality. Contact histories survive
// rebuilds and reorders (matched by particle id).
#include <cstdint>
#include <memory>
#include <vector>

#include "cell_grid.hpp"
#include "contact_models.hpp"
#include "dem_domain.hpp"
#include "dem_options.hpp"
#include "particles.hpp"
#include "wall.hpp"

namespace beltlab::dem {

/// The Verlet half list: particle i's entries are [offset[i], offset[i + 1]), partners j > i in
/// the current particle order, ascending.
struct PairList {
  std::vector<int> offset, j;
  std::vector<ContactHistory> history;
  std::vector<unsigned char> touch;  // 1: touching at the last force evaluation
};

/// The wall features within the skin of each particle, CSR by particle and grouped by wall.
struct WallCandidates {
  std::vector<int> offset, wall, feature;
  std::vector<ContactHistory> history;
  std::vector<unsigned char> touch;  // 1: touching at the last force evaluation
};

/// Displacements since the last builds, gathered in the integrator's drift (one pass over the
/// particles).
struct Drift {
  double pair_max2 = 0;                                 // largest |x - x_pair_built|^2, m^2
  Vec3 pair_lo = Vec3::Zero(), pair_hi = Vec3::Zero();  // their bounding box, m
  double wall_max2 = 0;                                 // largest |x - x_wall_built|^2, m^2
};

class NeighbourList {
 public:
  enum class Need { None, WallLists, All };
  /// The options, the domain and the walls are the owning DemSystem's, read at every build.
  NeighbourList(const DemOptions& options, const DemDomain& domain,
                std::vector<std::unique_ptr<Wall>>& walls);

  /// What the drift since the last builds requires: All as well when the lists do not match
  /// the particles (none built yet, particles added).
  Need need(const ParticleArrays& particles, const Drift& drift) const;
  /// Whether the lists were built for these particles (the drift has build positions to use).
  bool sized_for(const ParticleArrays& particles) const;
  /// The particles' positions at the last pair list build and at the last wall list build.
  const std::vector<Vec3>& built_position() const { return built_position_; }
  const std::vector<Vec3>& wall_built_position() const { return wall_built_position_; }
  /// Rebuilds the pair list and the wall candidate lists; reorders the particles by cell every
  /// options.reorder_every rebuilds.
  void rebuild(ParticleArrays& particles);
  /// Rebuilds the wall candidate lists alone, for particles in the order of the last build.
  void rebuild_wall_lists(const ParticleArrays& particles);

  PairList& pairs() { return pairs_; }
  const PairList& pairs() const { return pairs_; }
  WallCandidates& wall_candidates() { return wall_candidates_; }
  const WallCandidates& wall_candidates() const { return wall_candidates_; }
  /// The force loops' particle ranges per thread (thread_ranges.hpp) for n particles and
  /// nthreads threads: thread t's particles are [pair_range()[t], pair_range()[t + 1]) in the
  /// pair loop, and likewise in the wall loop. Kept until the next build.
  void balance(int n, int nthreads);
  const std::vector<int>& pair_range() const { return pair_range_; }
  const std::vector<int>& wall_range() const { return wall_range_; }

  long long rebuilds() const { return rebuilds_; }
  long long wall_rebuilds() const { return wall_rebuilds_; }
  size_t memory_bytes() const;

 private:
  friend class DemCheckpoint;
  /// Contact histories of touching contacts, by particle index (CSR), with their partner: the
  /// other particle's id, or wall * 2^32 + feature.
  struct KeptHistories {
    std::vector<int> offset;  // empty: none kept
    std::vector<int64_t> partner;
    std::vector<ContactHistory> history;
    /// Takes the touching entries of a CSR contact list (offset, touch, history) of n
    /// particles, partner_of(k) the partner of entry k.
    template <class PartnerOf>
    void take(int n, const std::vector<int>& list_offset, const std::vector<unsigned char>& touch,
              const std::vector<ContactHistory>& list_history, PartnerOf partner_of);
    /// The index of the history kept for particle old_i with this partner; -1 if none.
    int find(int old_i, int64_t with) const;
    /// Writes the histories and touch flags of a build's entries into a list from `base` on:
    /// found[e] = k + 1 takes history k, -(k + 1) history k seen from the partner (a pair
    /// stored the other way round before a reorder), 0 none.
    void restore(const std::vector<int>& found, std::vector<ContactHistory>& list_history,
                 std::vector<unsigned char>& list_touch, int base) const;
  };
  /// One thread's entries of a build (pair partners, or wall ids and features) and the kept
  /// history each takes (KeptHistories::restore), before they are concatenated in thread order.
  struct ThreadEntries {
    std::vector<int> first, second;  // partner j; or wall and feature
    std::vector<int> found;
    void clear();
  };
  /// Fills kept_pairs_ (kept_walls_) with the touching pair (wall) contacts of the current lists.
  void keep_touching_pair_histories(const ParticleArrays& particles);
  void keep_touching_wall_histories(const ParticleArrays& particles);
  /// Rebuilds the wall candidate lists; old_of[i] is particle i's index when kept_walls_ was
  /// taken.
  void build_wall_lists(const ParticleArrays& particles, const std::vector<int>& old_of);
  int threads_for(const ParticleArrays& particles) const;
  /// threads_for's count of thread entry buffers, cleared.
  std::vector<ThreadEntries>& thread_entries(int nthreads);

  const DemOptions& opt_;
  const DemDomain& domain_;
  std::vector<std::unique_ptr<Wall>>& walls_;
  CellGrid grid_;
  PairList pairs_;
  WallCandidates wall_candidates_;
  std::vector<Vec3> built_position_;       // at the last pair list build
  std::vector<Vec3> wall_built_position_;  // at the last wall list build
  long long rebuilds_ = 0, wall_rebuilds_ = 0;
  double max_radius_ = 0;
  // The work per entry against a particle's own loop overhead of 1: a pair list entry costs a
  // distance test and, for the touching ones (most of a bed's entries), a contact evaluation; a
  // wall candidate costs a closest point on a triangle and its grouping, a particle without
  // candidates almost nothing. The weights were chosen by measuring the threads' waits on the
  // trough's transport (bench/RESULTS.md "trough: the DEM force loops' balance").
  static constexpr int kPairEntryWork = 4;
  static constexpr int kWallEntryWork = 48;
  std::vector<int> pair_range_, wall_range_;
  int ranges_threads_ = 0;  // 0 after a build of either list
  // A build's working memory, kept from one build to the next: allocated afresh, a bed's lists
  // are mapped from the system and faulted in page by page at every rebuild.
  std::vector<ThreadEntries> thread_entries_;
  KeptHistories kept_pairs_, kept_walls_;
  std::vector<int> entry_count_, chunk_begin_;
};

}  // namespace beltlab::dem
