#include "trough_bed.hpp"

#include "dem_scene_support.hpp"

namespace beltlab::fullmodel {

TroughBed build_trough_bed(const io::SceneConfig::View& root, const TroughRig& rig,
                           const TroughBulk& tb, const dem::MaterialTable& mt, RunContext& ctx,
                           io::RunRecord& rec) {
  const fem::BeltModel& model = *rig.model;
  const Vec3 g = root.sub("loads").vec3("gravity");
  const double B = rig.width_m;
  const dem::SizeDistribution psd = tb.size_distribution();
  const double dmax = psd.max_diameter();
  TroughBed bed;
  bed.period_m = model.mesh().period(rig.x);
  const double period = bed.period_m;

  // Where the belt is: the lowest and highest points of its top surface.
  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * model.material().thickness_m;
  to.period_x_m = period;
  to.image_margin_m = 2 * dmax;
  bed.belt = belt_wall_at_rest(model.mesh(), rig.x, to);
  const double zmin = bed.belt.z_min_m;

  // Insertion (step e, trough_bulk.hpp): random sequential addition in a box over the loaded
  // width; particles below the side belts are dropped.
  const double z0 = zmin + 0.5 * dmax, height = trough_insertion_height(tb);
  dem::DemOptions opt = read_dem_options(root);
  opt.gravity = g;
  opt.periodic = {true, false, false};
  opt.domain_min = Vec3(0.0, -0.5 * B - 0.2, zmin - 0.3);
  opt.domain_max = Vec3(period, 0.5 * B + 0.2, z0 + height + 0.2);
  opt.skin = skin_from(root, psd.min_diameter());
  bed.bulk = std::make_unique<dem::DemSystem>(opt, mt);
  dem::DemSystem& bulk = *bed.bulk;
  bed.belt_wall = add_belt_wall(bulk, bed.belt, tb.belt_material);
  insert_trough_bulk(bulk, tb, period, 0.5 * dmax, period - 0.5 * dmax, zmin, ctx.rng(), rec);
  const double bulk_mass = bulk.particles().total_mass();
  rec.set("bulk_weight_N", bulk_mass * g.norm(), "N");
  choose_time_step(root, bulk, rec);
  return bed;
}

BedOnBelt bed_on_belt(const dem::ParticleArrays& particles, double z_fallen) {
  BedOnBelt b;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (particles.position[i].z() >= z_fallen)
      b.mass_kg += particles.mass[i];
    else
      ++b.fallen;
  }
  return b;
}

}  // namespace beltlab::fullmodel
