#include "pipe_bed.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/dem/wall.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

double volume_fraction(const std::string& load_case) {
  if (load_case == "VF40") return 0.4;
  if (load_case == "VF80") return 0.8;
  throw std::logic_error("volume_fraction: no bulk in case " + load_case);
}

PipeBulkZone pipe_bulk_zone(const io::SceneConfig::View& root, const PipeRig& rig,
                            const std::string& load_case, io::RunRecord& rec) {
  const auto bk = root.sub("bulk");
  const Vec3 g = root.sub("loads").vec3("gravity");
  PipeBulkZone z;
  const double vf = z.volume_fraction = volume_fraction(load_case);
  const double t = rig.model->material().thickness_m;
  const double R_in = z.inner_radius_m = 0.5 * rig.panel.pipe_diameter_m - t;
  const double lp = z.pitch_m = rig.panel_spacing_m;
  z.x_start_m = rig.panel_x(rig.measured) - 0.5 * lp;
  z.x_end_m = z.x_start_m + lp;
  const double area = z.area_m2 = vf * M_PI * R_in * R_in;
  const double phi = z.solid_fraction = bk.real("solid_fraction");
  const double rho_bulk = z.bulk_density_kg_m3 = bk.real("bulk_density");
  z.particle_density_kg_m3 = rho_bulk / phi;
  rec.set("volume_fraction", vf, "-");
  rec.set("bulk_cross_section_m2", area, "m2");
  rec.set("bulk_load_N_per_m", rho_bulk * area * g.norm(), "N/m");
  rec.set("particle_density_kg_m3", z.particle_density_kg_m3, "kg/m3");
  rec.set("bulk_zone_x_m", z.x_start_m, "m");
  rec.set("bulk_zone_length_m", lp, "m");
  return z;
}

PipeBed build_pipe_bed(const io::SceneConfig::View& root, const PipeRig& rig,
                       const PipeBulkZone& zone) {
  const auto bk = root.sub("bulk");
  const fem::BeltModel& model = *rig.model;
  const double R_in = zone.inner_radius_m;
  PipeBed bed;
  dem::MaterialTable mt = read_materials(root);
  const int pm = bed.particle_material = material_id(mt, bk, "material");
  const int bm = material_id(mt, bk, "belt_material");
  // The mirror planes: frictionless (no tangential or rolling resistance), restitution of the
  // bulk's own pair.
  dem::Material mirror_material = mt.material(pm);
  mirror_material.name = "pipe_mirror_plane";
  const int mirror = mt.add_material(mirror_material);
  if (!mt.has_pair(pm, pm))
    throw InputError("pairs[]: no pair for bulk.material '" + bk.string("material") +
                     "' with itself; add one");
  dem::PairProperties mirror_pair = mt.properties(pm, pm);
  mirror_pair.friction = 0;
  mirror_pair.rolling_friction = 0;
  mt.set_pair(pm, mirror, mirror_pair);
  bed.sizes = std::make_unique<dem::SizeDistribution>(read_size_distribution(bk));
  const dem::SizeDistribution& psd = *bed.sizes;
  const double dmax = psd.max_diameter();
  if (dmax > 0.5 * R_in)
    throw InputError("bulk.diameters: the largest particle (" + std::to_string(dmax) +
                     " m) is more than half the pipe's inner radius (" + std::to_string(R_in) +
                     " m); allowed at most (pipe.diameter / 2 - belt.thickness) / 2");

  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * model.material().thickness_m;
  bed.belt = belt_wall_at_rest(model.mesh(), rig.x, to);

  dem::DemOptions opt = read_dem_options(root);
  opt.gravity = root.sub("loads").vec3("gravity");
  opt.periodic = {false, false, false};
  const double reach = 0.5 * rig.panel.pipe_diameter_m + 0.1;
  opt.domain_min = Vec3(-0.05, -reach, -reach);
  opt.domain_max = Vec3(model.mesh().length() + 0.05, reach, reach);
  opt.skin = skin_from(root, psd.min_diameter());
  bed.bulk = std::make_unique<dem::DemSystem>(opt, mt);
  dem::DemSystem& bulk = *bed.bulk;
  bed.belt_wall = add_belt_wall(bulk, bed.belt, bm);
  for (const auto& [x0, n] : {std::pair<double, Vec3>{zone.x_start_m, Vec3::UnitX()},
                              std::pair<double, Vec3>{zone.x_end_m, -Vec3::UnitX()}}) {
    auto plane = std::make_unique<dem::PlaneWall>(Vec3(x0, 0, 0), n);
    plane->set_material(mirror);
    plane->set_name("mirror_plane");
    bulk.add_wall(std::move(plane));
  }
  return bed;
}

PipeFilling::PipeFilling(PipeBed& bed, const PipeBulkZone& zone, std::mt19937_64& rng)
    : bed_(bed),
      zone_(zone),
      rng_(rng),
      solid_target_m3_(zone.solid_fraction * zone.area_m2 * zone.pitch_m),
      clearance_m_(0.25 * bed.sizes->max_diameter()) {}

double PipeFilling::rms_speed_m_s() const {
  const dem::DemSystem& bulk = *bed_.bulk;
  const double m = bulk.particles().total_mass();
  return m > 0 ? std::sqrt(2 * bulk.kinetic_energy() / m) : 0.0;
}

double PipeFilling::solid_volume_m3() const {
  double solid = 0;
  const auto& p = bed_.bulk->particles();
  for (size_t i = 0; i < p.size(); ++i) solid += 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
  return solid;
}

bool PipeFilling::insert() {
  dem::DemSystem& bulk = *bed_.bulk;
  const dem::SizeDistribution& psd = *bed_.sizes;
  const double dmax = psd.max_diameter();
  const double R_in = zone_.inner_radius_m, phi = zone_.solid_fraction, lp = zone_.pitch_m;
  const double xa = zone_.x_start_m, xb = zone_.x_end_m, clearance = clearance_m_;
  const double solid = solid_volume_m3();
  const double missing = solid_target_m3_ - solid;
  if (missing < 0.5 * psd.mean_volume_m3()) return false;
  const auto& p = bulk.particles();
  // The settled bed's level: the height below which the pipe's section holds the bed's
  // volume at the solid fraction (bisection on the circular segment's area). The new
  // particles go above it, less half a particle (they avoid the ones already there); not
  // above the highest particle, which a single stray particle would lift.
  const auto area_above = [&](double z) {
    return R_in * R_in * std::acos(z / R_in) - z * std::sqrt(R_in * R_in - z * z);
  };
  const double bed_area = solid / (phi * lp);
  double lo = -R_in, hi = R_in;
  for (int b = 0; b < 60; ++b) {
    const double mid_z = 0.5 * (lo + hi);
    (M_PI * R_in * R_in - area_above(mid_z) < bed_area ? lo : hi) = mid_z;
  }
  dem::InsertionRegion region;
  const double z_lo = std::clamp(lo - 0.5 * dmax, -R_in, R_in - dmax);
  region.lo = Vec3(xa + 0.5 * dmax, -R_in, z_lo);
  region.hi = Vec3(xb - 0.5 * dmax, R_in, R_in);
  // Candidates are packed in the box over the free part and kept inside the pipe, so ask for
  // the missing volume times box over usable cross section (the circular segment above z_lo
  // of the radius that a mean particle's centre can reach), and stop at the target.
  const double Rc = R_in - 0.5 * (dmax + psd.min_diameter()) * 0.5 - clearance;
  const double zc = std::clamp(z_lo, -Rc, Rc);
  const double segment = Rc * Rc * std::acos(zc / Rc) - zc * std::sqrt(Rc * Rc - zc * zc);
  const double box = 2 * R_in * (R_in - z_lo);
  const double ask = missing * (segment > 0 ? std::min(box / segment, 10.0) : 10.0);
  const auto packed =
      dem::pack_spheres(region, psd.diameters_for_volume(ask), rng_, 200, p.position, p.radius);
  // Added in random order (the packing places the largest first), so that stopping at the
  // target keeps the mass fractions.
  std::vector<size_t> order(packed.positions.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::shuffle(order.begin(), order.end(), rng_);
  double added = 0;
  for (size_t i : order) {
    const Vec3& q = packed.positions[i];
    const double r = packed.radii[i];
    if (std::hypot(q.y(), q.z()) > R_in - r - clearance) continue;
    if (added >= missing) break;
    bulk.particles().add(q, Vec3::Zero(), Vec3::Zero(), r, zone_.particle_density_kg_m3,
                         bed_.particle_material);
    added += 4.0 / 3.0 * M_PI * r * r * r;
  }
  failed_ = packed.failed;
  return true;
}

void PipeFilling::add_settling(std::vector<Phase>& bed_phases, int rounds, double t_settle,
                               double t_fall, double rest_speed, double gravity_m_s2,
                               io::RunRecord& rec) {
  const size_t first = bed_phases.size();
  const dem::DemSystem& bulk = *bed_.bulk;
  for (int round = 0; round < rounds; ++round) {
    Phase ph("settling " + std::to_string(round + 1) + "/" + std::to_string(rounds),
             t_settle / rounds, [this, &bulk, t_fall, rest_speed] {
               return bulk.time() - round_start_s_ > t_fall && rms_speed_m_s() < rest_speed;
             });
    ph.start = [this, &bed_phases, &bulk, first, round](bool resumed) {
      if (resumed) return;  // inserted before the restart file (whose RNG state is restored)
      if (round > 0 && (filled_ || !insert())) {
        filled_ = true;
        bed_phases[first + round].duration_s = 0;
        return;
      }
      round_start_s_ = bulk.time();
    };
    bed_phases.push_back(std::move(ph));
  }
  bed_phases.back().end = [this, &rec, &bulk, rest_speed, gravity_m_s2](double) {
    if (rms_speed_m_s() >= rest_speed)
      rec.warn("the bed is not at rest after run.settle_time (rms speed " +
               std::to_string(rms_speed_m_s()) + " m/s, run.rest_speed " +
               std::to_string(rest_speed) +
               " m/s): the roll forces include its motion; raise run.settle_time");
    rec.set("bed_rms_speed_m_s", rms_speed_m_s(), "m/s");
    const double placed = solid_volume_m3() / solid_target_m3_;
    rec.set("fill_achieved", placed * zone_.volume_fraction, "-");
    if (placed < 0.98)
      rec.warn("the bulk reaches " + std::to_string(100 * placed) + " % of the case's volume (" +
               std::to_string(failed_) +
               " particles of the last round not placed): raise run.insertion_rounds or "
               "run.settle_time");
    rec.set("particles_inserted", static_cast<long long>(bulk.particles().size()));
    rec.set("bulk_weight_N", bulk.particles().total_mass() * gravity_m_s2, "N");
  };
}

void PipeFilling::bind(Checkpointer& checkpoints) {
  checkpoints.bind("insertion_failed", failed_);
  checkpoints.bind("round_start_s", round_start_s_);
  checkpoints.bind("bed_filled", filled_);
}

}  // namespace beltlab::fullmodel
