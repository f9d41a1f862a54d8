#include "builtin_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "batch_means.hpp"
#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/dem/insertion.hpp"
#include "rigid_particle_layer.hpp"
#include "shear_plate.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Wall friction test (after Jenike): a layer of bulk, periodic in x and y, on a plate of "
    "belt material under a lid (the layer's own top grains, held rigid) that a servo holds at "
    "a normal stress; the plate's surface slides in x at constant speed; the effective wall "
    "friction angle is atan(shear / normal force on the plate) averaged over the steady window "
    "(batch-means standard error).";

void declare_results(io::ResultSchema& r) {
  r.add_with_error("wall_friction_angle_deg", "deg",
                   "effective wall friction angle atan(F_shear / F_normal) over the window");
  r.add("wall_friction_coefficient", "-", "F_shear / F_normal over the window");
  r.add("normal_stress_Pa", "Pa", "normal stress on the plate");
  r.add("shear_force_N", "N", "shear force on the plate, window mean");
  r.add("normal_force_N", "N", "normal force on the plate, window mean");
  r.add("bulk_velocity_ratio", "-", "bulk speed over the plate's: 0 at rest, 1 carried along");
}

void declare_keys(io::SceneSchema& s) {
  declare_dem_keys(s);
  const double inf = INFINITY;
  s.describe_section("wall_friction", "the wall friction (plate shear) test");
  declare_periodic_cell_keys(s, "wall_friction", 0.032, 400, 10, "number of particles");
  s.add(io::string_key("wall_friction.plate_material", std::nullopt, {},
                       "material of the plate (the belt cover)"));
  s.add(io::real_key("wall_friction.lid_thickness", "-", 1.5, 0.0, 100.0,
                     "particles within this many largest diameters of the settled top form the "
                     "rigid lid",
                     false));
  s.add(io::real_key("wall_friction.normal_stress", "Pa", 500.0, 0.0, 1e9,
                     "normal stress the lid applies", false));
  s.add(io::real_key("wall_friction.servo_rate", "1/s", 5.0, 0.0, 1e4,
                     "lid servo: speed = servo_rate x smallest diameter x relative force error",
                     false));
  s.add(io::real_key("wall_friction.settle_time", "s", 0.5, 0.0, inf,
                     "longest settling of the poured layer before the lid is placed (ends "
                     "early when no particle moves faster than wall_friction.rest_speed)"));
  s.add(io::real_key("wall_friction.settle_min_time", "s", 0.05, 0.0, inf,
                     "the settling's rest test starts after this time (the poured grains start "
                     "at rest)"));
  s.add(io::real_list_key("wall_friction.fill_solid_fractions", "-",
                          std::vector<double>{0.3, 0.2, 0.15, 0.1}, 0.0, 0.38,
                          "solid fractions of the pour's insertion box, tried in turn until "
                          "random sequential addition places every grain (a looser pour falls "
                          "further and hits harder)"));
  s.add(io::real_key("wall_friction.rest_speed", "m/s", 0.02, 0.0, inf,
                     "the poured layer is at rest when no particle moves faster", false));
  s.add(io::real_key("wall_friction.load_time", "s", 0.1, 0.0, inf,
                     "longest loading by the lid before shearing (ends early once the lid's force "
                     "is within wall_friction.load_tolerance of its target and no grain moves "
                     "faster than rest_speed)"));
  s.add(io::real_key("wall_friction.load_tolerance", "-", 0.02, 0.0, 1.0,
                     "relative error of the lid's force that ends the loading", false));
  s.add(io::real_key("wall_friction.load_min_time", "s", 0.02, 0.0, inf,
                     "the loading's test starts after this time"));
  s.add(io::real_key("wall_friction.shear_speed", "m/s", 0.05, 0.0, 100.0,
                     "sliding speed of the plate surface (x)", false));
  s.add(
      io::real_key("wall_friction.shear_time", "s", 0.5, 0.0, inf, "duration of shearing", false));
  s.add(io::real_key("wall_friction.measure_fraction", "-", 0.6, 0.0, 1.0,
                     "the last fraction of the shear phase that is averaged", false));
  s.add(io::int_key("wall_friction.batches", 8, 2, 1000,
                    "batches for the batch-means standard error"));
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto root = config.root();
  const auto wf = root.sub("wall_friction");
  const double L = wf.real("cell_size");
  const dem::SizeDistribution psd = read_size_distribution(wf);
  if (L < 4 * psd.max_diameter())
    throw InputError(wf.path_of("cell_size") + ": must be at least 4 x the largest diameter (" +
                     std::to_string(4 * psd.max_diameter()) + " m)");

  const auto diam = psd.diameters_for_count(wf.integer("particles"));
  double solid = 0;
  for (double d : diam) solid += M_PI / 6 * d * d * d;
  // Poured from the densest insertion that random sequential addition fills (a looser pour
  // falls further and hits harder; a narrow cell takes less); settles to about 0.6. The
  // insertion box keeps half a diameter from the periodic faces (the packer does not see
  // periodic images).
  const std::vector<double> fill_fractions = wf.real_list("fill_solid_fractions");
  if (fill_fractions.empty())
    throw InputError(wf.path_of("fill_solid_fractions") + ": give at least one solid fraction");
  for (double f : fill_fractions)
    if (!(f > 0))
      throw InputError(wf.path_of("fill_solid_fractions") + ": " + std::to_string(f) +
                       "; each must lie in (0, 0.38]");
  const double inner = L - psd.max_diameter();
  auto fill_height = [&](double fraction) {
    return std::max(2 * psd.max_diameter(), solid / (fraction * inner * inner));
  };
  const double loosest = *std::min_element(fill_fractions.begin(), fill_fractions.end());
  const double fill_h_max = fill_height(loosest);
  dem::DemOptions opt = read_dem_options(root);
  opt.domain_min = Vec3(-0.5 * L, -0.5 * L, -0.01);
  opt.domain_max = Vec3(0.5 * L, 0.5 * L, fill_h_max + 2 * psd.max_diameter() + 0.01);
  opt.periodic = {true, true, false};
  opt.reorder_every = 0;  // the lid's particles are tracked by index
  opt.skin = skin_from(root, psd.min_diameter());
  dem::MaterialTable mt = read_materials(root);
  auto material = [&](const char* key) {
    const int id = mt.id_of(wf.string(key));
    if (id < 0) throw InputError(wf.path_of(key) + ": unknown material '" + wf.string(key) + "'");
    return id;
  };
  const int pm = material("material"), plm = material("plate_material");
  dem::DemSystem sys(opt, mt);
  auto plate_p = std::make_unique<ShearPlate>(0.0, true);
  plate_p->set_material(plm);
  plate_p->set_name("plate");
  const int plate_id = sys.add_wall(std::move(plate_p));
  auto& plate = static_cast<ShearPlate&>(sys.wall(plate_id));

  dem::InsertionRegion region;
  region.lo = Vec3(-0.5 * inner, -0.5 * inner, 0.0);
  dem::PackResult packed;
  for (double fraction : fill_fractions) {
    region.hi = Vec3(0.5 * inner, 0.5 * inner, fill_height(fraction));
    packed = dem::pack_spheres(region, diam, ctx.rng(), 500);
    if (packed.failed == 0) {
      rec.set("fill_solid_fraction", fraction, "-");
      break;
    }
  }
  if (packed.failed > 0)
    throw InputError(wf.path_of("fill_solid_fractions") + ": only " +
                     std::to_string(packed.positions.size()) + " of " +
                     std::to_string(packed.requested) +
                     " particles could be inserted at the loosest; add a looser one");
  const double density = mt.material(pm).density_kg_m3;
  for (size_t i = 0; i < packed.positions.size(); ++i)
    sys.particles().add(packed.positions[i], Vec3::Zero(), Vec3::Zero(), packed.radii[i], density,
                        pm);
  choose_time_step(root, sys, rec);
  const double dt = sys.options().dt;

  const double settle = wf.real("settle_time"), load = wf.real("load_time"),
               shear = wf.real("shear_time");
  DemDriver driver(sys, ctx, rec, root, settle + load + shear);
  const double rest = wf.real("rest_speed");
  auto& p = sys.particles();
  const double area = L * L;
  const double target = wf.real("normal_stress") * area;
  const double servo_speed = wf.real("servo_rate") * psd.min_diameter();

  // State carried from step to step, bound so that a restart file holds it: the lid (which
  // particles, where they were when chosen, its servo) and the samples of the measuring window.
  RigidParticleLayer lid;
  double lid_bottom = 0, lid_z = 0, lid_v = 0, lid_force = 0, t_measure = 0, bulk_vx = 0;
  std::vector<double> fx, fz, lid_fz;
  long long bulk_n = 0, k_step = 0;
  auto& cp = ctx.checkpoints();
  cp.bind("lid", lid.members);
  cp.bind("lid_x0", lid.reference);
  cp.bind("is_lid", lid.is_member);
  cp.bind("lid_bottom", lid_bottom);
  cp.bind("lid_z", lid_z);
  cp.bind("lid_v", lid_v);
  cp.bind("lid_force", lid_force);
  cp.bind("t_measure", t_measure);
  cp.bind("bulk_vx", bulk_vx);
  cp.bind("plate_shear_force", fx);
  cp.bind("plate_normal_force", fz);
  cp.bind("lid_normal_force", lid_fz);
  cp.bind("bulk_samples", bulk_n);
  cp.bind("shear_step", k_step);
  auto& series = rec.add_series(
      "shear",
      {"time", "plate_shear_force", "plate_normal_force", "lid_normal_force", "lid_offset"},
      {"s", "N", "N", "N", "m"});

  Phase settling{"settle", settle,
                 [&] { return sys.time() > wf.real("settle_min_time") && sys.max_speed() < rest; }};
  settling.end = [&](double elapsed) { rec.set("settle_time_s", elapsed, "s"); };

  // The lid: the particles of the settled layer's top (lid_thickness), from now on one rigid
  // body driven in z by the servo and held in x and y. A lid of the bulk's own grains is as
  // rough as the bulk (the upper half of a Jenike cell); a flat lid would let the layer roll
  // along it, and the test would measure the lid instead of the plate.
  auto choose_lid = [&] {
    double top = 0;
    for (size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
    lid_bottom = top - wf.real("lid_thickness") * psd.max_diameter();
    lid.capture(p, [&](size_t i) { return p.position[i].z() > lid_bottom; });
    if (lid.members.size() * 2 > p.size())
      throw InputError(wf.path_of("particles") + ": too few particles: the lid would take " +
                       std::to_string(lid.members.size()) + " of " + std::to_string(p.size()));
  };
  // After every step: the lid moves rigidly; the bulk's force on it drives the servo.
  auto drive_lid = [&] {
    lid_z += lid_v * dt;
    lid_force = lid.move(sys, Vec3(0, 0, lid_z), Vec3(0, 0, lid_v)).z();
    // Gravity on the lid is carried by the servo, so the bulk sees only the applied stress.
    const double err = std::clamp((target - lid_force) / target, -1.0, 1.0);
    lid_v = -servo_speed * err;
  };
  // The loading is done once the servo holds the stress and the layer has stopped compacting.
  double load_t0 = 0;
  cp.bind("load_t0", load_t0);
  Phase loading{"load", load, [&] {
                  double vmax = 0;
                  for (size_t i = 0; i < p.size(); ++i)
                    if (!lid.is_member[i]) vmax = std::max(vmax, p.velocity[i].norm());
                  return sys.time() - load_t0 > wf.real("load_min_time") && vmax < rest &&
                         std::abs(lid_force / target - 1) < wf.real("load_tolerance");
                }};
  loading.start = [&](bool resumed) {
    if (!resumed) choose_lid(), load_t0 = sys.time();
  };
  loading.end = [&](double elapsed) { rec.set("load_time_s", elapsed, "s"); };
  loading.each_step = drive_lid;

  // Shear: the plate's surface moves in x; forces sampled every step over the window.
  Phase shearing{"shear", shear};
  shearing.start = [&](bool resumed) {
    plate.set_surface_velocity(Vec3(wf.real("shear_speed"), 0, 0));
    if (!resumed) t_measure = sys.time() + (1.0 - wf.real("measure_fraction")) * shear;
  };
  shearing.each_step = [&] {
    drive_lid();
    // Force on the plate: the bulk drags against the plate's motion (-x), presses on it (-z).
    const double sx = -plate.force().x(), sz = -plate.force().z();
    if (k_step++ % 100 == 0) series.append({sys.time(), sx, sz, lid_force, lid_z});
    if (sys.time() < t_measure) return;
    fx.push_back(sx);
    fz.push_back(sz);
    lid_fz.push_back(lid_force);
    if (k_step % 100 == 0) {
      double vx = 0;
      long long m = 0;
      for (size_t i = 0; i < p.size(); ++i)
        if (!lid.is_member[i]) vx += p.velocity[i].x(), ++m;
      bulk_vx += vx / std::max(1LL, m);
      ++bulk_n;
    }
  };
  driver.run_phases({settling, loading, shearing});

  const size_t n = fx.size();
  const long long batches = wf.integer("batches");
  if (n < static_cast<size_t>(2 * batches))
    throw InputError(wf.path_of("shear_time") + ": the measuring window holds only " +
                     std::to_string(n) + " samples; need at least " + std::to_string(2 * batches) +
                     " (lengthen shear_time or measure_fraction)");
  auto mean = [](const std::vector<double>& v, size_t a, size_t b) {
    return std::accumulate(v.begin() + a, v.begin() + b, 0.0) / static_cast<double>(b - a);
  };
  const double Fs = mean(fx, 0, n), Fn = mean(fz, 0, n);
  if (!(Fn > 0))
    throw InstabilityError("wall_friction: no normal force on the plate in the window");
  const double angle = std::atan2(Fs, Fn) * 180 / M_PI;
  // Batch means: the samples are correlated; the angle of each batch is close to independent.
  const std::vector<double> bx = batch_means(fx, static_cast<int>(batches)),
                            bz = batch_means(fz, static_cast<int>(batches));
  std::vector<double> ba;
  for (long long b = 0; b < batches; ++b) ba.push_back(std::atan2(bx[b], bz[b]) * 180 / M_PI);
  const MeanWithError batch_angle = mean_with_error(ba);
  const double slip = bulk_vx / std::max(1LL, bulk_n) / wf.real("shear_speed");
  rec.set("wall_friction_angle_deg", angle, "deg");
  rec.set("wall_friction_angle_std_error_deg", batch_angle.std_error, "deg");
  rec.set("wall_friction_coefficient", Fs / Fn, "-");
  rec.set("shear_force_N", Fs, "N");
  rec.set("normal_force_N", Fn, "N");
  rec.set("lid_force_N", mean(lid_fz, 0, n), "N");
  rec.set("lid_particles", static_cast<long long>(lid.members.size()));
  rec.set("normal_stress_Pa", Fn / area, "Pa");
  rec.set("bulk_velocity_ratio", slip, "-");
  rec.set("measure_samples", static_cast<long long>(n));
  rec.set("layer_height_m", lid_bottom + lid_z, "m");
  if (slip > 0.5)
    rec.warn("the bulk moved with the plate (mean velocity " + std::to_string(slip) +
             " x the plate's): the shear is inside the bulk, not at the wall, so the angle is "
             "an internal friction, not a wall friction");
  driver.finish();
}

}  // namespace

SceneDefinition wall_friction_scene() {
  return {"wall_friction", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
