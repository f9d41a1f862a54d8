// The DEM force kernel (LAMMPS's "pair"): the contact forces of every pair list entry and wall
// candidate (neighbour_list.hpp) under the contact law's four slots (contact_models.hpp), one
// instantiation per combination of slots.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dem_system.hpp"

namespace beltlab::dem {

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
    ContactInput in;
    in.dt = dt;
    ContactOutput out;
    for (int i = pair_range[t]; i < pair_range[t + 1]; ++i) {
      const Vec3 xi = x[i];
      const double ri = rad[i];
      const int mi = mat[i];
      for (int k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
        const int j = pairs.j[k];
        const Vec3 d = domain_.displacement(xi, x[j]);
        const double rs = ri + rad[j];
        const double r2 = d.squaredNorm();
        if (r2 >= rs * rs) {
          if (pairs.touch[k]) {
            pairs.history[k].clear();
            pairs.touch[k] = 0;
          }
          continue;
        }
        const double dist = std::sqrt(r2);
        in.n = d * (1.0 / dist);
        in.overlap = rs - dist;
        in.r_i = ri;
        in.r_j = rad[j];
        in.r_eff = ri * rad[j] / rs;
        in.m_eff = mass[i] * mass[j] / (mass[i] + mass[j]);
        in.v_rel = v[i] - v[j];
        in.omega_i = w[i];
        in.omega_j = w[j];
        if constexpr (std::is_same_v<R, EpsdRolling> || std::is_same_v<R, CdtRolling>) {
          const double a = 1.4 * mass[i] * ri * ri, b = 1.4 * mass[j] * rad[j] * rad[j];
          in.rolling_inertia = a * b / (a + b);  // I + m r^2 = 7/5 m r^2 for a solid sphere
        }
        in.c = coeffs + mi * nmat + mat[j];
        if (!pairs.touch[k]) impact_speed = std::max(impact_speed, -in.v_rel.dot(in.n));
        evaluate_contact<N, D, T, R>(in, pairs.history[k], out);
        pairs.touch[k] = 1;
        F[i] += out.force;
        F[j] -= out.force;
        M[i] += out.torque_i;
        M[j] += out.torque_j;
        if (observer_) {
#pragma omp critical(beltlab_observer)
          observer_->pair_contact(i, j, in, out);
        }
      }
    }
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
