// The DEM force kernel (LAMMPS's "pair"): the contact forces of every pair list entry and wall
// candidate (neighbour_list.hpp) under the contact law's four slots (contact_models.hpp), one
// instantiation per combination of slots. The pair contacts of a bed are evaluated in batches,
// a register of contacts at a time (contact_lanes.hpp); the wall contacts one by one, with the
// same slot functions on double.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dem_system.hpp"

namespace beltlab::dem {

namespace {

// The size of a pair list's histories above which the force loop asks for each entry's history
// ahead of its use (below). Half the last-level cache of one core complex of the project's
// machine (AMD EPYC, 32 MB): bench/RESULTS.md "DEM: the pair histories asked for ahead".
constexpr size_t kPrefetchHistoryBytes = size_t{16} << 20;
constexpr int kBatch = 64;  // pair contacts per batch, a multiple of Lanes::size()
static_assert(kBatch % Lanes::size() == 0);

/// One real per contact of a batch, aligned for lane loads.
struct BatchColumn {
  alignas(64) double v[kBatch];
  Lanes lanes(int l0) const { return Lanes(v + l0, stdx::vector_aligned); }
  void store(int l0, const Lanes& a) { a.copy_to(v + l0, stdx::vector_aligned); }
};

/// One 3-vector per contact of a batch, a column per component.
struct BatchColumn3 {
  BatchColumn x, y, z;
  void set(int l, const Vec3& a) {
    x.v[l] = a.x();
    y.v[l] = a.y();
    z.v[l] = a.z();
  }
  Vec3 at(int l) const { return Vec3(x.v[l], y.v[l], z.v[l]); }
  LaneVec3 lanes(int l0) const { return {x.lanes(l0), y.lanes(l0), z.lanes(l0)}; }
  void store(int l0, const LaneVec3& a) {
    x.store(l0, a.x);
    y.store(l0, a.y);
    z.store(l0, a.z);
  }
};

/// The touching pair contacts of a run of pair list entries (entry k, particles i < j): their
/// state gathered from the particles, the contact law over them in lanes, their forces and
/// histories to be scattered back in list order.
struct PairBatch {
  alignas(64) int i[kBatch], j[kBatch], k[kBatch], coef[kBatch];
  BatchColumn3 d, v_rel, omega_i, omega_j, shear, rolling;  // in (shear, rolling: out)
  BatchColumn r_i, r_j, m_i, m_j;                           // in
  BatchColumn3 force, torque_i, torque_j;                   // out
  BatchColumn approach_speed;                               // out
  BatchColumn3 tangential_force;                            // out, for an observer
  BatchColumn normal_force, normal_stiffness;               // out, for an observer
};

/// The contact law's input for a pair of spheres at centre distance d = x_i - x_j.
template <class R, class Real, class V3>
BELTLAB_HOT ContactInputT<Real, V3> pair_contact_input(const V3& d, const Real& r_i,
                                                       const Real& r_j, const Real& m_i,
                                                       const Real& m_j, double dt) {
  ContactInputT<Real, V3> in;
  in.dt = dt;
  const Real rs = r_i + r_j;
  const Real dist = lane::sqrt(d.squaredNorm());
  in.n = d * Real(1.0 / dist);
  in.overlap = rs - dist;
  in.r_i = r_i;
  in.r_j = r_j;
  in.r_eff = r_i * r_j / rs;
  in.m_eff = m_i * m_j / (m_i + m_j);
  if constexpr (std::is_same_v<R, EpsdRolling> || std::is_same_v<R, CdtRolling>) {
    const Real a = 1.4 * m_i * r_i * r_i, b = 1.4 * m_j * r_j * r_j;
    in.rolling_inertia = a * b / (a + b);  // I + m r^2 = 7/5 m r^2 for a solid sphere
  }
  return in;
}

/// The pair coefficients of lanes [l0, l0 + Lanes::size()) of a batch: one broadcast where the
/// lanes share a pair of materials (a bed of one material), lane by lane where they do not.
PairCoefficientsT<Lanes> lane_coefficients(const PairCoefficients* table, const int* coef) {
  PairCoefficientsT<Lanes> c;
  bool shared = true;
  for (size_t l = 1; l < Lanes::size(); ++l) shared = shared && coef[l] == coef[0];
  if (shared) {
    PairCoefficients::for_each_field(c, table[coef[0]], [](Lanes& a, double b) { a = b; });
    return c;
  }
  for (size_t l = 0; l < Lanes::size(); ++l)
    PairCoefficients::for_each_field(c, table[coef[l]], [l](Lanes& a, double b) { a[l] = b; });
  return c;
}

/// The contact law over the first `size` contacts of a batch, Lanes::size() at a time. The tail
/// of the last register is padded with copies of the first contact, whose results are not used.
/// The normal force, normal stiffness and tangential force are stored for an observer only.
template <class N, class D, class T, class R>
void evaluate_pair_batch(PairBatch& b, int size, const PairCoefficients* table, double dt,
                         bool observed) {
  const int padded = (size + Lanes::size() - 1) / Lanes::size() * Lanes::size();
  for (int l = size; l < padded; ++l) {
    b.coef[l] = b.coef[0];
    for (BatchColumn3* c : {&b.d, &b.v_rel, &b.omega_i, &b.omega_j, &b.shear, &b.rolling})
      c->set(l, c->at(0));
    for (BatchColumn* c : {&b.r_i, &b.r_j, &b.m_i, &b.m_j}) c->v[l] = c->v[0];
  }
  for (int l0 = 0; l0 < padded; l0 += Lanes::size()) {
    ContactInputT<Lanes, LaneVec3> in = pair_contact_input<R>(
        b.d.lanes(l0), b.r_i.lanes(l0), b.r_j.lanes(l0), b.m_i.lanes(l0), b.m_j.lanes(l0), dt);
    in.v_rel = b.v_rel.lanes(l0);
    in.omega_i = b.omega_i.lanes(l0);
    in.omega_j = b.omega_j.lanes(l0);
    const PairCoefficientsT<Lanes> c = lane_coefficients(table, b.coef + l0);
    in.c = &c;
    ContactHistoryT<LaneVec3> h;
    h.shear = b.shear.lanes(l0);
    h.rolling = b.rolling.lanes(l0);
    ContactOutputT<Lanes, LaneVec3> out;
    evaluate_contact<N, D, T, R>(in, h, out);
    b.shear.store(l0, h.shear);
    b.rolling.store(l0, h.rolling);
    b.force.store(l0, out.force);
    b.torque_i.store(l0, out.torque_i);
    b.torque_j.store(l0, out.torque_j);
    b.approach_speed.store(l0, -in.v_rel.dot(in.n));
    if (observed) {
      b.tangential_force.store(l0, out.tangential_force);
      b.normal_force.store(l0, out.normal_force);
      b.normal_stiffness.store(l0, out.normal_stiffness);
    }
  }
}

}  // namespace

template <class N, class D, class T, class R>
void DemSystem::compute_forces_impl() {
  const int n = static_cast<int>(p_.size());
  const int nthreads = n < opt_.min_parallel_particles ? 1 : omp_get_max_threads();
  if (static_cast<int>(thread_force_.size()) != nthreads - 1) {
    thread_force_.assign(std::max(0, nthreads - 1), {});
    thread_torque_.assign(std::max(0, nthreads - 1), {});
  }
  neighbours_.balance(n, nthreads);
  PairList& pairs = neighbours_.pairs();
  WallCandidates& cands = neighbours_.wall_candidates();
  const std::vector<int>& pair_range = neighbours_.pair_range();
  const std::vector<int>& wall_range = neighbours_.wall_range();
  for (auto& w : walls_) w->begin_step(nthreads);
  const Vec3* __restrict x = p_.position.data();
  const Vec3* __restrict v = p_.velocity.data();
  const Vec3* __restrict w = p_.omega.data();
  const double* __restrict rad = p_.radius.data();
  const double* __restrict mass = p_.mass.data();
  const int* __restrict mat = p_.material.data();
  const int nmat = materials_.size();
  const PairCoefficients* coeffs = &materials_.pair(0, 0);
  const double dt = opt_.dt;
  std::vector<double> thread_impact(nthreads, max_impact_speed_);
  // request_elastic_energy: each thread sums its contacts' elastic energy (N::energy, as
  // DemSystem::elastic_energy), the threads' sums added in thread order after the loops.
  const bool sum_elastic = sum_elastic_now_;
  std::vector<double> thread_elastic(nthreads, 0.0);

  // Each thread sums its pair and wall contacts into its own buffer (thread 0: the particle
  // arrays), over its own particle ranges, without a barrier between the two loops; one
  // barrier, then the buffers are added. The ranges balance each loop's work (balanced_ranges):
  // the particles are in cell order, lowest layer first, so an equal split by particles gives
  // thread 0 every belt contact of a bed, and its partners wait for it.
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    Vec3* F;
    Vec3* M;
    if (t == 0) {
      F = p_.force.data();
      M = p_.torque.data();
    } else {
      thread_force_[t - 1].resize(n);
      thread_torque_[t - 1].resize(n);
      F = thread_force_[t - 1].data();
      M = thread_torque_[t - 1].data();
    }
    std::fill(F, F + n, Vec3::Zero());
    std::fill(M, M + n, Vec3::Zero());
    double impact_speed = thread_impact[t];
    double elastic = 0;
    ContactInput in;
    in.dt = dt;
    ContactOutput out;
    // Pairs in batches: the distance test of every list entry collects the touching ones,
    // whose state is gathered into the batch; the contact law runs over the batch in vector
    // lanes; forces, torques and histories go back in list order (the sums of a particle's
    // forces in the same order as contact by contact).
    PairBatch batch;
    // The list's arrays as plain pointers: the loops store through unsigned char (touch), which
    // may alias anything, and would reload each vector's data pointer after every such store.
    const int* __restrict list_offset = pairs.offset.data();
    const int* __restrict list_j = pairs.j.data();
    unsigned char* __restrict list_touch = pairs.touch.data();
    ContactHistory* __restrict list_history = pairs.history.data();
    auto flush = [&](int size) {
      PairBatch& b = batch;
      for (int l = 0; l < size; ++l) {
        const int i = b.i[l], j = b.j[l], k = b.k[l];
        b.r_i.v[l] = rad[i];
        b.m_i.v[l] = mass[i];
        b.m_j.v[l] = mass[j];
        b.v_rel.set(l, v[i] - v[j]);
        b.omega_i.set(l, w[i]);
        b.omega_j.set(l, w[j]);
        b.shear.set(l, list_history[k].shear);
        b.rolling.set(l, list_history[k].rolling);
        b.coef[l] = mat[i] * nmat + mat[j];
      }
      if (size > 0) evaluate_pair_batch<N, D, T, R>(b, size, coeffs, dt, observer_ != nullptr);
      for (int l = 0; l < size; ++l) {
        const int i = b.i[l], j = b.j[l], k = b.k[l];
        if (!list_touch[k]) impact_speed = std::max(impact_speed, b.approach_speed.v[l]);
        list_touch[k] = 1;
        list_history[k].shear = b.shear.at(l);
        list_history[k].rolling = b.rolling.at(l);
        const Vec3 f = b.force.at(l);
        F[i] += f;
        F[j] -= f;
        M[i] += b.torque_i.at(l);
        M[j] += b.torque_j.at(l);
      }
      if (sum_elastic)
        for (int l = 0; l < size; ++l) {
          const int i = b.i[l], j = b.j[l];
          const double rs = rad[i] + rad[j];
          const double overlap = rs - std::sqrt(squared_length(b.d.at(l)));
          elastic += N::energy(coeffs[b.coef[l]], overlap, rad[i] * rad[j] / rs);
        }
      if (observer_)
        for (int l = 0; l < size; ++l) {
          const int i = b.i[l], j = b.j[l];
          ContactInput pin = pair_contact_input<R>(b.d.at(l), rad[i], rad[j], mass[i], mass[j], dt);
          pin.v_rel = b.v_rel.at(l);
          pin.omega_i = w[i];
          pin.omega_j = w[j];
          pin.c = coeffs + b.coef[l];
          ContactOutput pout;
          pout.normal_force = b.normal_force.v[l];
          pout.normal_stiffness = b.normal_stiffness.v[l];
          pout.force = b.force.at(l);
          pout.torque_i = b.torque_i.at(l);
          pout.torque_j = b.torque_j.at(l);
          pout.tangential_force = b.tangential_force.at(l);
#pragma omp critical(beltlab_observer)
          observer_->pair_contact(i, j, pin, pout);
        }
    };
    // The distance test of every entry writes the entry into the next free slot of the batch,
    // and the slot is taken only if the pair touches: no branch on the test, whose outcome is
    // a coin toss in a bed. The displacement and the partner's radius, loaded for the test,
    // stay in the batch for the contact law.
    int size = 0;
    // An entry's history is read and written by the flush of its batch, up to kBatch touching
    // entries later. Only the touching entries' histories are read, which leaves gaps in the
    // stream that the hardware prefetcher does not follow: on a list larger than the cache the
    // line is asked for at the distance test, and is there by the flush. On a list the cache
    // holds the request is an instruction for nothing.
    const bool prefetch_histories =
        pairs.history.size() * sizeof(ContactHistory) > kPrefetchHistoryBytes;
    for (int i = pair_range[t]; i < pair_range[t + 1]; ++i) {
      const Vec3 xi = x[i];
      const double ri = rad[i];
      const int k_end = list_offset[i + 1];
      for (int k = list_offset[i]; k < k_end; ++k) {
        const int j = list_j[k];
        if (prefetch_histories) __builtin_prefetch(list_history + k, 1);
        const double rj = rad[j];
        const double rs = ri + rj;
        const Vec3 d = domain_.displacement(xi, x[j]);
        const bool touching = squared_length(d) < rs * rs;
        // One branch, rarely taken: a contact that has just ended.
        if (!touching & (list_touch[k] != 0)) {
          list_history[k].clear();
          list_touch[k] = 0;
        }
        batch.i[size] = i;
        batch.j[size] = j;
        batch.k[size] = k;
        batch.d.set(size, d);
        batch.r_j.v[size] = rj;
        size += touching;
        if (size == kBatch) {
          flush(size);
          size = 0;
        }
      }
    }
    flush(size);
    // Walls: particle i's wall contacts go to this thread's buffer too, after its pairs.
    std::vector<WallContact> contacts;
    contacts.reserve(16);
    std::vector<unsigned char> now;
    for (int i = wall_range[t]; i < wall_range[t + 1]; ++i) {
      const int k_end = cands.offset[i + 1];
      for (int k = cands.offset[i]; k < k_end;) {
        const int wi = cands.wall[k];
        int g = k;
        while (g < k_end && cands.wall[g] == wi) ++g;
        contacts.clear();
        Wall& wall = *walls_[wi];
        wall.contacts(x[i], rad[i], &cands.feature[k], g - k, contacts);
        // Contacts active now, per candidate of this wall. A particle on a fine mesh can have
        // hundreds of candidate triangles: no fixed cap (a cap of 64 left contacts beyond it
        // marked touching forever and hid their history from the hand-over below).
        const int group = g - k;
        now.assign(group, 0);
        for (auto& c : contacts) {
          const int e = k + c.entry;
          // A contact that moved onto a neighbouring triangle keeps its history; one that
          // takes none is an impact.
          bool impact = !cands.touch[e];
          if (!cands.touch[e])
            for (int q = k; q < k + group; ++q)
              if (cands.touch[q] && q != e) {
                bool active = false;
                for (const auto& c2 : contacts) active = active || (k + c2.entry == q);
                if (!active) {
                  impact = false;
                  cands.history[e] = cands.history[q];
                  cands.history[q].clear();
                  cands.touch[q] = 0;
                  break;
                }
              }
          in.n = c.normal;
          in.overlap = c.overlap;
          in.r_i = rad[i];
          in.r_j = 0;
          in.r_eff = rad[i];
          in.m_eff = mass[i];
          in.v_rel = v[i] - c.wall_velocity;
          in.omega_i = w[i];
          in.omega_j = c.wall_omega;
          in.rolling_inertia = 1.4 * mass[i] * rad[i] * rad[i];
          in.c = coeffs + mat[i] * nmat + wall.material();
          if (impact) impact_speed = std::max(impact_speed, -in.v_rel.dot(in.n));
          evaluate_contact<N, D, T, R>(in, cands.history[e], out);
          if (sum_elastic) elastic += N::energy(*in.c, c.overlap, rad[i]);
          cands.touch[e] = 1;
          now[e - k] = 1;
          F[i] += out.force;
          M[i] += out.torque_i;
          wall.add_reaction(t, c, out.force, out.normal_stiffness);
          if (observer_) {
#pragma omp critical(beltlab_observer)
            observer_->wall_contact(i, wi, in, out);
          }
        }
        for (int q = k; q < k + group; ++q)
          if (!now[q - k] && cands.touch[q]) {
            cands.history[q].clear();
            cands.touch[q] = 0;
          }
        k = g;
      }
    }
    thread_impact[t] = impact_speed;
    thread_elastic[t] = elastic;
    if (nthreads > 1) {
#pragma omp barrier
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) {
        Vec3 f = p_.force[i], m = p_.torque[i];
        for (int q = 0; q < nthreads - 1; ++q) {
          f += thread_force_[q][i];
          m += thread_torque_[q][i];
        }
        p_.force[i] = f;
        p_.torque[i] = m;
      }
    }
  }
  for (auto& wl : walls_) wl->end_step();
  max_impact_speed_ = *std::max_element(thread_impact.begin(), thread_impact.end());
  if (sum_elastic) {
    elastic_sum_ = 0;
    for (double e : thread_elastic) elastic_sum_ += e;
  }
}

// One kernel instantiation per slot combination, chosen once (no per-contact dispatch). Defined
// after compute_forces_impl so that every compiler instantiates the kernels it names.
DemSystem::Kernel DemSystem::select_kernel(const ContactLawSpec& law) {
  auto pick_rolling = [&]<class N, class D, class T>() -> Kernel {
    switch (law.rolling) {
      case RollingModel::None:
        return &DemSystem::compute_forces_impl<N, D, T, NoRolling>;
      case RollingModel::Epsd:
        return &DemSystem::compute_forces_impl<N, D, T, EpsdRolling>;
      case RollingModel::Epsd2:
        return &DemSystem::compute_forces_impl<N, D, T, Epsd2Rolling>;
      case RollingModel::Cdt:
        return &DemSystem::compute_forces_impl<N, D, T, CdtRolling>;
    }
    return nullptr;
  };
  auto pick_tangential = [&]<class N, class D>() -> Kernel {
    if (law.tangential == TangentialModel::History)
      return pick_rolling.template operator()<N, D, HistoryTangential>();
    return pick_rolling.template operator()<N, D, NoTangential>();
  };
  auto pick_damping = [&]<class N>() -> Kernel {
    switch (law.damping) {
      case DampingModel::Restitution:
        return pick_tangential.template operator()<N, RestitutionDamping>();
      case DampingModel::Viscoelastic:
        return pick_tangential.template operator()<N, ViscoelasticDamping>();
      case DampingModel::None:
        return pick_tangential.template operator()<N, NoDamping>();
    }
    return nullptr;
  };
  return law.normal == NormalModel::Hertz ? pick_damping.template operator()<HertzNormal>()
                                          : pick_damping.template operator()<HookeNormal>();
}

void DemSystem::compute_forces() {
  (this->*kernel_)();
}

}  // namespace beltlab::dem
