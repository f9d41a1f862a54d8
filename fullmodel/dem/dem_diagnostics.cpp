// The DEM's diagnostics (LAMMPS's "compute"): energies, neighbour statistics, coordination, and
// the state checks that stop a run gone unstable with a named diagnosis.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "dem_system.hpp"

namespace beltlab::dem {

namespace {
/// Calls touching(j, overlap_m) for every pair list entry of particle i whose spheres overlap,
/// in list order. The distance test of each entry writes it into the next slot of a run and
/// the slot is kept only if the pair touches: no branch on the test, whose outcome is a coin
/// toss in a bed (the force kernel's scan does the same).
template <class Touching>
void for_each_touching_pair(int i, const PairList& pairs, const ParticleArrays& p,
                            const DemDomain& domain, Touching&& touching) {
  constexpr int kRun = 32;
  int run_j[kRun];
  double run_overlap[kRun];
  const Vec3 xi = p.position[i];
  const double ri = p.radius[i];
  for (int k0 = pairs.offset[i]; k0 < pairs.offset[i + 1]; k0 += kRun) {
    const int k1 = std::min(k0 + kRun, pairs.offset[i + 1]);
    int size = 0;
    for (int k = k0; k < k1; ++k) {
      const int j = pairs.j[k];
      const double rs = ri + p.radius[j];
      const double dist = std::sqrt(squared_length(domain.displacement(xi, p.position[j])));
      run_j[size] = j;
      run_overlap[size] = rs - dist;
      size += dist < rs;
    }
    for (int l = 0; l < size; ++l) touching(run_j[l], run_overlap[l]);
  }
}
}  // namespace

template <class N>
double DemSystem::elastic_energy_impl() const {
  const PairList& pairs = neighbours_.pairs();
  const WallCandidates& cands = neighbours_.wall_candidates();
  double e = 0;
  const int n = static_cast<int>(p_.size());
  // A pass over every pair as long as a force evaluation's distance tests: in parallel, or the
  // second thread waits through it at every sample of the time series. (A reduction: the sum's
  // round-off depends on the thread count, not on the schedule.)
#pragma omp parallel for reduction(+ : e) schedule(static) if (n >= opt_.min_parallel_particles)
  for (int i = 0; i < n; ++i) {
    for_each_touching_pair(i, pairs, p_, domain_, [&](int j, double overlap) {
      const double rs = p_.radius[i] + p_.radius[j];
      e += N::energy(materials_.pair(p_.material[i], p_.material[j]), overlap,
                     p_.radius[i] * p_.radius[j] / rs);
    });
    std::vector<WallContact> contacts;
    for (int k = cands.offset[i]; k < cands.offset[i + 1];) {
      int g = k;
      while (g < cands.offset[i + 1] && cands.wall[g] == cands.wall[k]) ++g;
      contacts.clear();
      walls_[cands.wall[k]]->contacts(p_.position[i], p_.radius[i], &cands.feature[k], g - k,
                                      contacts);
      for (const auto& c : contacts)
        e += N::energy(materials_.pair(p_.material[i], walls_[cands.wall[k]]->material()),
                       c.overlap, p_.radius[i]);
      k = g;
    }
  }
  return e;
}

double DemSystem::kinetic_energy() const {
  double e = 0;
  const int n = static_cast<int>(p_.size());
#pragma omp parallel for reduction(+ : e) schedule(static) if (n >= opt_.min_parallel_particles)
  for (int i = 0; i < n; ++i) e += 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm();
  return e;
}

EnergyReport DemSystem::energy() const {
  EnergyReport r = motion_energy();
  r.elastic = elastic_energy();
  return r;
}

double DemSystem::elastic_energy() const {
  if (neighbours_.pairs().offset.size() != p_.size() + 1) return 0;  // no lists: no contacts
  return opt_.law.normal == NormalModel::Hertz ? elastic_energy_impl<HertzNormal>()
                                               : elastic_energy_impl<HookeNormal>();
}

std::optional<double> DemSystem::elastic_energy_of_last_step() const {
  if (elastic_step_ != steps_ || elastic_particles_ != p_.size()) return std::nullopt;
  return elastic_sum_;
}

double DemSystem::elastic_energy_after_step() const {
  const std::optional<double> summed = elastic_energy_of_last_step();
  return summed ? *summed : elastic_energy();
}

double DemSystem::max_speed() const {
  double v2 = 0;
  const int n = static_cast<int>(p_.size());
#pragma omp parallel for reduction(max : v2) schedule(static) if (n >= opt_.min_parallel_particles)
  for (int i = 0; i < n; ++i) v2 = std::max(v2, p_.velocity[i].squaredNorm());
  return std::sqrt(v2);
}

EnergyReport DemSystem::motion_energy() const {
  EnergyReport r;
  r.kinetic = kinetic_energy();
  double rotational = 0, potential = 0;
  const int n = static_cast<int>(p_.size());
#pragma omp parallel for reduction(+ : rotational, potential) schedule(static) \
    if (n >= opt_.min_parallel_particles)
  for (int i = 0; i < n; ++i) {
    rotational += 0.5 * p_.inertia(i) * p_.omega[i].squaredNorm();
    potential -= p_.mass[i] * opt_.gravity.dot(p_.position[i]);
  }
  r.rotational = rotational;
  r.potential = potential;
  return r;
}

NeighbourStats DemSystem::neighbour_stats() const {
  const PairList& pairs = neighbours_.pairs();
  const WallCandidates& cands = neighbours_.wall_candidates();
  NeighbourStats s;
  s.rebuilds = neighbours_.rebuilds();
  s.wall_rebuilds = neighbours_.wall_rebuilds();
  s.pairs = static_cast<long long>(pairs.j.size());
  for (auto t : pairs.touch) s.contacts += t;
  s.wall_entries = static_cast<long long>(cands.wall.size());
  return s;
}

double DemSystem::coordination_number() const {
  if (p_.size() == 0) return 0;
  long long c = 0;
  for (auto t : neighbours_.pairs().touch) c += 2 * t;
  for (auto t : neighbours_.wall_candidates().touch) c += t;
  return static_cast<double>(c) / p_.size();
}

long long DemSystem::particles_outside_domain() const {
  long long c = 0;
  for (const auto& x : p_.position) c += domain_.outside(x) ? 1 : 0;
  return c;
}

double DemSystem::max_overlap_ratio() const {
  const PairList& pairs = neighbours_.pairs();
  double m = 0;
  const int n = static_cast<int>(p_.size());
  if (pairs.offset.size() != p_.size() + 1) return 0;
  for (int i = 0; i < n; ++i)
    for_each_touching_pair(i, pairs, p_, domain_, [&](int j, double overlap) {
      const double rs = p_.radius[i] + p_.radius[j];
      m = std::max(m, overlap / (p_.radius[i] * p_.radius[j] / rs));
    });
  return m;
}

void DemSystem::check_state() const {
  for (size_t i = 0; i < p_.size(); ++i) {
    if (!p_.position[i].allFinite() || !p_.velocity[i].allFinite() || !p_.omega[i].allFinite()) {
      std::ostringstream os;
      os << "non-finite state at step " << steps_ << " (t = " << time_ << " s): particle id "
         << p_.id[i] << " (radius " << p_.radius[i] << " m). The time step dt = " << opt_.dt
         << " s is likely too large for the contact stiffness; see the time-step report "
            "(fraction of the Rayleigh time) and reduce dem.dt.";
      throw InstabilityError(os.str());
    }
  }
  const double ratio = max_overlap_ratio();
  if (ratio > opt_.max_overlap_ratio) {
    std::ostringstream os;
    os << "overlap blow-up at step " << steps_ << " (t = " << time_ << " s): an overlap reached "
       << ratio << " of R* (limit dem.max_overlap_ratio = " << opt_.max_overlap_ratio
       << "). The particles are too soft for the load, or dt = " << opt_.dt << " s is too large.";
    throw InstabilityError(os.str());
  }
  if (opt_.max_lost_fraction < 1.0 && p_.size() > 0) {
    const long long lost = particles_outside_domain();
    if (static_cast<double>(lost) > opt_.max_lost_fraction * static_cast<double>(p_.size())) {
      std::ostringstream os;
      os << "lost particles at step " << steps_ << " (t = " << time_ << " s): " << lost << " of "
         << p_.size()
         << " particles left the domain (limit dem.max_lost_fraction = " << opt_.max_lost_fraction
         << "). Nothing holds them (a missing wall or floor), or they passed through a wall "
            "(dt too large for the stiffness).";
      throw InstabilityError(os.str());
    }
  }
}

size_t DemSystem::memory_bytes() const {
  size_t b = 0;
  b += p_.size() * (5 * sizeof(Vec3) + 4 * sizeof(double) + sizeof(int) + sizeof(int64_t));
  b += neighbours_.memory_bytes();
  for (const auto& v : thread_force_) b += v.capacity() * sizeof(Vec3);
  for (const auto& v : thread_torque_) b += v.capacity() * sizeof(Vec3);
  return b;
}

}  // namespace beltlab::dem
