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

template <class PartnerOf>
void NeighbourList::KeptHistories::take(int n, const std::vector<int>& list_offset,
                                        const std::vector<unsigned char>& touch,
                                        const std::vector<ContactHistory>& list_history,
                                        PartnerOf partner_of) {
  offset.clear();
  partner.clear();
  history.clear();
  if (list_offset.size() != static_cast<size_t>(n) + 1) return;
  offset.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    for (int k = list_offset[i]; k < list_offset[i + 1]; ++k)
      if (touch[k]) {
        partner.push_back(partner_of(k));
        history.push_back(list_history[k]);
      }
    offset[i + 1] = static_cast<int>(partner.size());
  }
}

int NeighbourList::KeptHistories::find(int old_i, int64_t with) const {
  if (offset.empty()) return -1;
  for (int k = offset[old_i]; k < offset[old_i + 1]; ++k)
    if (partner[k] == with) return k;
  return -1;
}

void NeighbourList::KeptHistories::restore(const std::vector<int>& found,
                                           std::vector<ContactHistory>& list_history,
                                           std::vector<unsigned char>& list_touch, int base) const {
  for (size_t e = 0; e < found.size(); ++e) {
    const int f = found[e];
    ContactHistory h;
    if (f > 0) {
      h = history[f - 1];
    } else if (f < 0) {
      // The pair was stored as (j, i) before a reorder: its history is seen from the other
      // particle, so the shear displacement (of i relative to j) and the rolling torque (on i)
      // change sign.
      h.shear = -history[-f - 1].shear;
      h.rolling = -history[-f - 1].rolling;
    }
    list_history[base + e] = h;
    list_touch[base + e] = f != 0;
  }
}

void NeighbourList::ThreadEntries::clear() {
  first.clear();
  second.clear();
  found.clear();
}

std::vector<NeighbourList::ThreadEntries>& NeighbourList::thread_entries(int nthreads) {
  thread_entries_.resize(nthreads);
  for (auto& e : thread_entries_) e.clear();
  return thread_entries_;
}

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

void NeighbourList::keep_touching_pair_histories(const ParticleArrays& p) {
  kept_pairs_.take(static_cast<int>(p.size()), pairs_.offset, pairs_.touch, pairs_.history,
                   [&](int k) { return p.id[pairs_.j[k]]; });
}

void NeighbourList::keep_touching_wall_histories(const ParticleArrays& p) {
  const WallCandidates& w = wall_candidates_;
  kept_walls_.take(static_cast<int>(p.size()), w.offset, w.touch, w.history,
                   [&](int k) { return (int64_t(w.wall[k]) << 32) | int64_t(w.feature[k]); });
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
  keep_touching_pair_histories(p);
  keep_touching_wall_histories(p);
  const KeptHistories& kept = kept_pairs_;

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
  std::vector<ThreadEntries>& entries = thread_entries(nthreads);
  std::vector<int>& count = entry_count_;
  count.assign(n, 0);
  std::vector<int>& chunk_begin = chunk_begin_;
  chunk_begin.assign(nthreads + 1, 0);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const auto [i0, i1] = thread_share(n, t, chunk_begin);
    auto& partners = entries[t].first;
    auto& found = entries[t].found;
    // The particles are binned in cell order (reordered every few builds, and moving little in
    // between): consecutive particles mostly share a cell, and with it the block of cells.
    int cells[27];
    int block_of = -1, nc = 0;
    for (int i = i0; i < i1; ++i) {
      const Vec3& xi = p.position[i];
      const double ri = p.radius[i];
      const int ci = grid_.binned_cell(i);
      if (ci != block_of) {
        nc = grid_.neighbour_cells(ci, cells);
        block_of = ci;
      }
      const size_t first = partners.size();
      for (int q = 0; q < nc; ++q)
        for (const int* pj = grid_.begin(cells[q]); pj != grid_.end(cells[q]); ++pj) {
          const int j = *pj;
          if (j <= i) continue;
          const double cut = ri + p.radius[j] + opt_.skin;
          if (squared_length(domain_.displacement(xi, p.position[j])) < cut * cut)
            partners.push_back(j);
        }
      // Ascending j: streaming access in the force loop.
      std::sort(partners.begin() + first, partners.end());
      for (size_t k = first; k < partners.size(); ++k) {
        const int j = partners[k];
        const int same = kept.find(old_of[i], p.id[j]);
        const int flipped = same < 0 ? kept.find(old_of[j], p.id[i]) : -1;
        found.push_back(same >= 0 ? same + 1 : flipped >= 0 ? -(flipped + 1) : 0);
      }
      count[i] = static_cast<int>(partners.size() - first);
    }
    // Each thread copies its entries into the list once the offsets are known.
#pragma omp barrier
#pragma omp single
    {
      pairs_.offset.assign(n + 1, 0);
      for (int i = 0; i < n; ++i) pairs_.offset[i + 1] = pairs_.offset[i] + count[i];
      pairs_.j.resize(pairs_.offset[n]);
      pairs_.history.resize(pairs_.offset[n]);
      pairs_.touch.resize(pairs_.offset[n]);
    }
    const int base = pairs_.offset[chunk_begin[t]];
    std::copy(partners.begin(), partners.end(), pairs_.j.begin() + base);
    kept.restore(found, pairs_.history, pairs_.touch, base);
  }

  // 4. Wall candidates per particle.
  build_wall_lists(p, old_of);
  built_position_ = p.position;
  ++rebuilds_;
}

void NeighbourList::rebuild_wall_lists(const ParticleArrays& p) {
  keep_touching_wall_histories(p);
  build_wall_lists(p, identity_order(static_cast<int>(p.size())));
  ++wall_rebuilds_;
}

void NeighbourList::build_wall_lists(const ParticleArrays& p, const std::vector<int>& old_of) {
  const KeptHistories& kept = kept_walls_;
  const int n = static_cast<int>(p.size());
  const int nthreads = threads_for(p);
  const int nwalls = static_cast<int>(walls_.size());
  for (auto& w : walls_) w->prepare_build();
  std::vector<ThreadEntries>& entries = thread_entries(nthreads);
  std::vector<int>& wcount = entry_count_;
  wcount.assign(n, 0);
  std::vector<int>& chunk_begin = chunk_begin_;
  chunk_begin.assign(nthreads + 1, 0);
  WallCandidates& c = wall_candidates_;
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const auto [i0, i1] = thread_share(n, t, chunk_begin);
    std::vector<int>& wid = entries[t].first;
    std::vector<int>& wfeat = entries[t].second;
    std::vector<int>& wfound = entries[t].found;
    std::vector<int> feats;
    for (int i = i0; i < i1; ++i) {
      const size_t first = wid.size();
      for (int w = 0; w < nwalls; ++w) {
        feats.clear();
        walls_[w]->near_features(p.position[i], p.radius[i], opt_.skin, feats);
        for (int f : feats) {
          const int found = kept.find(old_of[i], (int64_t(w) << 32) | int64_t(f));
          wid.push_back(w);
          wfeat.push_back(f);
          wfound.push_back(found + 1);
        }
      }
      wcount[i] = static_cast<int>(wid.size() - first);
    }
    // Each thread copies its entries into the lists once the offsets are known.
#pragma omp barrier
#pragma omp single
    {
      c.offset.assign(n + 1, 0);
      for (int i = 0; i < n; ++i) c.offset[i + 1] = c.offset[i] + wcount[i];
      const int nw = c.offset[n];
      c.wall.resize(nw);
      c.feature.resize(nw);
      c.history.resize(nw);
      c.touch.resize(nw);
    }
    const int base = c.offset[chunk_begin[t]];
    std::copy(wid.begin(), wid.end(), c.wall.begin() + base);
    std::copy(wfeat.begin(), wfeat.end(), c.feature.begin() + base);
    kept.restore(wfound, c.history, c.touch, base);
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
  // The build's working memory, held between builds.
  for (const ThreadEntries& e : thread_entries_)
    b += (e.first.capacity() + e.second.capacity() + e.found.capacity()) * sizeof(int);
  for (const KeptHistories* k : {&kept_pairs_, &kept_walls_})
    b += k->offset.capacity() * sizeof(int) + k->partner.capacity() * sizeof(int64_t) +
         k->history.capacity() * sizeof(ContactHistory);
  b += (entry_count_.capacity() + chunk_begin_.capacity()) * sizeof(int);
  return b;
}

}  // namespace beltlab::dem
