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
#include "yield_locus.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Shear cell (after the Schulze ring shear tester and the Jenike cell): a layer periodic "
    "in x and y between a base and a lid of the bulk's own grains held rigid; the lid carries "
    "a dead normal load and moves in x (simple shear). Pre-shear to steady flow, then shears "
    "to failure at lower normal stresses, each after a pre-shear; yield locus, linearised "
    "and effective angle of internal friction, steady-state shear stress and bulk density, "
    "with batch-means standard errors.";

/// Volume of a sphere (centre height z, radius r) between the heights lo < hi, m3: the part
/// below a plane at u above the centre is pi (r + u)^2 (2 r - u) / 3.
double sphere_slab_volume(double z, double r, double lo, double hi) {
  auto below = [&](double height) {
    const double u = std::clamp(height - z, -r, r);
    return M_PI * (r + u) * (r + u) * (2 * r - u) / 3.0;
  };
  return below(hi) - below(lo);
}

/// One measured window (a pre-shear or a shear to failure): the means and batch-means standard
/// errors of the shear stress (mean of lid and base), the normal stress on the lid, their ratio
/// (per batch), and the bulk and solid fraction of the layer's middle half.
struct WindowStats {
  MeanWithError tau, sigma, ratio, density, solid;
  std::vector<double> tau_batches, sigma_batches, ratio_batches, density_batches, solid_batches;
};

/// The samples of a phase, one per step (Pa; kg/m3; -).
struct PhaseSamples {
  std::vector<double> tau_top, tau_base, sigma, density, solid;
  void clear() {
    for (auto* v : {&tau_top, &tau_base, &sigma, &density, &solid}) v->clear();
  }
};

/// A pre-shear or a shear to failure, as bound in restart files (plain doubles). Flow: the means
/// over the phase's window (steady flow at its normal stress). Peak: the batch (as long as the
/// window's) of the largest mean shear stress over the whole phase, with the normal stress of the
/// same batch; its errors are the scatter of one batch mean in the window (the phase's noise).
struct MeasuredPoint {
  double normal_stress_Pa, normal_stress_std_error_Pa;
  double shear_stress_Pa, shear_stress_std_error_Pa;
  double friction_coefficient, friction_coefficient_std_error;
  double peak_shear_stress_Pa, peak_shear_stress_std_error_Pa;
  double peak_normal_stress_Pa, peak_normal_stress_std_error_Pa;
  double inertial_number;
};

WindowStats window_stats(const PhaseSamples& s, double measure_fraction, int batches) {
  const size_t n = s.sigma.size();
  const size_t first = n - static_cast<size_t>(std::llround(measure_fraction * n));
  auto tail = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + first, v.end());
  };
  std::vector<double> tau(n - first);
  for (size_t i = first; i < n; ++i) tau[i - first] = 0.5 * (s.tau_top[i] + s.tau_base[i]);
  WindowStats w;
  w.tau_batches = batch_means(tau, batches);
  w.sigma_batches = batch_means(tail(s.sigma), batches);
  w.density_batches = batch_means(tail(s.density), batches);
  w.solid_batches = batch_means(tail(s.solid), batches);
  for (int b = 0; b < batches; ++b)
    w.ratio_batches.push_back(w.tau_batches[b] / w.sigma_batches[b]);
  w.tau = mean_with_error(w.tau_batches);
  w.sigma = mean_with_error(w.sigma_batches);
  w.ratio = mean_with_error(w.ratio_batches);
  w.density = mean_with_error(w.density_batches);
  w.solid = mean_with_error(w.solid_batches);
  return w;
}

void declare_results(io::ResultSchema& r) {
  r.add_with_error("steady_shear_stress_Pa", "Pa", "shear stress of steady flow at the pre-shear");
  r.add_with_error("steady_normal_stress_Pa", "Pa", "normal stress at the pre-shear");
  r.add_with_error("steady_friction_coefficient", "-",
                   "tau / sigma of steady flow: the bulk's internal friction at the pre-shear");
  r.add_with_error("bulk_density_kg_m3", "kg/m3", "bulk density of the sheared layer");
  r.add_with_error("solid_fraction", "-", "solid fraction of the sheared layer");
  r.add("inertial_number", "-", "I = shear rate x mean diameter / sqrt(sigma / rho_p)");
  // The yield locus needs two shears to failure or more (shear_cell.shear_normal_stresses).
  r.add_with_error("linearized_angle_of_internal_friction_deg", "deg",
                   "slope of the linearised yield locus (Schulze)", true);
  r.add_with_error("effective_angle_of_internal_friction_deg", "deg",
                   "the Mohr circle of steady flow through the origin (Jenike, Schulze)", true);
  r.add_with_error("major_principal_stress_Pa", "Pa", "sigma_1 of steady flow", true);
  r.add_with_error("unconfined_yield_strength_Pa", "Pa", "sigma_c of the yield locus", true);
}

void declare_keys(io::SceneSchema& s) {
  declare_dem_keys(s);
  const double inf = INFINITY;
  s.describe_section("shear_cell", "the shear cell (ring shear / Jenike test analogue)");
  declare_periodic_cell_keys(s, "shear_cell", 0.024, 500, 20,
                             "number of particles, the base and lid layers included");
  s.add(io::real_key("shear_cell.fill_solid_fraction", "-", 0.2, 0.0, 0.38,
                     "solid fraction of the insertion box (random sequential addition jams near "
                     "0.38); sets the height from which the lid compresses the layer",
                     false));
  s.add(io::real_key("shear_cell.wall_layer", "-", 1.5, 0.0, 100.0,
                     "the particles within this many largest diameters of the floor and of the "
                     "compressing plate become the rigid base and lid",
                     false));
  s.add(io::real_key("shear_cell.preshear_normal_stress", "Pa", 2000.0, 0.0, 1e9,
                     "normal stress of the pre-shear (steady flow)", false));
  s.add(io::real_list_key("shear_cell.shear_normal_stresses", "Pa",
                          std::vector<double>{500.0, 1000.0, 1500.0}, 0.0, 1e9,
                          "normal stresses of the shears to failure, each below the pre-shear "
                          "stress; none (only the steady state) or at least two"));
  s.add(io::real_key("shear_cell.inertial_number", "-", 0.005, 0.0, 1.0,
                     "inertial number of the pre-shear, I = shear rate x mean diameter x "
                     "sqrt(particle density / pre-shear stress): sets the shear rate "
                     "(quasi-static: I below about 0.01)",
                     false));
  s.add(io::real_key("shear_cell.preshear_strain", "-", 1.0, 0.0, 1e4,
                     "shear strain of the first pre-shear (from the compressed packing to steady "
                     "flow)",
                     false));
  s.add(io::real_key("shear_cell.repeat_preshear_strain", "-", 0.5, 0.0, 1e4,
                     "shear strain of the pre-shear before each further shear to failure", false));
  s.add(io::real_key("shear_cell.shear_strain", "-", 0.5, 0.0, 1e4,
                     "shear strain of each shear to failure", false));
  s.add(io::real_key("shear_cell.measure_fraction", "-", 0.5, 0.0, 1.0,
                     "the last fraction of each pre-shear and shear that is averaged", false));
  s.add(io::int_key("shear_cell.batches", 8, 2, 1000,
                    "batches of each averaged window (batch-means standard error)"));
  s.add(io::real_key("shear_cell.unload_time", "s", 0.05, 0.0, inf,
                     "after a pre-shear, the lid stands still while the normal load is lowered "
                     "to the next shear's (linearly over the first half of this time)"));
  s.add(io::real_key("shear_cell.compress_speed", "m/s", 0.25, 0.0, 100.0,
                     "speed of the compressing plate's approach through the loose insertion (until "
                     "it carries half the pre-shear load), and the lid's largest speed towards "
                     "the layer",
                     false));
  s.add(io::real_key("shear_cell.compress_time", "s", 2.0, 0.0, inf,
                     "longest compression of the inserted particles to the pre-shear stress"));
  s.add(io::real_key("shear_cell.compress_min_time", "s", 0.05, 0.0, inf,
                     "the compression's rest test starts after this time"));
  s.add(io::real_key("shear_cell.rest_speed", "m/s", 0.02, 0.0, inf,
                     "the compression ends once no particle moves faster and the lid force is "
                     "within shear_cell.compress_tolerance of its target",
                     false));
  s.add(io::real_key("shear_cell.compress_tolerance", "-", 0.02, 0.0, 1.0,
                     "relative error of the lid force that ends the compression", false));
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto root = config.root();
  const auto sc = root.sub("shear_cell");
  const double L = sc.real("cell_size");
  const dem::SizeDistribution psd = read_size_distribution(sc);
  const double dmax = psd.max_diameter();
  if (L < 4 * dmax)
    throw InputError(sc.path_of("cell_size") + " = " + std::to_string(L) +
                     " m: must be at least 4 x the largest diameter (" + std::to_string(4 * dmax) +
                     " m)");
  const double sigma_pre = sc.real("preshear_normal_stress");
  const std::vector<double> sigma_shear = sc.real_list("shear_normal_stresses");
  if (sigma_shear.size() == 1)
    throw InputError(sc.path_of("shear_normal_stresses") +
                     ": one normal stress gives no yield locus; give none (only the steady "
                     "state) or at least two");
  for (double s : sigma_shear)
    if (!(s > 0) || !(s < sigma_pre))
      throw InputError(sc.path_of("shear_normal_stresses") + ": " + std::to_string(s) +
                       " Pa; each must lie in (0, shear_cell.preshear_normal_stress = " +
                       std::to_string(sigma_pre) +
                       ") Pa (a shear to failure follows a pre-shear at a higher normal stress)");
  for (size_t a = 0; a < sigma_shear.size(); ++a)
    for (size_t b = a + 1; b < sigma_shear.size(); ++b)
      if (sigma_shear[a] == sigma_shear[b])
        throw InputError(sc.path_of("shear_normal_stresses") + ": " +
                         std::to_string(sigma_shear[a]) + " Pa is given twice");
  const int batches = static_cast<int>(sc.integer("batches"));
  const double measure_fraction = sc.real("measure_fraction");

  // The insertion box: half a largest diameter from the periodic faces (the packer does not see
  // periodic images), as tall as the solid fraction asks.
  const auto diam = psd.diameters_for_count(sc.integer("particles"));
  double solid = 0, dsum = 0;
  for (double d : diam) solid += M_PI / 6 * d * d * d, dsum += d;
  const double d_mean = dsum / static_cast<double>(diam.size());
  // The layer at a sheared solid fraction of about 0.6 must leave room between the walls.
  const double gap_expected = solid / (0.6 * L * L) - 2 * sc.real("wall_layer") * dmax;
  if (gap_expected < 3 * dmax)
    throw InputError(sc.path_of("particles") + " = " + std::to_string(diam.size()) +
                     ": the sheared layer between the base and the lid would be about " +
                     std::to_string(gap_expected / dmax) +
                     " largest diameters high (at least 3); raise it, or lower "
                     "shear_cell.cell_size or shear_cell.wall_layer");
  const double inner = L - dmax;
  const double fill_h =
      std::max(2 * dmax, solid / (sc.real("fill_solid_fraction") * inner * inner));
  dem::InsertionRegion region;
  region.lo = Vec3(-0.5 * inner, -0.5 * inner, 0.0);
  region.hi = Vec3(0.5 * inner, 0.5 * inner, fill_h);
  dem::PackResult packed = dem::pack_spheres(region, diam, ctx.rng(), 500);
  if (packed.failed > 0)
    throw InputError(sc.path_of("fill_solid_fraction") + ": only " +
                     std::to_string(packed.positions.size()) + " of " +
                     std::to_string(packed.requested) +
                     " particles could be inserted; lower it (a taller insertion box)");
  double top = 0;
  for (size_t i = 0; i < packed.positions.size(); ++i)
    top = std::max(top, packed.positions[i].z() + packed.radii[i]);
  dem::DemOptions opt = read_dem_options(root);
  opt.domain_min = Vec3(-0.5 * L, -0.5 * L, -0.01);
  opt.domain_max = Vec3(0.5 * L, 0.5 * L, top + dmax + 0.01);
  opt.periodic = {true, true, false};
  opt.reorder_every = 0;  // the base's and the lid's particles are held by index
  opt.skin = skin_from(root, psd.min_diameter());
  dem::MaterialTable mt = read_materials(root);
  const int pm = material_id(mt, sc, "material");
  dem::DemSystem sys(opt, mt);
  // The flat plates behind the base and the lid: they keep a grain that slipped through a layer
  // in the cell; each belongs to its rigid layer (its reaction is part of the layer's force).
  auto floor_p = std::make_unique<ShearPlate>(0.0, true);
  floor_p->set_material(pm);
  floor_p->set_name("floor");
  auto& floor = static_cast<ShearPlate&>(sys.wall(sys.add_wall(std::move(floor_p))));
  auto plate_p = std::make_unique<ShearPlate>(top + 0.5 * dmax, false);
  plate_p->set_material(pm);
  plate_p->set_name("lid_plate");
  auto& plate = static_cast<ShearPlate&>(sys.wall(sys.add_wall(std::move(plate_p))));
  const double rho_p = mt.material(pm).density_kg_m3;
  for (size_t i = 0; i < packed.positions.size(); ++i)
    sys.particles().add(packed.positions[i], Vec3::Zero(), Vec3::Zero(), packed.radii[i], rho_p,
                        pm);
  choose_time_step(root, sys, rec);
  const double dt = sys.options().dt;

  // The shear rate from the inertial number of the pre-shear (GDR MiDi, Eur. Phys. J. E 14,
  // 341, 2004): I = gamma_dot d sqrt(rho_p / sigma). The phases' durations follow from their
  // strains; the lid's speed from the rate and the layer's height once the walls are made.
  const double shear_rate = sc.real("inertial_number") * std::sqrt(sigma_pre / rho_p) / d_mean;
  const size_t points = sigma_shear.size();
  const double t_first = sc.real("preshear_strain") / shear_rate;
  const double t_repeat = sc.real("repeat_preshear_strain") / shear_rate;
  const double t_shear = sc.real("shear_strain") / shear_rate;
  const double t_unload = sc.real("unload_time");
  const double t_compress = sc.real("compress_time");
  DemDriver driver(sys, ctx, rec, root,
                   t_compress + t_first + points * (t_unload + t_shear) +
                       (points > 1 ? (points - 1) * t_repeat : 0.0));
  auto& p = sys.particles();
  const double area = L * L;
  const double wall_layer = sc.real("wall_layer") * dmax;

  // State carried from step to step, bound so that a restart file holds it.
  RigidParticleLayer base, lid;
  double lid_z = 0, lid_x = 0, lid_v = 0, lid_vx = 0, lid_speed = 0;
  // The normal stress applied to the lid: ramped from `from` to `to` over ramp_time from
  // ramp_t0 (a step load would launch the lid).
  double from = sigma_pre, to = sigma_pre, ramp_t0 = 0, ramp_time = 0;
  double base_top = 0, lid_bottom = 0, compress_t0 = 0;
  double gap_sum = 0;  // over the samples of the phase
  long long glued = 0, approach = 1, k_step = 0;
  PhaseSamples samples;
  std::vector<MeasuredPoint> preshears, yield_points;
  std::vector<double> pre_tau, pre_sigma, pre_ratio, pre_density, pre_solid;  // batch means
  auto& cp = ctx.checkpoints();
  cp.bind("base", base.members);
  cp.bind("base_x0", base.reference);
  cp.bind("is_base", base.is_member);
  cp.bind("lid", lid.members);
  cp.bind("lid_x0", lid.reference);
  cp.bind("is_lid", lid.is_member);
  for (auto [name, v] :
       {std::pair{"lid_z", &lid_z}, std::pair{"lid_x", &lid_x}, std::pair{"lid_v", &lid_v},
        std::pair{"lid_vx", &lid_vx}, std::pair{"lid_speed", &lid_speed},
        std::pair{"load_from", &from}, std::pair{"load_to", &to}, std::pair{"ramp_t0", &ramp_t0},
        std::pair{"ramp_time", &ramp_time}, std::pair{"base_top", &base_top},
        std::pair{"lid_bottom", &lid_bottom}, std::pair{"compress_t0", &compress_t0},
        std::pair{"gap_sum", &gap_sum}})
    cp.bind(name, *v);
  cp.bind("glued", glued);
  cp.bind("approach", approach);
  cp.bind("shear_step", k_step);
  cp.bind("tau_top", samples.tau_top);
  cp.bind("tau_base", samples.tau_base);
  cp.bind("sigma", samples.sigma);
  cp.bind("density", samples.density);
  cp.bind("solid", samples.solid);
  cp.bind("preshears", preshears);
  cp.bind("yield_points", yield_points);
  for (auto [name, v] : {std::pair{"pre_tau", &pre_tau}, std::pair{"pre_sigma", &pre_sigma},
                         std::pair{"pre_ratio", &pre_ratio}, std::pair{"pre_density", &pre_density},
                         std::pair{"pre_solid", &pre_solid}})
    cp.bind(name, *v);
  auto& series = rec.add_series("shear_cell",
                                {"time", "phase", "normal_stress", "shear_stress_lid",
                                 "shear_stress_base", "lid_height", "solid_fraction"},
                                {"s", "-", "Pa", "Pa", "Pa", "m", "-"});

  // The lid is a dead load, as in a tester: a rigid body of the mass of its grains, pushed down
  // by the normal load and up by the bulk, free in z (Newton, integrated with the DEM step);
  // the bulk dilates and compacts against it. Its weight is not part of the load (the load
  // frame carries it). A kinematic servo instead, its speed proportional to the force error,
  // slammed the lid into the layer: its response outran the bulk's elastic wave (a round trip
  // of the 0.13 m layer of grit takes about 13 ms), and grains under the lid reached overlaps of
  // 0.23 R*. Before the layers are made the plate alone is the lid, of the mass the
  // lid's grains will have (wall_layer of grains at a solid fraction of 0.6).
  const double lid_mass_estimate = 0.6 * rho_p * area * wall_layer;
  double lid_mass = lid_mass_estimate;
  cp.bind("lid_mass", lid_mass);
  auto load = [&] {
    const double u = ramp_time > 0 ? std::clamp((sys.time() - ramp_t0) / ramp_time, 0.0, 1.0) : 1;
    return from + (to - from) * u;
  };
  auto set_load = [&](double stress, double over_s) {
    from = load();
    to = stress;
    ramp_t0 = sys.time();
    ramp_time = over_s;
  };
  // After every step: the layers move rigidly (the lid at lid_vx in x and its own lid_v in z,
  // the base still), the backing plate with the lid; the stresses on the lid and the base are
  // sampled. The plate's reaction belongs to the lid: the forces between it and the lid's
  // grains cancel in the sum.
  double phase_index = 0;
  auto drive = [&] {
    lid_z += lid_v * dt;
    lid_x += lid_vx * dt;
    Vec3 f_lid = plate.force(), f_base = floor.force();
    if (glued) {
      f_lid += lid.move(sys, Vec3(lid_x, 0, lid_z), Vec3(lid_vx, 0, lid_v));
      f_base += base.move(sys, Vec3::Zero(), Vec3::Zero());
    }
    if (approach) {
      // The compression's approach: the plate sweeps the loose insertion together at
      // compress_speed until it carries half the load, then stops and the dead load takes over
      // (a heavy plate arriving at that speed on the jammed layer pressed its grains 0.2 R*).
      lid_v = -sc.real("compress_speed");
      if (f_lid.z() > 0.5 * load() * area) approach = 0, lid_v = 0;
    } else {
      lid_v += dt * (f_lid.z() - load() * area) / lid_mass;
      lid_v = std::max(lid_v, -sc.real("compress_speed"));
    }
    plate.set_normal_speed(lid_v);
    if (!glued) return;
    // The layer's middle half, away from the walls' layering.
    const double gap = lid_bottom + lid_z - base_top;
    const double lo = base_top + 0.25 * gap, hi = base_top + 0.75 * gap;
    double v_solid = 0, mass = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (base.is_member[i] || lid.is_member[i]) continue;
      const double z = p.position[i].z(), r = p.radius[i];
      if (z + r <= lo || z - r >= hi) continue;
      const double v = sphere_slab_volume(z, r, lo, hi);
      v_solid += v;
      mass += p.mass[i] * v / (4.0 / 3.0 * M_PI * r * r * r);
    }
    const double slab = area * (hi - lo);
    samples.tau_top.push_back(-f_lid.x() / area);
    samples.tau_base.push_back(f_base.x() / area);
    samples.sigma.push_back(f_lid.z() / area);
    samples.density.push_back(mass / slab);
    samples.solid.push_back(v_solid / slab);
    gap_sum += gap;
    if (k_step++ % 100 == 0)
      series.append({sys.time(), phase_index, samples.sigma.back(), samples.tau_top.back(),
                     samples.tau_base.back(), plate.height(), samples.solid.back()});
  };

  // Compression: the plate comes down under the pre-shear load until the layer is at rest.
  Phase compress{"compress", t_compress, [&] {
                   const double vmax = sys.max_speed();
                   const double err = std::abs(plate.force().z() / (load() * area) - 1.0);
                   return sys.time() - compress_t0 > sc.real("compress_min_time") &&
                          vmax < sc.real("rest_speed") && err < sc.real("compress_tolerance");
                 }};
  compress.start = [&](bool resumed) {
    if (!resumed) compress_t0 = sys.time();
  };
  compress.each_step = drive;
  compress.end = [&](double elapsed) {
    rec.set("compress_time_s", elapsed, "s");
    if (elapsed >= t_compress - dt)
      rec.warn("the compression ran its full shear_cell.compress_time (" +
               std::to_string(t_compress) +
               " s) without the layer coming to rest at the pre-shear stress");
  };

  // The walls: the grains within wall_layer of the floor and of the plate, from now on rigid.
  auto glue = [&] {
    base_top = wall_layer;
    lid_bottom = plate.height() - wall_layer;
    base.capture(p, [&](size_t i) { return p.position[i].z() < base_top; });
    lid.capture(p, [&](size_t i) { return p.position[i].z() > lid_bottom; });
    lid_z = lid_x = 0;
    const double gap = lid_bottom - base_top;
    if (base.members.empty() || lid.members.empty() || gap < 3 * dmax)
      throw InputError(sc.path_of("particles") +
                       ": the sheared layer between the base and the lid is " +
                       std::to_string(gap / dmax) +
                       " largest diameters high (at least 3); raise it, "
                       "or lower shear_cell.cell_size or shear_cell.wall_layer");
    lid_speed = shear_rate * gap;
    lid_mass = 0;
    for (int i : lid.members) lid_mass += p.mass[i];
    glued = 1;
    rec.set("base_particles", static_cast<long long>(base.members.size()));
    rec.set("lid_particles", static_cast<long long>(lid.members.size()));
    rec.set("lid_speed_m_s", lid_speed, "m/s");
  };

  // A measured phase: shearing at the lid speed under the normal stress `stress`.
  auto sheared = [&](const std::string& name, double duration, double stress, bool first) {
    Phase ph{name, duration};
    ph.start = [&, stress, first](bool resumed) {
      if (first && !resumed) glue();
      // A pre-shear after a shear to failure raises the load as the unload lowered it.
      if (!resumed) set_load(stress, first ? 0.0 : 0.5 * t_unload);
      lid_vx = lid_speed;
      plate.set_surface_velocity(Vec3(lid_speed, 0, 0));
      if (!resumed) samples.clear(), gap_sum = 0;
    };
    ph.each_step = drive;
    return ph;
  };
  const auto window = [&](const std::string& phase_name) {
    if (samples.sigma.size() < static_cast<size_t>(2 * batches) ||
        std::llround(measure_fraction * samples.sigma.size()) < batches)
      throw InputError(sc.path_of("measure_fraction") + ": the window of " + phase_name +
                       " holds fewer samples than shear_cell.batches (" + std::to_string(batches) +
                       "); lengthen its strain or the fraction");
    return window_stats(samples, measure_fraction, batches);
  };
  auto point_of = [&](const WindowStats& w) {
    const double gap = gap_sum / static_cast<double>(samples.sigma.size());
    MeasuredPoint m{};
    m.normal_stress_Pa = w.sigma.mean;
    m.normal_stress_std_error_Pa = w.sigma.std_error;
    m.shear_stress_Pa = w.tau.mean;
    m.shear_stress_std_error_Pa = w.tau.std_error;
    m.friction_coefficient = w.ratio.mean;
    m.friction_coefficient_std_error = w.ratio.std_error;
    m.inertial_number = lid_speed / gap * d_mean * std::sqrt(rho_p / w.sigma.mean);
    // The peak (a tester's failure point): the largest batch mean over the whole phase, in
    // batches as long as the window's, whose scatter there is the error of one batch mean.
    const size_t per = static_cast<size_t>(measure_fraction * samples.sigma.size()) / batches;
    m.peak_shear_stress_Pa = -INFINITY;
    for (size_t a = 0; a + per <= samples.sigma.size(); a += per) {
      double t = 0, n = 0;
      for (size_t i = a; i < a + per; ++i) {
        t += 0.5 * (samples.tau_top[i] + samples.tau_base[i]);
        n += samples.sigma[i];
      }
      if (t / static_cast<double>(per) > m.peak_shear_stress_Pa) {
        m.peak_shear_stress_Pa = t / static_cast<double>(per);
        m.peak_normal_stress_Pa = n / static_cast<double>(per);
      }
    }
    const double one_batch = std::sqrt(static_cast<double>(batches));
    m.peak_shear_stress_std_error_Pa = w.tau.std_error * one_batch;
    m.peak_normal_stress_std_error_Pa = w.sigma.std_error * one_batch;
    return m;
  };

  // Pre-shear, then (if any) unload and shear to failure, once per normal stress: the
  // tester's sequence, each shear to failure from a freshly pre-sheared layer.
  std::vector<Phase> phases{compress};
  for (size_t k = 0; k < std::max<size_t>(1, points); ++k) {
    const std::string name = "preshear_" + std::to_string(k + 1);
    Phase pre = sheared(name, k == 0 ? t_first : t_repeat, sigma_pre, k == 0);
    pre.end = [&, name](double) {
      const WindowStats w = window(name);
      preshears.push_back(point_of(w));
      for (auto [pooled, own] :
           {std::pair{&pre_tau, &w.tau_batches}, std::pair{&pre_sigma, &w.sigma_batches},
            std::pair{&pre_ratio, &w.ratio_batches}, std::pair{&pre_density, &w.density_batches},
            std::pair{&pre_solid, &w.solid_batches}})
        pooled->insert(pooled->end(), own->begin(), own->end());
    };
    phases.push_back(pre);
    if (k == points) break;
    // The shear to failure: the lid stops while the load is lowered, then moves again.
    const double stress = sigma_shear[k];
    Phase unload{"unload_" + std::to_string(k + 1), t_unload};
    unload.start = [&, stress](bool resumed) {
      if (!resumed) set_load(stress, 0.5 * t_unload);
      lid_vx = 0;
      plate.set_surface_velocity(Vec3::Zero());
    };
    unload.each_step = drive;
    phases.push_back(unload);
    const std::string shear_name = "shear_" + std::to_string(k + 1);
    Phase shear = sheared(shear_name, t_shear, stress, false);
    shear.end = [&, shear_name](double) { yield_points.push_back(point_of(window(shear_name))); };
    phases.push_back(shear);
  }
  for (size_t i = 0; i < phases.size(); ++i) {
    auto inner_start = phases[i].start;
    phases[i].start = [&, i, inner_start](bool resumed) {
      phase_index = static_cast<double>(i);
      if (inner_start) inner_start(resumed);
    };
  }
  driver.run_phases(phases);

  // The steady state: every pre-shear's window, pooled by batch.
  const MeanWithError tau_pre = mean_with_error(pre_tau), sig_pre = mean_with_error(pre_sigma),
                      mu = mean_with_error(pre_ratio), rho_b = mean_with_error(pre_density),
                      phi = mean_with_error(pre_solid);
  rec.set("steady_shear_stress_Pa", tau_pre.mean, "Pa");
  rec.set("steady_shear_stress_std_error_Pa", tau_pre.std_error, "Pa");
  rec.set("steady_normal_stress_Pa", sig_pre.mean, "Pa");
  rec.set("steady_normal_stress_std_error_Pa", sig_pre.std_error, "Pa");
  rec.set("steady_friction_coefficient", mu.mean, "-");
  rec.set("steady_friction_coefficient_std_error", mu.std_error, "-");
  rec.set("bulk_density_kg_m3", rho_b.mean, "kg/m3");
  rec.set("bulk_density_std_error_kg_m3", rho_b.std_error, "kg/m3");
  rec.set("solid_fraction", phi.mean, "-");
  rec.set("solid_fraction_std_error", phi.std_error, "-");
  rec.set("shear_rate_1_s", shear_rate, "1/s");
  rec.set("inertial_number", preshears.front().inertial_number, "-");
  rec.set("mean_diameter_m", d_mean, "m");
  auto point_table = [](const MeasuredPoint& m) {
    return toml::table{{"normal_stress_Pa", m.normal_stress_Pa},
                       {"normal_stress_std_error_Pa", m.normal_stress_std_error_Pa},
                       {"shear_stress_Pa", m.shear_stress_Pa},
                       {"shear_stress_std_error_Pa", m.shear_stress_std_error_Pa},
                       {"friction_coefficient", m.friction_coefficient},
                       {"friction_coefficient_std_error", m.friction_coefficient_std_error},
                       {"peak_shear_stress_Pa", m.peak_shear_stress_Pa},
                       {"peak_shear_stress_std_error_Pa", m.peak_shear_stress_std_error_Pa},
                       {"peak_normal_stress_Pa", m.peak_normal_stress_Pa},
                       {"peak_normal_stress_std_error_Pa", m.peak_normal_stress_std_error_Pa},
                       {"inertial_number", m.inertial_number}};
  };
  std::map<std::string, std::string> point_units{{"friction_coefficient", "-"},
                                                 {"friction_coefficient_std_error", "-"},
                                                 {"inertial_number", "-"}};
  for (const char* k :
       {"normal_stress_Pa", "normal_stress_std_error_Pa", "shear_stress_Pa",
        "shear_stress_std_error_Pa", "peak_shear_stress_Pa", "peak_shear_stress_std_error_Pa",
        "peak_normal_stress_Pa", "peak_normal_stress_std_error_Pa"})
    point_units[k] = "Pa";
  for (auto [key, list] :
       {std::pair{"preshear_points", &preshears}, std::pair{"yield_locus", &yield_points}}) {
    toml::array a;
    for (const auto& m : *list) a.push_back(point_table(m));
    rec.set_node(key, std::move(a), point_units);
  }

  // Gravity presses the layer's lower part harder than the lid: the hydrostatic rise over the
  // layer against the lowest normal stress of the test.
  const double lowest =
      points ? *std::min_element(sigma_shear.begin(), sigma_shear.end()) : sigma_pre;
  const double rise =
      rho_b.mean * std::abs(sys.options().gravity.z()) * (lid_bottom + lid_z - base_top);
  if (rise > 0.1 * lowest)
    rec.warn("gravity raises the normal stress across the sheared layer by " +
             std::to_string(rise) + " Pa, " + std::to_string(100 * rise / lowest) +
             " % of the lowest normal stress: the layer fails next to the lid, at the stress the "
             "lid applies, while the rest is loaded harder (set dem.gravity = [0, 0, 0] for a "
             "uniform layer)");

  if (points >= 2) {
    const StressPoint pre{sig_pre.mean, sig_pre.std_error, tau_pre.mean, tau_pre.std_error};
    std::vector<StressPoint> locus;
    // The yield locus: each shear's failure (peak), as a tester records it.
    for (const auto& m : yield_points)
      locus.push_back({m.peak_normal_stress_Pa, m.peak_normal_stress_std_error_Pa,
                       m.peak_shear_stress_Pa, m.peak_shear_stress_std_error_Pa});
    YieldLocusEvaluation e;
    try {
      e = evaluate_yield_locus(pre, locus);
    } catch (const std::domain_error& why) {
      throw InstabilityError(std::string("shear_cell: the measured yield locus has no Mohr circle "
                                         "of steady flow: ") +
                             why.what());
    }
    rec.set("linearized_angle_of_internal_friction_deg", e.linearized_angle_deg, "deg");
    rec.set("linearized_angle_of_internal_friction_std_error_deg", e.linearized_angle_std_error_deg,
            "deg");
    rec.set("effective_angle_of_internal_friction_deg", e.effective_angle_deg, "deg");
    rec.set("effective_angle_of_internal_friction_std_error_deg", e.effective_angle_std_error_deg,
            "deg");
    rec.set("yield_locus_intercept_Pa", e.intercept_Pa, "Pa");
    rec.set("yield_locus_intercept_std_error_Pa", e.intercept_std_error_Pa, "Pa");
    rec.set("major_principal_stress_Pa", e.major_principal_stress_Pa, "Pa");
    rec.set("major_principal_stress_std_error_Pa", e.major_principal_stress_std_error_Pa, "Pa");
    rec.set("unconfined_yield_strength_Pa", e.unconfined_yield_strength_Pa, "Pa");
    rec.set("unconfined_yield_strength_std_error_Pa", e.unconfined_yield_strength_std_error_Pa,
            "Pa");
    rec.set("yield_locus_reduced_chi2", e.reduced_chi2, "-");
    if (e.preshear_above_locus_Pa > 0)
      rec.warn("the pre-shear point lies " + std::to_string(e.preshear_above_locus_Pa) +
               " Pa above the linearised yield locus (" +
               std::to_string(e.preshear_above_locus_Pa / tau_pre.std_error) +
               " of its standard errors); the Mohr circle of steady flow is taken through the "
               "locus's point at the pre-shear stress");
  }
  driver.finish();
}

}  // namespace

SceneDefinition shear_cell_scene() {
  return {"shear_cell", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
