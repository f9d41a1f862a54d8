#include "dem_checkpoint.hpp"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem_system.hpp"
#include "fullmodel/io/binary_io.hpp"
#include "mesh_wall.hpp"

// A contact history is two Vec3 with no padding: copied as its bytes, as a Vec3 is.
static_assert(sizeof(beltlab::dem::ContactHistory) == 2 * sizeof(beltlab::Vec3));
template <>
struct beltlab::io::binary_detail::Raw<beltlab::dem::ContactHistory> : std::true_type {};

namespace beltlab::dem {

namespace {
// Format 2 adds the wall lists' own build positions and rebuild count.
constexpr char kMagic[8] = {'B', 'E', 'L', 'T', 'D', 'E', 'M', '2'};
constexpr char kMagicFormat1[8] = {'B', 'E', 'L', 'T', 'D', 'E', 'M', '1'};
}  // namespace

void DemCheckpoint::save(const DemSystem& s, std::ostream& o) {
  const NeighbourList& nl = s.neighbours_;
  o.write(kMagic, 8);
  io::BinaryWriter put(o);
  put(s.time_);
  put(s.steps_);
  put(nl.rebuilds_);
  put(nl.wall_rebuilds_);
  put(nl.max_radius_);
  put(static_cast<unsigned char>(s.forces_valid_ ? 1 : 0));
  const ParticleArrays& p = s.p_;
  put(p.position);
  put(p.velocity);
  put(p.omega);
  put(p.force);
  put(p.torque);
  put(p.radius);
  put(p.mass);
  put(p.inv_mass);
  put(p.inv_inertia);
  put(p.material);
  put(p.id);
  put(p.next_id_);
  put(nl.pairs_.offset);
  put(nl.pairs_.j);
  put(nl.pairs_.history);
  put(nl.pairs_.touch);
  put(nl.wall_candidates_.offset);
  put(nl.wall_candidates_.wall);
  put(nl.wall_candidates_.feature);
  put(nl.wall_candidates_.history);
  put(nl.wall_candidates_.touch);
  put(nl.built_position_);
  put(nl.wall_built_position_);
  put(static_cast<uint64_t>(s.walls_.size()));
  for (const auto& w : s.walls_) w->save_state(o);
  if (!o) throw OutputError("DEM checkpoint: write failed");
}

void DemCheckpoint::load(DemSystem& s, std::istream& i) {
  char magic[8];
  i.read(magic, 8);
  if (i && std::memcmp(magic, kMagicFormat1, 8) == 0)
    throw InputError(
        "DEM checkpoint: written in format 1 by an older beltlab; this build reads format 2 "
        "(rerun from the start)");
  if (!i || std::memcmp(magic, kMagic, 8) != 0)
    throw InputError("DEM checkpoint: not a beltlab DEM checkpoint (bad magic)");
  io::BinaryReader get(i, "DEM checkpoint");
  NeighbourList& nl = s.neighbours_;
  PairList& pairs = nl.pairs_;
  WallCandidates& cands = nl.wall_candidates_;
  s.time_ = get.get<double>();
  s.steps_ = get.get<long long>();
  nl.rebuilds_ = get.get<long long>();
  nl.wall_rebuilds_ = get.get<long long>();
  nl.max_radius_ = get.get<double>();
  s.forces_valid_ = get.get<unsigned char>() != 0;
  nl.ranges_threads_ = 0;  // the force loops' ranges follow from the lists read below
  ParticleArrays& p = s.p_;
  get(p.position);
  get(p.velocity);
  get(p.omega);
  get(p.force);
  get(p.torque);
  get(p.radius);
  get(p.mass);
  get(p.inv_mass);
  get(p.inv_inertia);
  get(p.material);
  get(p.id);
  p.next_id_ = get.get<int64_t>();
  const size_t n = p.position.size();
  for (const size_t m :
       {p.velocity.size(), p.omega.size(), p.force.size(), p.torque.size(), p.radius.size(),
        p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(), p.material.size(), p.id.size()})
    if (m != n) throw InputError("DEM checkpoint: particle arrays differ in length");
  for (int m : p.material)
    if (m < 0 || m >= s.materials_.size())
      throw InputError("DEM checkpoint: particle material out of range for this scene");
  get(pairs.offset);
  get(pairs.j);
  get(pairs.history);
  get(pairs.touch);
  get(cands.offset);
  get(cands.wall);
  get(cands.feature);
  get(cands.history);
  get(cands.touch);
  get(nl.built_position_);
  get(nl.wall_built_position_);
  for (const auto* built : {&nl.built_position_, &nl.wall_built_position_})
    if (!built->empty() && built->size() != n)
      throw InputError("DEM checkpoint: build positions do not match the particles");
  auto check_csr = [&](const std::vector<int>& off, size_t entries, const char* what) {
    if (off.empty()) return;
    if (off.size() != n + 1 || off.front() != 0 || static_cast<size_t>(off.back()) != entries)
      throw InputError(std::string("DEM checkpoint: inconsistent ") + what + " list");
    for (size_t k = 0; k < n; ++k)
      if (off[k + 1] < off[k])
        throw InputError(std::string("DEM checkpoint: inconsistent ") + what + " list");
  };
  check_csr(pairs.offset, pairs.j.size(), "pair");
  check_csr(cands.offset, cands.wall.size(), "wall");
  for (int j : pairs.j)
    if (j < 0 || static_cast<size_t>(j) >= n) throw InputError("DEM checkpoint: bad pair index");
  if (pairs.history.size() != pairs.j.size() || pairs.touch.size() != pairs.j.size() ||
      cands.feature.size() != cands.wall.size() || cands.history.size() != cands.wall.size() ||
      cands.touch.size() != cands.wall.size())
    throw InputError("DEM checkpoint: contact histories do not match the lists");
  const uint64_t nw = get.get<uint64_t>();
  if (nw != s.walls_.size())
    throw InputError("DEM checkpoint: it holds " + std::to_string(nw) + " walls, the scene " +
                     std::to_string(s.walls_.size()));
  for (int w : cands.wall)
    if (w < 0 || static_cast<uint64_t>(w) >= nw) throw InputError("DEM checkpoint: bad wall index");
  for (auto& w : s.walls_) w->load_state(i);
}

void DemCheckpoint::save_file(const DemSystem& s, const std::filesystem::path& file) {
  std::ostringstream o;
  save(s, o);
  write_file_atomically(file, o.str());
}

void DemCheckpoint::load_file(DemSystem& s, const std::filesystem::path& file) {
  std::ifstream i(file, std::ios::binary);
  if (!i) throw InputError("cannot read checkpoint '" + file.string() + "'");
  load(s, i);
}

}  // namespace beltlab::dem
