#include "neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "thread_ranges.hpp"

namespace beltlab::dem {

namespace {

std::vector<int> identity_order(int n) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  return order;
}

/// Thread t's share of the n particles as a parallel region builds per-thread lists: an equal
/// split by count, [n t / nt, n (t + 1) / nt) of the region's nt threads. Its first index goes
/// into chunk_begin[t] (and n into chunk_begin[nt], by the last thread): where the thread's
/// entries start once the per-thread lists are concatenated in thread order.
std::pair<int, int> thread_share(int n, int t, std::vector<int>& chunk_begin) {
  const int nt = omp_get_num_threads();
  const int i0 = static_cast<int>(static_cast<long long>(n) * t / nt);
  const int i1 = static_cast<int>(static_cast<long long>(n) * (t + 1) / nt);
  chunk_begin[t] = i0;
  if (t == nt - 1) chunk_begin[nt] = n;
  return {i0, i1};
}

}  // namespace

/// Contact histories of touching contacts, by particle index (CSR), with their partner: the
/// other particle's id, or wall * 2^32 + feature.
struct NeighbourList::KeptHistories {
  std::vector<int> offset;  // empty: none kept
  std::vector<int64_t> partner;
  std::vector<ContactHistory> history;

  /// The touching entries of a CSR contact list (offset, touch, history), partner_of(k) the
  /// partner of entry k.
  template <class PartnerOf>
  static KeptHistories of(int n, const std::vector<int>& list_offset,
                          const std::vector<unsigned char>& touch,
                          const std::vector<ContactHistory>& list_history, PartnerOf partner_of) {
    KeptHistories kept;
    if (list_offset.size() != static_cast<size_t>(n) + 1) return kept;
    kept.offset.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) {
      for (int k = list_offset[i]; k < list_offset[i + 1]; ++k)
        if (touch[k]) {
          kept.partner.push_back(partner_of(k));
          kept.history.push_back(list_history[k]);
        }
      kept.offset[i + 1] = static_cast<int>(kept.partner.size());
    }
    return kept;
  }

  /// The history kept for particle old_i with this partner, if any.
  bool find(int old_i, int64_t with, ContactHistory& h) const {
    if (offset.empty()) return false;
    for (int k = offset[old_i]; k < offset[old_i + 1]; ++k)
      if (partner[k] == with) {
        h = history[k];
        return true;
      }
    return false;
  }
};

NeighbourList::NeighbourList(const DemOptions& options, const DemDomain& domain,
                             std::vector<std::unique_ptr<Wall>>& walls)
    : opt_(options), domain_(domain), walls_(walls) {}

int NeighbourList::threads_for(const ParticleArrays& p) const {
  return static_cast<int>(p.size()) < opt_.min_parallel_particles ? 1 : omp_get_max_threads();
}

bool NeighbourList::sized_for(const ParticleArrays& p) const {
  return built_position_.size() == p.size() && wall_built_position_.size() == p.size();
}

NeighbourList::Need NeighbourList::need(const ParticleArrays& p, const Drift& drift) const {
  if (!sized_for(p)) return Need::All;
  // Pairs: a pair's distance changes by at most |d_i - d_j| = |(d_i - c) - (d_j - c)| for any
  // common c, so the pair list holds while every displacement stays within half the skin of c.
  // With c = 0 that is the largest displacement; with c the centre of the displacements'
  // bounding box, |d_i - c| is at most half its diagonal, the bound that lets a bulk carried
  // along by the belt as a whole keep its list. The smaller of the two counts.
  const double spread = p.size() > 0 ? 0.5 * (drift.pair_hi - drift.pair_lo).norm() : 0.0;
  if (std::min(std::sqrt(drift.pair_max2), spread) > 0.5 * opt_.skin) return Need::All;
  // The walls do not move with the bulk: a wall candidate list holds the features within the
  // skin of the particle's surface at the build, so it holds while the particle's own
  // displacement plus the wall's stays within the skin.
  double wmax = 0;
  for (const auto& w : walls_) wmax = std::max(wmax, w->displacement_since_build());
  if (!walls_.empty() && std::sqrt(drift.wall_max2) + wmax > opt_.skin) return Need::WallLists;
  return Need::None;
}

NeighbourList::KeptHistories NeighbourList::touching_pair_histories(const ParticleArrays& p) const {
  return KeptHistories::of(static_cast<int>(p.size()), pairs_.offset, pairs_.touch, pairs_.history,
                           [&](int k) { return p.id[pairs_.j[k]]; });
}

NeighbourList::KeptHistories NeighbourList::touching_wall_histories(const ParticleArrays& p) const {
  const WallCandidates& w = wall_candidates_;
  return KeptHistories::of(static_cast<int>(p.size()), w.offset, w.touch, w.history, [&](int k) {
    return (int64_t(w.wall[k]) << 32) | int64_t(w.feature[k]);
  });
}

void NeighbourList::rebuild(ParticleArrays& p) {
  const int n = static_cast<int>(p.size());
  max_radius_ = 0;
  for (double r : p.radius) max_radius_ = std::max(max_radius_, r);
  const double cutoff = 2 * max_radius_ + opt_.skin;
  for (int a = 0; a < 3; ++a)
    if (domain_.periodic()[a] && domain_.periodic_length(a) < 2 * cutoff)
      throw InputError("periodic length on axis " + std::to_string(a) + " (" +
                       std::to_string(domain_.periodic_length(a)) +
                       " m) must be at least twice the neighbour cutoff (" +
                       std::to_string(2 * cutoff) + " m)");

  // 1. Histories of touching contacts, by the particle's current (old) index.
  const KeptHistories kept = touching_pair_histories(p);
  const KeptHistories wkept = touching_wall_histories(p);

  // 2. Bin; reorder by cell now and then for memory locality.
  grid_.setup(opt_.domain_min, opt_.domain_max, opt_.periodic, cutoff);
  grid_.bin(p.position);
  std::vector<int> old_of = identity_order(n);
  if (opt_.reorder_every > 0 && rebuilds_ % opt_.reorder_every == 0) {
    old_of = grid_.order();
    p.permute(old_of);
    grid_.bin(p.position);
  }
  // 3. Pair half list, built per thread over contiguous particle ranges, then concatenated.
  const int nthreads = threads_for(p);
  std::vector<std::vector<int>> tj(nthreads);
  std::vector<std::vector<ContactHistory>> th(nthreads);
  std::vector<std::vector<unsigned char>> tt(nthreads);
  std::vector<int> count(n, 0);
  std::vector<int> chunk_begin(nthreads + 1, 0);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const auto [i0, i1] = thread_share(n, t, chunk_begin);
    auto& partners = tj[t];
    auto& histories = th[t];
    auto& touching = tt[t];
    int cells[27];
    for (int i = i0; i < i1; ++i) {
      const Vec3& xi = p.position[i];
      const double ri = p.radius[i];
      const int nc = grid_.neighbour_cells(grid_.cell_of(xi), cells);
      const size_t first = partners.size();
      for (int q = 0; q < nc; ++q)
        for (const int* pj = grid_.begin(cells[q]); pj != grid_.end(cells[q]); ++pj) {
          const int j = *pj;
          if (j <= i) continue;
          const double cut = ri + p.radius[j] + opt_.skin;
          if (domain_.displacement(xi, p.position[j]).squaredNorm() < cut * cut)
            partners.push_back(j);
        }
      // Ascending j: streaming access in the force loop.
      std::sort(partners.begin() + first, partners.end());
      for (size_t k = first; k < partners.size(); ++k) {
        ContactHistory h;
        const int j = partners[k];
        bool found = kept.find(old_of[i], p.id[j], h);
        if (!found && kept.find(old_of[j], p.id[i], h)) {
          // The pair was stored as (j, i) before a reorder: its history is seen from the other
          // particle, so the shear displacement (of i relative to j) and the rolling torque (on
          // i) change sign.
          found = true;
          h.shear = -h.shear;
          h.rolling = -h.rolling;
        }
        histories.push_back(h);
        touching.push_back(found ? 1 : 0);
      }
      count[i] = static_cast<int>(partners.size() - first);
    }
  }
  pairs_.offset.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) pairs_.offset[i + 1] = pairs_.offset[i] + count[i];
  pairs_.j.resize(pairs_.offset[n]);
  pairs_.history.resize(pairs_.offset[n]);
  pairs_.touch.resize(pairs_.offset[n]);
  for (int t = 0; t < nthreads; ++t) {
    if (tj[t].empty()) continue;
    const int base = pairs_.offset[chunk_begin[t]];
    std::copy(tj[t].begin(), tj[t].end(), pairs_.j.begin() + base);
    std::copy(th[t].begin(), th[t].end(), pairs_.history.begin() + base);
    std::copy(tt[t].begin(), tt[t].end(), pairs_.touch.begin() + base);
  }

  // 4. Wall candidates per particle.
  build_wall_lists(p, wkept, old_of);
  built_position_ = p.position;
  ++rebuilds_;
}

void NeighbourList::rebuild_wall_lists(const ParticleArrays& p) {
  build_wall_lists(p, touching_wall_histories(p), identity_order(static_cast<int>(p.size())));
  ++wall_rebuilds_;
}

void NeighbourList::build_wall_lists(const ParticleArrays& p, const KeptHistories& kept,
                                     const std::vector<int>& old_of) {
  const int n = static_cast<int>(p.size());
  const int nthreads = threads_for(p);
  const int nwalls = static_cast<int>(walls_.size());
  for (auto& w : walls_) w->prepare_build();
  std::vector<std::vector<int>> wid(nthreads), wfeat(nthreads);
  std::vector<std::vector<ContactHistory>> wh(nthreads);
  std::vector<std::vector<unsigned char>> wt(nthreads);
  std::vector<int> wcount(n, 0);
  std::vector<int> chunk_begin(nthreads + 1, 0);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const auto [i0, i1] = thread_share(n, t, chunk_begin);
    std::vector<int> feats;
    for (int i = i0; i < i1; ++i) {
      const size_t first = wid[t].size();
      for (int w = 0; w < nwalls; ++w) {
        feats.clear();
        walls_[w]->near_features(p.position[i], p.radius[i], opt_.skin, feats);
        for (int f : feats) {
          ContactHistory h;
          const bool found = kept.find(old_of[i], (int64_t(w) << 32) | int64_t(f), h);
          wid[t].push_back(w);
          wfeat[t].push_back(f);
          wh[t].push_back(h);
          wt[t].push_back(found ? 1 : 0);
        }
      }
      wcount[i] = static_cast<int>(wid[t].size() - first);
    }
  }
  WallCandidates& c = wall_candidates_;
  c.offset.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) c.offset[i + 1] = c.offset[i] + wcount[i];
  const int nw = c.offset[n];
  c.wall.resize(nw);
  c.feature.resize(nw);
  c.history.resize(nw);
  c.touch.resize(nw);
  for (int t = 0; t < nthreads; ++t) {
    if (wid[t].empty()) continue;
    const int base = c.offset[chunk_begin[t]];
    std::copy(wid[t].begin(), wid[t].end(), c.wall.begin() + base);
    std::copy(wfeat[t].begin(), wfeat[t].end(), c.feature.begin() + base);
    std::copy(wh[t].begin(), wh[t].end(), c.history.begin() + base);
    std::copy(wt[t].begin(), wt[t].end(), c.touch.begin() + base);
  }
  wall_built_position_ = p.position;
  for (auto& w : walls_) w->mark_built();
  ranges_threads_ = 0;  // both lists' ranges: a pair list rebuild ends here too
}

void NeighbourList::balance(int n, int nthreads) {
  if (ranges_threads_ == nthreads) return;
  pair_range_ = balanced_ranges(pairs_.offset, kPairEntryWork, n, nthreads);
  wall_range_ = balanced_ranges(wall_candidates_.offset, kWallEntryWork, n, nthreads);
  ranges_threads_ = nthreads;
}

size_t NeighbourList::memory_bytes() const {
  size_t b = (built_position_.capacity() + wall_built_position_.capacity()) * sizeof(Vec3);
  b += pairs_.offset.capacity() * sizeof(int) + pairs_.j.capacity() * sizeof(int) +
       pairs_.history.capacity() * sizeof(ContactHistory) + pairs_.touch.capacity();
  const WallCandidates& c = wall_candidates_;
  b += c.offset.capacity() * sizeof(int) + c.wall.capacity() * sizeof(int) +
       c.feature.capacity() * sizeof(int) + c.history.capacity() * sizeof(ContactHistory) +
       c.touch.capacity();
  return b;
}

}  // namespace beltlab::dem
