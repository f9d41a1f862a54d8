#include "dem_checkpoint.hpp"

#include <unistd.h>

#include <cstring>
#include <fstream>

#include "dem_system.hpp"
#include "fullmodel/core/error.hpp"
#include "mesh_wall.hpp"

namespace beltlab::dem {

namespace {

constexpr char kMagic[8] = {'B', 'E', 'L', 'T', 'D', 'E', 'M', '1'};

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  put<uint64_t>(o, v.size());
  if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
}
template <class T>
T get(std::istream& i) {
  T v;
  i.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!i) throw InputError("DEM checkpoint: file is truncated");
  return v;
}
template <class T>
void get_vec(std::istream& i, std::vector<T>& v, uint64_t limit = 1ULL << 34) {
  const uint64_t n = get<uint64_t>(i);
  if (n * sizeof(T) > limit) throw InputError("DEM checkpoint: implausible array size");
  v.resize(n);
  if (n) i.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n);
  if (!i) throw InputError("DEM checkpoint: file is truncated");
}

}  // namespace

void DemCheckpoint::save(const DemSystem& s, std::ostream& o) {
  o.write(kMagic, 8);
  put(o, s.time_);
  put(o, s.steps_);
  put(o, s.rebuilds_);
  put(o, s.max_radius_);
  put<unsigned char>(o, s.forces_valid_ ? 1 : 0);
  const ParticleArrays& p = s.p_;
  put_vec(o, p.position);
  put_vec(o, p.velocity);
  put_vec(o, p.omega);
  put_vec(o, p.force);
  put_vec(o, p.torque);
  put_vec(o, p.radius);
  put_vec(o, p.mass);
  put_vec(o, p.inv_mass);
  put_vec(o, p.inv_inertia);
  put_vec(o, p.material);
  put_vec(o, p.id);
  put(o, p.next_id_);
  put_vec(o, s.pair_offset_);
  put_vec(o, s.pair_j_);
  put_vec(o, s.pair_hist_);
  put_vec(o, s.pair_touch_);
  put_vec(o, s.wall_offset_);
  put_vec(o, s.wall_id_);
  put_vec(o, s.wall_feature_);
  put_vec(o, s.wall_hist_);
  put_vec(o, s.wall_touch_);
  put_vec(o, s.built_position_);
  put<uint64_t>(o, s.walls_.size());
  for (const auto& w : s.walls_) w->save_state(o);
  if (!o) throw OutputError("DEM checkpoint: write failed");
}

void DemCheckpoint::load(DemSystem& s, std::istream& i) {
  char magic[8];
  i.read(magic, 8);
  if (!i || std::memcmp(magic, kMagic, 8) != 0)
    throw InputError("DEM checkpoint: not a beltlab DEM checkpoint (bad magic)");
  s.time_ = get<double>(i);
  s.steps_ = get<long long>(i);
  s.rebuilds_ = get<long long>(i);
  s.max_radius_ = get<double>(i);
  s.forces_valid_ = get<unsigned char>(i) != 0;
  ParticleArrays& p = s.p_;
  get_vec(i, p.position);
  get_vec(i, p.velocity);
  get_vec(i, p.omega);
  get_vec(i, p.force);
  get_vec(i, p.torque);
  get_vec(i, p.radius);
  get_vec(i, p.mass);
  get_vec(i, p.inv_mass);
  get_vec(i, p.inv_inertia);
  get_vec(i, p.material);
  get_vec(i, p.id);
  p.next_id_ = get<int64_t>(i);
  const size_t n = p.position.size();
  for (const size_t m :
       {p.velocity.size(), p.omega.size(), p.force.size(), p.torque.size(), p.radius.size(),
        p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(), p.material.size(), p.id.size()})
    if (m != n) throw InputError("DEM checkpoint: particle arrays differ in length");
  for (int m : p.material)
    if (m < 0 || m >= s.materials_.size())
      throw InputError("DEM checkpoint: particle material out of range for this scene");
  get_vec(i, s.pair_offset_);
  get_vec(i, s.pair_j_);
  get_vec(i, s.pair_hist_);
  get_vec(i, s.pair_touch_);
  get_vec(i, s.wall_offset_);
  get_vec(i, s.wall_id_);
  get_vec(i, s.wall_feature_);
  get_vec(i, s.wall_hist_);
  get_vec(i, s.wall_touch_);
  get_vec(i, s.built_position_);
  auto check_csr = [&](const std::vector<int>& off, size_t entries, const char* what) {
    if (off.empty()) return;
    if (off.size() != n + 1 || off.front() != 0 || static_cast<size_t>(off.back()) != entries)
      throw InputError(std::string("DEM checkpoint: inconsistent ") + what + " list");
    for (size_t k = 0; k < n; ++k)
      if (off[k + 1] < off[k])
        throw InputError(std::string("DEM checkpoint: inconsistent ") + what + " list");
  };
  check_csr(s.pair_offset_, s.pair_j_.size(), "pair");
  check_csr(s.wall_offset_, s.wall_id_.size(), "wall");
  for (int j : s.pair_j_)
    if (j < 0 || static_cast<size_t>(j) >= n) throw InputError("DEM checkpoint: bad pair index");
  if (s.pair_hist_.size() != s.pair_j_.size() || s.pair_touch_.size() != s.pair_j_.size() ||
      s.wall_feature_.size() != s.wall_id_.size() || s.wall_hist_.size() != s.wall_id_.size() ||
      s.wall_touch_.size() != s.wall_id_.size())
    throw InputError("DEM checkpoint: contact histories do not match the lists");
  const uint64_t nw = get<uint64_t>(i);
  if (nw != s.walls_.size())
    throw InputError("DEM checkpoint: it holds " + std::to_string(nw) + " walls, the scene " +
                     std::to_string(s.walls_.size()));
  for (int w : s.wall_id_)
    if (w < 0 || static_cast<uint64_t>(w) >= nw) throw InputError("DEM checkpoint: bad wall index");
  for (auto& w : s.walls_) w->load_state(i);
}

void DemCheckpoint::save_file(const DemSystem& s, const std::filesystem::path& file) {
  const auto tmp = file.parent_path() / ("." + file.filename().string() + ".tmp-" +
                                         std::to_string(static_cast<long>(getpid())));
  {
    std::ofstream o(tmp, std::ios::binary);
    if (!o) throw OutputError("cannot write checkpoint '" + tmp.string() + "'");
    save(s, o);
    o.flush();
    if (!o) throw OutputError("writing checkpoint '" + tmp.string() + "' failed");
  }
  std::filesystem::rename(tmp, file);
}

void DemCheckpoint::load_file(DemSystem& s, const std::filesystem::path& file) {
  std::ifstream i(file, std::ios::binary);
  if (!i) throw InputError("cannot read checkpoint '" + file.string() + "'");
  load(s, i);
}

}  // namespace beltlab::dem
