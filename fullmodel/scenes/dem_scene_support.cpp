#include "dem_scene_support.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "fullmodel/dem/dem_checkpoint.hpp"
#include "fullmodel/fem/newton_solver.hpp"

namespace beltlab::fullmodel {

using io::bool_key;
using io::int_key;
using io::real_key;
using io::string_key;
using io::string_list_key;
using io::vec3_key;

void declare_dem_keys(io::SceneSchema& s) {
  const double inf = INFINITY;
  s.describe_section("dem", "DEM solver settings");
  s.add(real_key("dem.dt", "s", 0.0, 0.0, 1.0,
                 "time step; 0: automatic, min(dem.rayleigh_fraction dt_R, t_contact/20)"));
  s.add(real_key("dem.rayleigh_fraction", "-", 0.1, 0.0, 1.0,
                 "automatic dt as a fraction of the Rayleigh time", false));
  s.add(real_key("dem.impact_speed", "m/s", 1.0, 0.0, 1e3,
                 "largest expected impact speed (Hertz contact time for the time-step check)",
                 false));
  s.add(real_key("dem.skin", "m", 0.0, 0.0, inf,
                 "neighbour-list skin; 0: 0.2 x the smallest particle diameter"));
  s.add(vec3_key("dem.gravity", "m/s2", std::vector<double>{0, 0, -9.81}, "gravity vector"));
  s.add(string_key("dem.contact.normal", std::string("hertz"),
                   dem::model_names(dem::normal_models()), "normal slot of the contact law"));
  s.add(string_key("dem.contact.damping", std::string("restitution"),
                   dem::model_names(dem::damping_models()), "damping slot of the contact law"));
  s.add(string_key("dem.contact.tangential", std::string("history"),
                   dem::model_names(dem::tangential_models()),
                   "tangential slot of the contact law"));
  s.add(string_key("dem.contact.rolling", std::string("epsd2"),
                   dem::model_names(dem::rolling_models()), "rolling slot of the contact law"));
  s.add(int_key("dem.reorder_every", 10, 0, 1000000,
                "pair list rebuilds between spatial reorders of the particles (0: never)"));
  s.add(int_key("dem.guard_every", 1000, 1, 1000000000,
                "steps between state checks (NaN/Inf, overlap blow-up)"));
  s.add(real_key("dem.max_overlap_ratio", "-", 0.2, 0.0, 1.0,
                 "overlap / R* at which the run stops as a blow-up", false));
  s.add(real_key("dem.max_lost_fraction", "-", 0.05, 0.0, 1.0,
                 "share of the particles outside the domain at which the run stops (lost "
                 "particles); 1: never"));
  s.add(string_key("dem.failure_state", std::string("dem_failure_state.csv"), {},
                   "file the particle state is saved to when the run stops unstable (CSV; "
                   "empty: none)"));

  s.describe_section("materials", "materials by name: [materials.NAME]");
  s.add(
      real_key("materials.*.density", "kg/m3", std::nullopt, 0.0, 1e5, "particle density", false));
  s.add(real_key("materials.*.youngs_modulus", "Pa", std::nullopt, 0.0, 1e13, "Young's modulus E",
                 false));
  s.add(real_key("materials.*.poisson_ratio", "-", 0.3, 0.0, 0.5, "Poisson's ratio", true, false));
  s.add(string_key("materials.*.source", std::string(), {},
                   "the material file it was taken from (the scene's material_files; "
                   "set when the scene is read)"));

  s.describe_section("pairs[]", "interaction of two materials: [[pairs]] blocks");
  s.add(string_list_key("pairs[].materials", std::nullopt, "the two materials' names", 2));
  s.add(real_key("pairs[].restitution", "-", std::nullopt, 0.0, 1.0,
                 "normal coefficient of restitution e", false, true));
  s.add(real_key("pairs[].friction", "-", std::nullopt, 0.0, 10.0, "sliding friction mu_s"));
  s.add(real_key("pairs[].rolling_friction", "-", 0.0, 0.0, 10.0,
                 "rolling friction mu_r (torque cap mu_r R* Fn)"));
  s.add(real_key("pairs[].rolling_damping", "-", 0.3, 0.0, 1.0,
                 "rolling viscous damping ratio eta_r (epsd only)"));
  s.add(real_key("pairs[].normal_stiffness", "N/m", 0.0, 0.0, inf, "kn (hooke normal law only)"));
  s.add(real_key("pairs[].tangential_stiffness_ratio", "-", 2.0 / 7.0, 0.0, 10.0,
                 "kt/kn (hooke normal law only)", false));
  s.add(string_key("pairs[].source", std::string(), {},
                   "the material file it was taken from (set when the scene is read)"));

  s.describe_section("output", "sampling of time series and VTK frames");
  s.add(int_key("output.series_every", 0, 0, 1000000000,
                "steps between time-series samples; 0: about 1000 samples per run"));
  s.add(int_key("output.vtk_every", 0, 0, 1000000000,
                "steps between VTK frames (with --vtk); 0: about 100 frames per run"));
}

void declare_wall_keys(io::SceneSchema& s) {
  s.describe_section("walls", "explicit walls");
  s.add(vec3_key("walls.planes[].point", "m", std::nullopt, "a point of the plane"));
  s.add(vec3_key("walls.planes[].normal", "-", std::nullopt, "normal, towards the particles"));
  s.add(vec3_key("walls.planes[].velocity", "m/s", std::vector<double>{0, 0, 0}, "translation"));
  s.add(string_key("walls.planes[].material", std::nullopt, {}, "material name"));
  s.add(string_key("walls.cylinders[].kind", std::string("roll"), {"roll", "tube"},
                   "roll: solid; tube: zero-thickness shell"));
  s.add(vec3_key("walls.cylinders[].base", "m", std::nullopt, "centre of the first end"));
  s.add(vec3_key("walls.cylinders[].axis", "-", std::nullopt, "axis direction"));
  s.add(real_key("walls.cylinders[].radius", "m", std::nullopt, 0.0, INFINITY, "radius", false));
  s.add(real_key("walls.cylinders[].length", "m", std::nullopt, 0.0, INFINITY, "length", false));
  s.add(real_key("walls.cylinders[].spin", "rad/s", 0.0, -INFINITY, INFINITY,
                 "angular velocity about the axis"));
  s.add(string_key("walls.cylinders[].material", std::nullopt, {}, "material name"));
}

void declare_periodic_cell_keys(io::SceneSchema& s, const std::string& section, double cell_size,
                                long long particles, long long min_particles,
                                const std::string& particles_doc) {
  const double inf = INFINITY;
  s.add(real_key(section + ".cell_size", "m", cell_size, 0.0, inf,
                 "side of the periodic cell in x and y (at least 4 largest diameters)", false));
  s.add(int_key(section + ".particles", particles, min_particles, 100000000, particles_doc));
  s.add(io::real_list_key(section + ".diameters", "m", std::vector<double>{0.004}, 0.0, inf,
                          "size classes (diameters)"));
  s.add(io::real_list_key(section + ".mass_fractions", "-", std::vector<double>{1.0}, 0.0, 1.0,
                          "mass fraction of each size class (sum 1)"));
  s.add(string_key(section + ".material", std::nullopt, {}, "particle material"));
}

dem::MaterialTable read_materials(const io::SceneConfig::View& root) {
  dem::MaterialTable t;
  for (const auto& name : root.names("materials")) {
    const auto m = root.sub("materials").sub(name);
    t.add_material({name, m.real("density"), m.real("youngs_modulus"), m.real("poisson_ratio")});
  }
  if (t.size() == 0) throw InputError("the scene defines no [materials.NAME] table");
  for (const auto& p : root.list("pairs")) {
    const auto names = p.string_list("materials");
    const int a = t.id_of(names[0]), b = t.id_of(names[1]);
    for (int k = 0; k < 2; ++k)
      if ((k == 0 ? a : b) < 0)
        throw InputError(p.path_of("materials") + ": unknown material '" + names[k] + "'");
    dem::PairProperties pp;
    pp.restitution = p.real("restitution");
    pp.friction = p.real("friction");
    pp.rolling_friction = p.real("rolling_friction");
    pp.rolling_damping = p.real("rolling_damping");
    pp.normal_stiffness_N_m = p.real("normal_stiffness");
    pp.tangential_stiffness_ratio = p.real("tangential_stiffness_ratio");
    if (t.has_pair(a, b))
      throw InputError(p.path_of("materials") + ": pair '" + names[0] + "'/'" + names[1] +
                       "' given twice");
    t.set_pair(a, b, pp);
  }
  return t;
}

int material_id(const dem::MaterialTable& table, const io::SceneConfig::View& view,
                const std::string& key) {
  const int id = table.id_of(view.string(key));
  if (id < 0)
    throw InputError(view.path_of(key) + ": unknown material '" + view.string(key) +
                     "'; define it as [materials." + view.string(key) + "]");
  return id;
}

dem::SizeDistribution read_size_distribution(const io::SceneConfig::View& view) {
  const auto diameters = view.real_list("diameters");
  const auto fractions = view.real_list("mass_fractions");
  if (diameters.size() != fractions.size())
    throw InputError(view.path_of("mass_fractions") + ": " + std::to_string(fractions.size()) +
                     " values for " + std::to_string(diameters.size()) + " diameters");
  std::vector<dem::SizeClass> classes;
  for (size_t k = 0; k < diameters.size(); ++k) classes.push_back({diameters[k], fractions[k]});
  return dem::SizeDistribution(classes);
}

dem::DemOptions read_dem_options(const io::SceneConfig::View& root) {
  const auto d = root.sub("dem");
  const auto c = d.sub("contact");
  dem::DemOptions o;
  o.gravity = d.vec3("gravity");
  o.law = dem::ContactLawSpec::from_names(c.string("normal"), c.string("damping"),
                                          c.string("tangential"), c.string("rolling"));
  o.reorder_every = static_cast<int>(d.integer("reorder_every"));
  o.guard_every = static_cast<int>(d.integer("guard_every"));
  o.max_overlap_ratio = d.real("max_overlap_ratio");
  o.max_lost_fraction = d.real("max_lost_fraction");
  return o;
}

double skin_from(const io::SceneConfig::View& root, double min_diameter) {
  const double s = root.sub("dem").real("skin");
  return s > 0 ? s : 0.2 * min_diameter;
}

void add_explicit_walls(const io::SceneConfig::View& root, dem::DemSystem& system) {
  auto mat = [&](const io::SceneConfig::View& w) {
    return material_id(system.materials(), w, "material");
  };
  int k = 0;
  for (const auto& w : root.sub("walls").list("planes")) {
    auto p =
        std::make_unique<dem::PlaneWall>(w.vec3("point"), w.vec3("normal"), w.vec3("velocity"));
    p->set_material(mat(w));
    p->set_name("plane" + std::to_string(k++));
    system.add_wall(std::move(p));
  }
  k = 0;
  for (const auto& w : root.sub("walls").list("cylinders")) {
    auto c = std::make_unique<dem::CylinderWall>(
        w.string("kind") == "roll" ? dem::CylinderWall::Kind::Solid : dem::CylinderWall::Kind::Tube,
        w.vec3("base"), w.vec3("axis"), w.real("radius"), w.real("length"));
    c->set_spin(w.real("spin"));
    c->set_material(mat(w));
    c->set_name("cylinder" + std::to_string(k++));
    system.add_wall(std::move(c));
  }
}

std::string save_dem_state(const dem::DemSystem& system, const std::string& path,
                           const std::string& why) {
  if (path.empty()) return "; no state saved (dem.failure_state is empty)";
  const std::filesystem::path file = std::filesystem::absolute(path);
  std::ostringstream f;
  const auto& p = system.particles();
  f << "# beltlab DEM state at step " << system.step_count() << ", t = " << system.time()
    << " s: " << why.substr(0, why.find('.')) << "\n"
    << "# id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,radius_m,material\n";
  f.precision(17);
  for (size_t i = 0; i < p.size(); ++i) {
    f << p.id[i];
    for (const Vec3* v : {&p.position[i], &p.velocity[i], &p.omega[i]})
      f << "," << v->x() << "," << v->y() << "," << v->z();
    f << "," << p.radius[i] << "," << p.material[i] << "\n";
  }
  try {
    write_file_atomically(file, f.str());
  } catch (const OutputError& e) {
    return "; the state could not be saved: " + std::string(e.what());
  }
  return "; DEM state (" + std::to_string(p.size()) + " particles) saved to " + file.string();
}

void choose_time_step(const io::SceneConfig::View& root, dem::DemSystem& system,
                      io::RunRecord& record) {
  const auto d = root.sub("dem");
  const auto rep = dem::time_step_report(system, d.real("dt"), d.real("impact_speed"),
                                         d.real("rayleigh_fraction"));
  if (!(rep.dt_s > 0))
    throw InputError(
        "dem.dt: cannot choose a time step automatically without particles; set dem.dt");
  // A given step beyond the stop limits would blow up (or give wrong contacts): refused before
  // the first step, with the initial state saved like any other stop.
  if (!rep.too_large.empty())
    throw InstabilityError(rep.too_large +
                           save_dem_state(system, d.string("failure_state"), rep.too_large));
  system.set_dt(rep.dt_s);
  record.stats.dt_s = rep.dt_s;
  record.set("dt_s", rep.dt_s, "s");
  record.set("dt_criterion", rep.criterion);
  if (std::isfinite(rep.rayleigh_s)) {
    record.set("dt_rayleigh_s", rep.rayleigh_s, "s");
    record.set("dt_hertz_s", rep.hertz_s, "s");
    record.set("dt_fraction_rayleigh", rep.fraction_rayleigh, "-");
    record.set("dt_fraction_hertz", rep.fraction_hertz, "-");
  }
  for (const auto& w : rep.warnings) record.warn(w);
}

DemDriver::DemDriver(dem::DemSystem& system, RunContext& context, io::RunRecord& record,
                     const io::SceneConfig::View& root, double planned_time_s)
    : s_(system),
      ctx_(context),
      rec_(record),
      planned_(planned_time_s),
      t_start_(system.time()),
      failure_state_(root.sub("dem").string("failure_state")) {
  const auto o = root.sub("output");
  const double dt = system.options().dt;
  const long long planned_steps = std::max(1LL, static_cast<long long>(planned_time_s / dt));
  series_every_ = o.integer("series_every") > 0 ? o.integer("series_every")
                                                : std::max(1LL, planned_steps / 1000);
  vtk_every_ = context.options().vtk_every > 0 ? context.options().vtk_every
               : o.integer("vtk_every") > 0    ? o.integer("vtk_every")
                                               : std::max(1LL, planned_steps / 100);
  series_ = &rec_.add_series("dem",
                             {"time", "kinetic_energy", "rotational_energy", "potential_energy",
                              "elastic_energy", "max_speed", "contacts"},
                             {"s", "J", "J", "J", "J", "m/s", "-"});
}

void DemDriver::sample() {
  const auto e = s_.motion_energy();
  series_->append({s_.time(), e.kinetic, e.rotational, e.potential, s_.elastic_energy_after_step(),
                   s_.max_speed(), static_cast<double>(s_.neighbour_stats().contacts)});
}

void DemDriver::write_vtk_frame() {
  auto* vtk = ctx_.vtk();
  if (!vtk) return;
  const auto& p = s_.particles();
  io::PolyData d;
  d.points = p.position;
  d.points_as_vertices = true;
  d.add_scalar("radius", p.radius);
  d.add_vectors("velocity", p.velocity);
  d.add_vectors("angular_velocity", p.omega);
  d.add_scalar("material", std::vector<double>(p.material.begin(), p.material.end()));
  d.add_scalar("id", std::vector<double>(p.id.begin(), p.id.end()));
  vtk->write("particles", s_.time(), d);
  if (s_.wall_count() > 0) {
    io::PolyData w;
    const double extent = 0.5 * (s_.options().domain_max - s_.options().domain_min).norm();
    for (int i = 0; i < s_.wall_count(); ++i) s_.wall(i).append_geometry(w, extent);
    vtk->write("walls", s_.time(), w);
  }
}

double DemDriver::run(const std::string& phase, double duration_s,
                      const std::function<bool()>& stop) {
  return advance(Phase(phase, duration_s, stop), -1, 0, s_.time());
}

void DemDriver::rethrow_with_state(const InstabilityError& e) const {
  std::string msg = e.what();
  if (!msg.empty() && msg.back() == '.') msg.pop_back();  // the note follows after "; "
  msg += save_dem_state(s_, failure_state_, e.what());
  if (const auto* nf = dynamic_cast<const fem::NewtonFailure*>(&e))
    throw fem::NewtonFailure(msg, nf->report());
  throw InstabilityError(msg);
}

double DemDriver::advance(const Phase& ph, int phase_index, long long first, double phase_start_s) {
  try {
    return advance_unguarded(ph, phase_index, first, phase_start_s);
  } catch (const InstabilityError& e) {
    rethrow_with_state(e);
  }
}

double DemDriver::advance_unguarded(const Phase& ph, int phase_index, long long first,
                                    double phase_start_s) {
  const double t0 = s_.time();
  const long long steps = std::llround(ph.duration_s / s_.options().dt);
  auto& checkpoints = ctx_.checkpoints();
  for (long long k = first; k < steps; ++k) {
    // A step that ends on a sample of the time series sums the contacts' elastic energy in its
    // force evaluation: no pass over every contact of its own.
    if ((s_.step_count() + 1) % series_every_ == 0) s_.request_elastic_energy();
    s_.step();
    const long long n = s_.step_count();
    if (n % series_every_ == 0) sample();
    if (n % vtk_every_ == 0) write_vtk_frame();
    if (ph.each_step) ph.each_step();
    if (k % 100 == 0) {
      std::ostringstream os;
      os.precision(3);
      os << ph.name << " t=" << s_.time() << " s";
      ctx_.progress().update(std::min(1.0, (s_.time() - t_start_) / planned_), os.str());
      if (ph.stop && ph.stop()) break;
    }
    // After the whole step (and the scene's per-step action): the state the next step reads.
    // Steps of a phase without restart files are safe points for a stop all the same.
    if (phase_index < 0) {
      checkpoints.stop_point(n, s_.time());
    } else if (checkpoints.due(n)) {
      std::ostringstream state;
      dem::DemCheckpoint::save(s_, state);
      checkpoints.write({phase_index, k + 1, phase_start_s}, rec_, ctx_.rng(), state.str(), n,
                        s_.time());
    }
  }
  return s_.time() - t0;
}

void DemDriver::run_phases(const std::vector<Phase>& phases, bool restart_files) {
  if (!restart_files) {
    for (const Phase& ph : phases) {
      const double start = s_.time();
      if (ph.start) ph.start(false);
      advance(ph, -1, 0, start);
      if (ph.end) ph.end(s_.time() - start);
    }
    return;
  }
  PhaseSolver solver;
  solver.load = [this](const std::string& bytes) {
    std::istringstream state(bytes);
    dem::DemCheckpoint::load(s_, state);
  };
  solver.advance = [this](const Phase& ph, int i, long long first, double start) {
    advance(ph, i, first, start);
  };
  solver.time = [this] { return s_.time(); };
  run_phase_sequence(phases, solver, ctx_.checkpoints(), ctx_.rng(), rec_);
}

void DemDriver::finish() {
  try {
    s_.check_state();
  } catch (const InstabilityError& e) {
    rethrow_with_state(e);
  }
  sample();
  const auto& p = s_.particles();
  const size_t n = p.size();
  auto vec_field = [&](const std::string& name, const std::vector<Vec3>& v, const char* unit) {
    io::Field f{"final/particles/" + name, n, 3, {}, unit};
    f.data.reserve(3 * n);
    for (const auto& x : v) f.data.insert(f.data.end(), {x.x(), x.y(), x.z()});
    rec_.fields.push_back(std::move(f));
  };
  vec_field("position", p.position, "m");
  vec_field("velocity", p.velocity, "m/s");
  vec_field("angular_velocity", p.omega, "rad/s");
  rec_.fields.push_back({"final/particles/radius", n, 1, p.radius, "m"});
  rec_.fields.push_back({"final/particles/mass", n, 1, p.mass, "kg"});
  rec_.fields.push_back({"final/particles/material", n, 1,
                         std::vector<double>(p.material.begin(), p.material.end()), "-"});
  rec_.fields.push_back(
      {"final/particles/id", n, 1, std::vector<double>(p.id.begin(), p.id.end()), "-"});
  rec_.stats.steps = s_.step_count();
  rec_.stats.particles = static_cast<long long>(n);
  const auto ns = s_.neighbour_stats();
  rec_.set("neighbour_rebuilds", ns.rebuilds);
  rec_.set("wall_list_rebuilds", ns.wall_rebuilds);
  rec_.set("lost_particles", s_.particles_outside_domain());
  rec_.set("memory_bytes_per_particle", n ? static_cast<double>(s_.memory_bytes()) / n : 0.0, "B");
  write_vtk_frame();
}

}  // namespace beltlab::fullmodel
