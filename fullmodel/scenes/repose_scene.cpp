#include "builtin_scenes.hpp"

#include <cmath>

#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/dem/insertion.hpp"
#include "repose_fit.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Lifting-cylinder angle of repose: a tube on the floor is filled, the bulk settles, the "
    "tube is lifted slowly and the heap settles; the angle is fitted per azimuthal sector to "
    "the heap's surface profile between two fractions of its height (mean and standard "
    "error over sectors).";

void declare_results(io::ResultSchema& r) {
  r.add_with_error("angle_of_repose_deg", "deg",
                   "angle of repose fitted to the heap surface (sector fits, repose_fit.hpp)");
  r.add("heap_height_m", "m", "height of the heap");
  r.add("heap_radius_m", "m", "radius of the heap's base");
}

void declare_keys(io::SceneSchema& s) {
  declare_dem_keys(s);
  s.describe_section("repose", "the lifting-cylinder test");
  s.add(io::real_key("repose.cylinder_radius", "m", 0.025, 0.0, INFINITY,
                     "inner radius of the tube", false));
  s.add(
      io::real_key("repose.cylinder_height", "m", 0.1, 0.0, INFINITY, "height of the tube", false));
  s.add(io::int_key("repose.particles", 1500, 50, 100000000, "number of particles"));
  s.add(io::real_list_key("repose.diameters", "m", std::vector<double>{0.004}, 0.0, INFINITY,
                          "size classes (diameters)"));
  s.add(io::real_list_key("repose.mass_fractions", "-", std::vector<double>{1.0}, 0.0, 1.0,
                          "mass fraction of each size class (sum 1)"));
  s.add(io::string_key("repose.material", std::nullopt, {}, "particle material"));
  s.add(io::string_key("repose.floor_material", std::nullopt, {}, "material of the floor"));
  s.add(io::string_key("repose.cylinder_material", std::nullopt, {}, "material of the tube"));
  s.add(io::real_key("repose.fill_solid_fraction", "-", 0.2, 0.0, 0.38,
                     "solid fraction of the insertion column in the tube (random sequential "
                     "addition jams near 0.38); sets its height, from which the grains fall",
                     false));
  s.add(io::real_key("repose.settle_time", "s", 0.4, 0.0, INFINITY,
                     "longest settling in the tube (ends early below repose.fill_rest_speed)"));
  s.add(io::real_key("repose.fill_rest_speed", "m/s", 0.01, 0.0, INFINITY,
                     "the fill is at rest when no particle moves faster", false));
  s.add(io::real_key("repose.fill_min_time", "s", 0.05, 0.0, INFINITY,
                     "the fill's rest test starts after this time (the inserted grains start at "
                     "rest)"));
  s.add(io::real_key("repose.lift_speed", "m/s", 0.05, 0.0, INFINITY, "tube lifting speed", false));
  s.add(io::string_key("repose.lift", std::string("cleared"), {"cleared", "full"},
                       "cleared: the lift stops once the tube's bottom is a largest diameter above "
                       "every grain under it; full: the tube is lifted by its own height"));
  s.add(io::real_key("repose.heap_settle_time", "s", 1.0, 0.0, INFINITY,
                     "longest settling of the heap after the lift (ends early below rest_speed)"));
  s.add(io::real_key("repose.rest_speed", "m/s", 0.01, 0.0, INFINITY,
                     "the heap is at rest when no particle moves faster", false));
  s.add(io::real_key("repose.heap_min_time", "s", 0.1, 0.0, INFINITY,
                     "the heap's rest test starts after this time"));
  s.add(io::int_key("repose.fit_sectors", 8, 3, 360, "azimuthal sectors of the fit"));
  s.add(io::real_key("repose.fit_lower", "-", 0.2, 0.0, 1.0,
                     "lower end of the fitted flank (fraction of heap height)"));
  s.add(io::real_key("repose.fit_upper", "-", 0.8, 0.0, 1.0,
                     "upper end of the fitted flank (fraction of heap height)"));
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto root = config.root();
  const auto rp = root.sub("repose");
  const double Rc = rp.real("cylinder_radius"), Hc = rp.real("cylinder_height");
  const dem::SizeDistribution psd = read_size_distribution(rp);
  if (psd.max_diameter() >= Rc)
    throw InputError(rp.path_of("diameters") + ": the largest particle (" +
                     std::to_string(psd.max_diameter()) + " m) must be smaller than " +
                     "repose.cylinder_radius (" + std::to_string(Rc) + " m)");
  if (!(rp.real("fit_lower") < rp.real("fit_upper")))
    throw InputError(rp.path_of("fit_lower") + " must be below repose.fit_upper");

  // The insertion column in the tube, as tall as its solid fraction asks; the grains fall into
  // the tube as the column settles.
  dem::InsertionRegion region;
  region.shape = dem::InsertionRegion::Shape::Cylinder;
  region.radius = Rc - 0.5 * psd.min_diameter() * 0.1;
  region.lo = Vec3(0, 0, 0.0);
  const auto diam = psd.diameters_for_count(rp.integer("particles"));
  double solid = 0;
  for (double d : diam) solid += M_PI / 6 * d * d * d;
  const double column =
      solid / (rp.real("fill_solid_fraction") * M_PI * region.radius * region.radius);
  region.hi = Vec3(0, 0, std::max(psd.max_diameter(), column));

  dem::DemOptions opt = read_dem_options(root);
  const double half = std::max(8 * Rc, 0.1);
  opt.domain_min = Vec3(-half, -half, -0.01);
  // Up to the lifted tube's top and above the insertion column.
  opt.domain_max = Vec3(half, half, std::max(2 * Hc, region.hi.z() + psd.max_diameter()) + 0.02);
  opt.skin = skin_from(root, psd.min_diameter());
  dem::MaterialTable mt = read_materials(root);
  const int pm = material_id(mt, rp, "material"), fm = material_id(mt, rp, "floor_material"),
            cm = material_id(mt, rp, "cylinder_material");
  dem::DemSystem sys(opt, mt);
  auto floor = std::make_unique<dem::PlaneWall>(Vec3::Zero(), Vec3::UnitZ());
  floor->set_material(fm);
  floor->set_name("floor");
  sys.add_wall(std::move(floor));
  auto tube = std::make_unique<dem::CylinderWall>(dem::CylinderWall::Kind::Tube, Vec3::Zero(),
                                                  Vec3::UnitZ(), Rc, Hc);
  tube->set_material(cm);
  tube->set_name("cylinder");
  const int tube_id = sys.add_wall(std::move(tube));
  auto& cylinder = static_cast<dem::CylinderWall&>(sys.wall(tube_id));

  const auto packed = dem::pack_spheres(region, diam, ctx.rng(), 500);
  if (packed.failed > 0)
    throw InputError(
        "repose: only " + std::to_string(packed.positions.size()) + " of " +
        std::to_string(packed.requested) +
        " particles fit into the tube's insertion column; lower repose.fill_solid_fraction "
        "(a taller column) or repose.particles, or enlarge the tube");
  const double density = mt.material(pm).density_kg_m3;
  for (size_t i = 0; i < packed.positions.size(); ++i)
    sys.particles().add(packed.positions[i], Vec3::Zero(), Vec3::Zero(), packed.radii[i], density,
                        pm);
  choose_time_step(root, sys, rec);

  const double lift_time = Hc / rp.real("lift_speed");
  const double settle = rp.real("settle_time"), heap_settle = rp.real("heap_settle_time");
  DemDriver driver(sys, ctx, rec, root, settle + lift_time + heap_settle);
  auto at_rest = [&](double rest_speed) { return sys.max_speed() < rest_speed; };
  // The tube holds particles above its top while they fall in; it is as tall as needed. The
  // grains are inserted at rest: the rest test waits for them to start falling.
  Phase fill{"fill", settle, [&] {
               return sys.time() > rp.real("fill_min_time") && at_rest(rp.real("fill_rest_speed"));
             }};
  fill.end = [&](double elapsed) {
    double top = 0;
    for (size_t i = 0; i < sys.particles().size(); ++i)
      top = std::max(top, sys.particles().position[i].z() + sys.particles().radius[i]);
    if (top > Hc)
      rec.warn("the settled fill (" + std::to_string(top) + " m) stands above the tube (" +
               std::to_string(Hc) + " m); particles spilled over its rim");
    rec.set("fill_settle_time_s", elapsed, "s");
    rec.set("fill_height_m", top, "m");
  };
  // The lift: once the tube's bottom has cleared the heap (a largest diameter above every grain
  // it could touch, those within a largest diameter of its radius), the rest of the lift moves
  // the tube through empty space: the heap settles as it would under the full lift, without the
  // steps (85 % of a calibration heap's run was the lift).
  const bool full_lift = rp.string("lift") == "full";
  const double dmax = psd.max_diameter();
  auto tube_cleared = [&] {
    const auto& p = sys.particles();
    const double bottom = cylinder.base().z();
    for (size_t i = 0; i < p.size(); ++i)
      if (std::hypot(p.position[i].x(), p.position[i].y()) < Rc + dmax &&
          p.position[i].z() + p.radius[i] + dmax > bottom)
        return false;
    return true;
  };
  Phase lift{"lift", lift_time, [&] { return !full_lift && tube_cleared(); }};
  lift.start = [&](bool) { cylinder.set_velocity(Vec3(0, 0, rp.real("lift_speed"))); };
  lift.end = [&](double elapsed) {
    cylinder.set_velocity(Vec3::Zero());
    rec.set("lift_time_s", elapsed, "s");
    rec.set("lift_height_m", cylinder.base().z(), "m");
  };
  double heap_t0 = 0;
  ctx.checkpoints().bind("heap_t0", heap_t0);
  Phase heap{"heap", heap_settle, [&] {
               return sys.time() - heap_t0 > rp.real("heap_min_time") &&
                      at_rest(rp.real("rest_speed"));
             }};
  heap.start = [&](bool resumed) {
    if (!resumed) heap_t0 = sys.time();
  };
  heap.end = [&](double elapsed) { rec.set("heap_settle_time_s", elapsed, "s"); };
  driver.run_phases({fill, lift, heap});
  const bool heap_at_rest = at_rest(rp.real("rest_speed"));
  rec.set("heap_at_rest", static_cast<long long>(heap_at_rest ? 1 : 0));
  if (!heap_at_rest)
    rec.warn("the heap was still moving (faster than repose.rest_speed) when the run ended");

  ReposeFitOptions fo;
  fo.sectors = static_cast<int>(rp.integer("fit_sectors"));
  fo.lower = rp.real("fit_lower");
  fo.upper = rp.real("fit_upper");
  // Only particles on the floor's heap count (a few may have rolled far away or been carried up).
  std::vector<Vec3> pos;
  std::vector<double> rad;
  for (size_t i = 0; i < sys.particles().size(); ++i)
    if (sys.particles().position[i].z() < Hc) {
      pos.push_back(sys.particles().position[i]);
      rad.push_back(sys.particles().radius[i]);
    }
  const ReposeFit fit = fit_repose_angle(pos, rad, fo);
  rec.set("angle_of_repose_deg", fit.angle_deg, "deg");
  rec.set("angle_of_repose_std_error_deg", fit.angle_std_error_deg, "deg");
  rec.set("heap_height_m", fit.heap_height_m, "m");
  rec.set("heap_radius_m", fit.heap_radius_m, "m");
  rec.set("fit_sectors_used", static_cast<long long>(fit.sectors_used));
  rec.set_list("sector_angles_deg", fit.sector_angles_deg, "deg");
  auto& profile = rec.add_series("heap_profile", {"radius", "surface_height"}, {"m", "m"});
  for (size_t k = 0; k < fit.profile_r_m.size(); ++k)
    profile.append({fit.profile_r_m[k], fit.profile_h_m[k]});
  driver.finish();
}

}  // namespace

SceneDefinition repose_scene() {
  return {"repose", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
