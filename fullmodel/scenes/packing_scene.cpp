#include "builtin_scenes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include <omp.h>

#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/dem/insertion.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "A box (floor and four side walls) filled with polydisperse spheres by random sequential "
    "addition and settled under gravity; reports the packing fraction, bulk density, "
    "coordination number and the throughput of the settled bed (particle-steps/s).";

double process_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void declare_results(io::ResultSchema& r) {
  r.add("particles_inserted", "-", "particles in the bed");
  r.add("bed_height_m", "m", "height of the settled bed");
  r.add("packing_fraction", "-", "solid fraction of the settled bed");
  r.add("bulk_density_kg_m3", "kg/m3", "bulk density of the settled bed");
  r.add("coordination_number", "-", "mean contacts per particle");
  r.add("kinetic_energy_J", "J", "kinetic energy at the end (settled: near 0)");
}

void declare_keys(io::SceneSchema& s) {
  declare_dem_keys(s);
  s.describe_section("packing", "the packing box");
  s.add(io::vec3_key("packing.box_size", "m", std::vector<double>{0.12, 0.12, 0.3},
                     "inner size of the box (x, y, z); floor at z = 0, centred on x = y = 0", 0.0));
  s.add(io::real_key("packing.fill_bottom", "m", 0.003, 0.0, INFINITY,
                     "lower end of the insertion region"));
  s.add(io::real_key("packing.fill_top", "m", 0.2, 0.0, INFINITY,
                     "upper end of the insertion region", false));
  s.add(io::real_key("packing.fill_margin", "m", 0.002, 0.0, INFINITY,
                     "gap between the insertion region and the side walls"));
  s.add(io::int_key("packing.particles", 5000, 1, 100000000, "number of particles to insert"));
  s.add(io::real_list_key("packing.diameters", "m", std::vector<double>{0.004}, 0.0, INFINITY,
                          "size classes (diameters)"));
  s.add(io::real_list_key("packing.mass_fractions", "-", std::vector<double>{1.0}, 0.0, 1.0,
                          "mass fraction of each size class (sum 1)"));
  s.add(io::string_key("packing.material", std::nullopt, {}, "particle material"));
  s.add(io::string_key("packing.wall_material", std::nullopt, {}, "material of floor and walls"));
  s.add(io::real_key("packing.settle_time", "s", 0.5, 0.0, INFINITY,
                     "simulated settling time (the longest, with packing.rest_speed)"));
  s.add(io::real_key("packing.rest_speed", "m/s", 0.0, 0.0, INFINITY,
                     "the settling ends early once no particle moves faster; 0: it runs its "
                     "settle_time"));
  s.add(io::real_key("packing.settle_min_time", "s", 0.05, 0.0, INFINITY,
                     "the rest test starts after this time (the poured grains start at rest)"));
  s.add(io::real_key("packing.measure_time", "s", 0.1, 0.0, INFINITY,
                     "simulated time of the settled bed over which throughput is measured"));
  s.add(io::int_key("packing.speedup_block_steps", 0, 0, 1000000,
                    "0: off; otherwise the measure phase alternates one thread and the run's "
                    "thread count every this many steps and reports the wall time of each and "
                    "their ratio, measure_thread_speedup (the two measured side by side, so that "
                    "the machine's drift falls on both alike)"));
  s.add(io::real_key("packing.target_bulk_density", "kg/m3", 0.0, 0.0, 1e5,
                     "after settling, scale particle density to this bulk density (0: off)"));
  s.add(io::int_key("packing.max_attempts", 200, 1, 100000,
                    "insertion attempts per particle before it is counted as failed"));
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto root = config.root();
  const auto pk = root.sub("packing");
  const Vec3 box = pk.vec3("box_size");
  const dem::SizeDistribution psd = read_size_distribution(pk);
  const double margin = pk.real("fill_margin");
  if (pk.real("fill_top") <= pk.real("fill_bottom") || pk.real("fill_top") > box.z())
    throw InputError(pk.path_of("fill_top") +
                     " must lie between packing.fill_bottom and the box height");
  if (2 * margin + psd.max_diameter() >= std::min(box.x(), box.y()))
    throw InputError(pk.path_of("fill_margin") + ": the box is too narrow for the particles");

  dem::DemOptions opt = read_dem_options(root);
  opt.domain_min = Vec3(-0.5 * box.x(), -0.5 * box.y(), 0.0);
  opt.domain_max = Vec3(0.5 * box.x(), 0.5 * box.y(), box.z());
  opt.skin = skin_from(root, psd.min_diameter());
  dem::MaterialTable mt = read_materials(root);
  const int pm = material_id(mt, pk, "material");
  const int wm = material_id(mt, pk, "wall_material");
  const double density = mt.material(pm).density_kg_m3;
  dem::DemSystem sys(opt, mt);

  // Floor and side walls.
  const double hx = 0.5 * box.x(), hy = 0.5 * box.y();
  const std::pair<Vec3, Vec3> planes[] = {{Vec3(0, 0, 0), Vec3(0, 0, 1)},
                                          {Vec3(-hx, 0, 0), Vec3(1, 0, 0)},
                                          {Vec3(hx, 0, 0), Vec3(-1, 0, 0)},
                                          {Vec3(0, -hy, 0), Vec3(0, 1, 0)},
                                          {Vec3(0, hy, 0), Vec3(0, -1, 0)}};
  const char* names[] = {"floor", "wall_x_min", "wall_x_max", "wall_y_min", "wall_y_max"};
  for (int k = 0; k < 5; ++k) {
    auto w = std::make_unique<dem::PlaneWall>(planes[k].first, planes[k].second);
    w->set_material(wm);
    w->set_name(names[k]);
    sys.add_wall(std::move(w));
  }

  dem::InsertionRegion region;
  region.lo = Vec3(-hx + margin, -hy + margin, pk.real("fill_bottom"));
  region.hi = Vec3(hx - margin, hy - margin, pk.real("fill_top"));
  const auto t_ins = std::chrono::steady_clock::now();
  const auto packed = dem::pack_spheres(region, psd.diameters_for_count(pk.integer("particles")),
                                        ctx.rng(), static_cast<int>(pk.integer("max_attempts")));
  const double insert_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ins).count();
  sys.particles().reserve(packed.positions.size());
  for (size_t i = 0; i < packed.positions.size(); ++i)
    sys.particles().add(packed.positions[i], Vec3::Zero(), Vec3::Zero(), packed.radii[i], density,
                        pm);
  if (packed.failed > 0)
    rec.warn(std::to_string(packed.failed) + " of " + std::to_string(packed.requested) +
             " particles could not be inserted without overlap (region too small)");
  rec.set("particles_requested", packed.requested);
  rec.set("particles_inserted", static_cast<long long>(packed.positions.size()));
  rec.set("insertion_time_s", insert_s, "s");
  choose_time_step(root, sys, rec);

  const double settle = pk.real("settle_time"), measure = pk.real("measure_time");
  DemDriver driver(sys, ctx, rec, root, settle + measure);
  // Throughput of the settled bed, the figure compared with LIGGGHTS (its second 'Loop time'),
  // measured over the steps this process runs (after a resume, the rest of the phase).
  long long steps0 = 0;
  std::chrono::steady_clock::time_point t0;
  double cpu0 = 0;
  // The thread speed-up measured side by side: blocks of steps at one thread and at the run's
  // thread count in turn, each block's wall time added to its count's sum.
  const long long block = pk.integer("speedup_block_steps");
  const int run_threads = omp_get_max_threads();
  const bool alternate = block > 0 && run_threads > 1;
  struct Alternation {
    bool one_thread = false;
    long long steps_in_block = 0, steps[2] = {0, 0};
    double wall[2] = {0, 0};
    std::chrono::steady_clock::time_point block_start;
  } alt;
  Phase measuring{"measure", measure};
  measuring.start = [&](bool) {
    steps0 = sys.step_count();
    t0 = std::chrono::steady_clock::now();
    cpu0 = process_cpu_seconds();
    alt.block_start = t0;
  };
  if (alternate)
    measuring.each_step = [&] {
      if (++alt.steps_in_block < block) return;
      const auto now = std::chrono::steady_clock::now();
      const int k = alt.one_thread ? 0 : 1;
      alt.wall[k] += std::chrono::duration<double>(now - alt.block_start).count();
      alt.steps[k] += alt.steps_in_block;
      alt.steps_in_block = 0;
      alt.one_thread = !alt.one_thread;
      omp_set_num_threads(alt.one_thread ? 1 : run_threads);
      alt.block_start = std::chrono::steady_clock::now();
    };
  measuring.end = [&](double) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = process_cpu_seconds() - cpu0;
    const long long measured_steps = sys.step_count() - steps0;
    rec.set("measure_steps", measured_steps);
    rec.set("measure_wall_time_s", wall, "s");
    rec.set("measure_cpu_time_s", cpu, "s");
    if (wall > 0 && measured_steps > 0) {
      rec.set("settled_particle_steps_per_s",
              static_cast<double>(sys.particles().size()) * measured_steps / wall, "1/s");
      // Per core-second of CPU: robust to other load on the machine (all threads summed).
      rec.set("settled_particle_steps_per_cpu_s",
              static_cast<double>(sys.particles().size()) * measured_steps / cpu, "1/s");
    }
    if (alternate) {
      omp_set_num_threads(run_threads);
      // Whole blocks only: a last, partial block is left out of both sums.
      rec.set("measure_speedup_threads", run_threads);
      rec.set("measure_one_thread_steps", alt.steps[0]);
      rec.set("measure_one_thread_wall_time_s", alt.wall[0], "s");
      rec.set("measure_threads_steps", alt.steps[1]);
      rec.set("measure_threads_wall_time_s", alt.wall[1], "s");
      if (alt.steps[0] > 0 && alt.steps[1] > 0)
        rec.set("measure_thread_speedup",
                (alt.wall[0] / alt.steps[0]) / (alt.wall[1] / alt.steps[1]), "-");
      else
        rec.warn(
            "packing.speedup_block_steps: the measure phase ran fewer than two blocks; no "
            "thread speed-up measured");
    }
  };
  const double rest = pk.real("rest_speed");
  Phase settling{"settle", settle, [&] {
                   if (!(rest > 0) || sys.time() <= pk.real("settle_min_time")) return false;
                   return sys.max_speed() < rest;
                 }};
  settling.end = [&](double elapsed) { rec.set("settle_time_s", elapsed, "s"); };
  driver.run_phases({settling, measuring});

  // Bed: height from the mean top of the highest 2 % of particles; packing fraction below it.
  const auto& p = sys.particles();
  std::vector<double> tops(p.size());
  double solid = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    tops[i] = p.position[i].z() + p.radius[i];
    solid += 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
  }
  std::sort(tops.begin(), tops.end(), std::greater<>());
  const size_t ntop = std::max<size_t>(1, tops.size() / 50);
  double h = 0;
  for (size_t i = 0; i < ntop; ++i) h += tops[i];
  h /= ntop;
  const double bed_volume = box.x() * box.y() * h;
  const double bulk_density = p.total_mass() / bed_volume;
  rec.set("bed_height_m", h, "m");
  rec.set("packing_fraction", solid / bed_volume, "-");
  rec.set("bulk_density_kg_m3", bulk_density, "kg/m3");
  rec.set("coordination_number", sys.coordination_number(), "-");
  const auto e = sys.energy();
  rec.set("kinetic_energy_J", e.kinetic, "J");
  const double target = pk.real("target_bulk_density");
  if (target > 0) {
    // Density scaling (seed 001): the settled geometry stays, particle density is scaled so that
    // the bed carries the target bulk weight.
    const double factor = target / bulk_density;
    sys.particles().scale_density(factor);
    rec.set("density_scale_factor", factor, "-");
    rec.set("scaled_bulk_density_kg_m3", sys.particles().total_mass() / bed_volume, "kg/m3");
  }
  driver.finish();
}

}  // namespace

SceneDefinition packing_scene() {
  return {"packing", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
