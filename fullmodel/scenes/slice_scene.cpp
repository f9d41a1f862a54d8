#include "slice_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/coupling/surface_transfer.hpp"
#include "fullmodel/dem/mesh_wall.hpp"
#include "fullmodel/fem/belt_surface.hpp"
#include "fullmodel/io/run_reader.hpp"
#include "profile_peak.hpp"
#include "scene_registry.hpp"
#include "trough_bulk.hpp"
#include "trough_rig.hpp"

namespace beltlab::fullmodel::scenes {

std::string SliceScene::summary() const {
  return "Seed 001 figs. 4-8: a slice of bulk between frictionless walls moving with it, carried "
         "at belt speed over the stationary belt deflection of a trough (or trough_empty) run "
         "read from its HDF5 file (a rigid mesh wall, no FEM), from one idler station to the "
         "next; the summed x contact force on the belt against t_norm = position / lT, its peak "
         "and the peak's position, its mean and the bulk flexure resistance it implies.";
}

void SliceScene::declare_results(io::ResultSchema& r) const {
  r.add("fx_peak_N", "N", "peak of the slice's x contact force on the belt over the span");
  r.add("fx_peak_t_norm", "-", "position of the peak, t_norm = position / lT");
  r.add("fx_mean_N", "N", "mean x contact force over the span");
  r.add("bulk_flexure_resistance_N", "N",
        "bulk flexure resistance per idler spacing the slice implies");
  r.add("bulk_flexure_resistance_energy_N", "N", "the same from the slice's dissipated energy");
  r.add("hettler_bulk_flexure_resistance_N", "N",
        "Hettler's eq. (4), bulk share by DIN 22101, at the stored trough's point");
  r.add("bulk_weight_N_per_m", "N/m", "the slice's bulk weight per length of belt");
}

void SliceScene::declare_keys(io::SceneSchema& s) const {
  declare_dem_keys(s);
  declare_trough_bulk_keys(s, {0.005, 0.01, 0.015, 0.02}, {0.1, 0.2, 0.3, 0.4},
                           "the bulk in the slice (seed 001: Hettler's grit, 5 ... 20 mm, fines "
                           "lumped into the smallest class)");
  s.describe_section("slice", "the slice and the belt it runs over (seed 001 section 2.2)");
  s.add(io::string_key("slice.belt_file", std::string("out/trough.h5"), {},
                       "HDF5 results of a trough run (its window-mean belt, "
                       "/fields/stationary/belt/control_points) or of a trough_empty run (its "
                       "final belt, /fields/final/belt/control_points); belt speed, rig and "
                       "mesh are those stored in it"));
  s.add(io::real_key("slice.width", "m", 0.05, 0.0, 1.0,
                     "slice length along x between the two walls (seed 001: 50 mm)", false));
  s.add(io::string_key("slice.wall_material", std::string("wall"), {},
                       "material of the two walls; its pair with bulk.material must be "
                       "frictionless (friction = rolling_friction = 0)"));
  s.add(io::real_key("slice.run_in", "m", 0.25, 0.0, 100.0,
                     "travel at belt speed before t_norm = 0 (the slice starts this far before "
                     "the idler station that begins the measured span)"));
  s.add(io::real_key("slice.settle_time", "s", 0.3, 0.0, 1e4,
                     "longest settling of the inserted bulk at rest on the belt (ends early "
                     "below slice.rest_speed)",
                     false));
  s.add(io::real_key("slice.rest_speed", "m/s", 0.05, 0.0, 1e3,
                     "settling ends when no particle moves faster (after 0.05 s)", false));
  s.add(io::string_key("slice.wall_speed", std::string("belt_speed"),
                       {"belt_speed", "belt_surface"},
                       "x speed of the walls (and of the bulk when it is set moving): belt_speed, "
                       "v throughout (seed 001's walls); belt_surface, the x speed of the belt's "
                       "top cover under the slice's centre line, v / (1 + s^2) with s its "
                       "longitudinal slope (the mesh wall's surface velocity projected on the "
                       "face), so that walls and belt move alike there (docs/scenes.md)"));
  s.add(io::int_key("slice.bins", 100, 1, 100000,
                    "bins over one idler spacing (t_norm 0 ... 1) in which Fx is averaged"));
}

namespace {

/// The Fx peak's runner-up lies at least this far from it in t_norm (a quarter span), and a
/// margin below kPeakMarginWarning raises a warning (the results' section below).
constexpr double kPeakSeparation = 0.25;
constexpr double kPeakMarginWarning = 0.25;

/// The belt of a trough or trough_empty run: its stored inputs and the configuration (control
/// points, then the period) of its stationary deflection.
struct StoredBelt {
  io::RunRecord record;
  std::shared_ptr<const io::SceneConfig> config;  // its inputs, validated
  std::string field;
  Eigen::VectorXd x;
};

StoredBelt read_belt_file(const std::string& file, const std::string& key) {
  const std::string what = key + " = '" + file + "'";
  const std::string how =
      "; make one with `beltlab run data/scenes/trough.toml --out FILE` (the loaded belt's "
      "stationary deflection) or, cheaper, `beltlab run data/scenes/trough_empty.toml --set "
      "belt.speed=V --out FILE` (docs/scenes.md, `slice`)";
  if (!std::filesystem::is_regular_file(file)) throw InputError(what + ": no such file" + how);
  StoredBelt b;
  try {
    b.record = io::read_hdf5(file);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  const std::string& scene = b.record.scene;
  if (scene != "trough" && scene != "trough_empty")
    throw InputError(what + ": results of scene '" + scene +
                     "'; allowed: a trough or trough_empty run" + how);
  if (b.record.inputs.empty())
    throw InputError(what + ": the file holds no inputs/scene_toml (its rig and mesh)" + how);
  try {
    b.config = config_of(b.record);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  // A trough run's belt moves under the bulk: its stationary shape is the window mean. A
  // trough_empty run is static: its final shape is its stationary one.
  b.field = scene == "trough" ? "stationary/belt/control_points" : "final/belt/control_points";
  const std::string period_key = scene == "trough" ? "stationary_period_m" : "period_m";
  const io::Field* f = nullptr;
  for (const auto& fl : b.record.fields)
    if (fl.path == b.field) f = &fl;
  if (!f || f->cols != 3 || f->data.size() != 3 * f->rows)
    throw InputError(
        what + ": no field /fields/" + b.field + " (rows x 3)" +
        (scene == "trough" ? " (a trough run writes it when run.measure_time > 0)" : "") + how);
  if (!b.config->root().sub("trough").boolean("periodic"))
    throw InputError(what +
                     ": its belt has trough.periodic = false; the slice runs over the "
                     "periodic rig (seed 001), whose images carry the belt past its ends");
  if (!b.record.results.get(period_key))
    throw InputError(what + ": no result " + period_key + " (the periodic belt's period)");
  b.x.resize(static_cast<Eigen::Index>(f->data.size()) + 1);
  for (size_t i = 0; i < f->data.size(); ++i) b.x[static_cast<Eigen::Index>(i)] = f->data[i];
  b.x[b.x.size() - 1] = b.record.real(period_key);
  return b;
}

/// Per-bin sums of the forces sampled after each step.
struct Bin {
  double fx = 0, fx2 = 0, fz = 0, fw = 0;
  long long n = 0;
};

/// What the transport carries from step to step: sums over the span, the energy budget's
/// marks, the steps (one trivially copyable value, bound as such in restart files).
struct TransportSums {
  Bin span;  // every step with t_norm in [0, 1]
  double px0 = 0, impulse = 0, impulse_scale = 0;
  bool in_span = false, span_done = false;
  double energy_start = 0, energy_end = 0, work_in = 0;
  long long steps = 0;
};

}  // namespace

void SliceScene::run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) const {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  const auto sl = root.sub("slice");
  const std::string belt_file = sl.string("belt_file");
  const StoredBelt stored = read_belt_file(belt_file, sl.path_of("belt_file"));
  const auto sroot = stored.config->root();
  const Vec3 g = root.sub("dem").vec3("gravity");
  if ((sroot.sub("loads").vec3("gravity") - g).norm() > 1e-12 * (1 + g.norm()))
    throw InputError("dem.gravity differs from loads.gravity of " + sl.path_of("belt_file") +
                     " = '" + belt_file +
                     "': the belt deflected under the gravity of that run; "
                     "allowed: the same vector");
  const double v = sroot.sub("belt").real("speed");
  if (!(v > 0))
    throw InputError(sl.path_of("belt_file") + " = '" + belt_file +
                     "': its run has belt.speed = " + std::to_string(v) +
                     " m/s; the slice runs at the speed its deflection was computed for (seed "
                     "001 section 2.2); allowed > 0 (rerun it with --set belt.speed=V)");

  // The belt: the rig's mesh rebuilt from the stored inputs (trough_rig.hpp) with the stored
  // control points; a rigid triangle mesh wall at the top cover. No BeltModel, no solve.
  const fem::BeltMesh mesh(trough_strip_spec(sroot));
  if (stored.x.size() != mesh.dofs())
    throw InputError(sl.path_of("belt_file") + " = '" + belt_file + "': /fields/" + stored.field +
                     " has " + std::to_string((stored.x.size() - 1) / 3) +
                     " control points, its stored mesh " + std::to_string(mesh.control_points()));
  const Eigen::VectorXd& x = stored.x;
  const double P = mesh.period(x);
  const double B = sroot.sub("belt").real("width");
  const double lT = sroot.sub("trough").real("idler_spacing");
  const int nst = static_cast<int>(sroot.sub("trough").integer("stations"));
  // The measured span ends at the station the trough scene measures (TroughRig::measured); the
  // periodic rig's stations sit at k lT once the pretension is on (unstretched_period), to
  // within the stretch about the held point (about 1 mm at 10 kN).
  const int measured = std::min(nst / 2, nst - 2);
  const double x_b = measured * lT, x_a = x_b - lT;

  dem::MaterialTable mt = read_materials(root);
  // The conveyor: the stored trough's, with the slice's own bulk load (conveyor/design_keys.hpp).
  const conveyor::ConveyorDesign design =
      conveyor::read_design(config, conveyor::read_design(*stored.config));
  const TroughBulk tb = read_trough_bulk(root, design, mt, rec);
  const dem::SizeDistribution psd = tb.size_distribution();
  const double dmax = psd.max_diameter();
  const int wm = material_id(mt, sl, "wall_material");
  if (!mt.has_pair(tb.particle_material, wm) ||
      mt.properties(tb.particle_material, wm).friction != 0.0 ||
      mt.properties(tb.particle_material, wm).rolling_friction != 0.0)
    throw InputError(sl.path_of("wall_material") + " = '" + sl.string("wall_material") +
                     "': the slice's walls are frictionless (seed 001 section 2.2); give the "
                     "pair with bulk.material friction = 0 and rolling_friction = 0 in [[pairs]]");

  const double w = sl.real("width"), run_in = sl.real("run_in");
  if (w < 2 * dmax)
    throw InputError(sl.path_of("width") + " = " + std::to_string(w) +
                     " m: the slice must hold two of the largest particles side by side; "
                     "allowed at least 2 x the largest bulk.diameters (" +
                     std::to_string(2 * dmax) + " m)");
  const double x0 = x_a - run_in;  // the slice centre at the start
  // Images of the periodic belt carry it past its ends (coupling/surface_transfer.hpp): far
  // enough for the whole travel, less than a period.
  const double reach = std::max(-(x0 - 0.5 * w), x_b + 0.5 * w - P) + 2 * dmax;
  if (reach >= P)
    throw InputError(sl.path_of("run_in") + " = " + std::to_string(run_in) +
                     " m: the travel would leave the belt's period and its images; allowed at "
                     "most " +
                     std::to_string(P - lT - 0.5 * w - 2 * dmax) + " m");
  const fem::BeltSurface surface(mesh);
  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * sroot.sub("belt").real("thickness");
  to.period_x_m = P;
  to.image_margin_m = std::max(reach, 2 * dmax);
  const coupling::SurfaceTransfer transfer(surface, x, to);
  std::vector<Vec3> nodes, node_v;
  transfer.dem_nodes(x, Eigen::VectorXd::Zero(x.size()), nodes, node_v);
  double zmin = INFINITY, zmax = -INFINITY, zmin_start = INFINITY;
  for (const auto& p : nodes) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
    if (std::abs(p.x() - x0) < 0.5 * w + dmax) zmin_start = std::min(zmin_start, p.z());
  }
  // The surface the particles meet, rebuilt: the same sampling as /fields/final/belt/nodes.
  {
    io::Field f{"slice/belt/nodes", 0, 3, {}, "m"};
    for (const auto& p : surface.positions(x)) {
      f.data.insert(f.data.end(), {p.x(), p.y(), p.z()});
      ++f.rows;
    }
    rec.fields.push_back(std::move(f));
  }

  dem::DemOptions opt = read_dem_options(root);
  const double height = trough_insertion_height(tb);
  opt.periodic = {false, false, false};
  opt.domain_min = Vec3(x0 - w - 0.1, -0.5 * B - 0.2, zmin - 0.3);
  opt.domain_max =
      Vec3(x_b + w + 0.1, 0.5 * B + 0.2, std::max(zmax, zmin_start + 0.5 * dmax + height) + 0.2);
  opt.skin = skin_from(root, psd.min_diameter());
  dem::DemSystem bulk(opt, mt);
  auto belt = std::make_unique<dem::MeshWall>(nodes, transfer.triangles());
  belt->set_material(tb.belt_material);
  belt->set_name("belt");
  const int wb = bulk.add_wall(std::move(belt));
  // Seed 001 section 2.2: the slice is limited by frictionless walls towards -x and +x that
  // move with it.
  auto rear = std::make_unique<dem::PlaneWall>(Vec3(x0 - 0.5 * w, 0, 0), Vec3(1, 0, 0));
  auto front = std::make_unique<dem::PlaneWall>(Vec3(x0 + 0.5 * w, 0, 0), Vec3(-1, 0, 0));
  rear->set_material(wm);
  front->set_material(wm);
  rear->set_name("rear");
  front->set_name("front");
  const int wr = bulk.add_wall(std::move(rear)), wf = bulk.add_wall(std::move(front));
  insert_trough_bulk(bulk, tb, w, x0 - 0.5 * w, x0 + 0.5 * w, zmin_start, ctx.rng(), rec);
  const double mass = bulk.particles().total_mass();
  rec.set("bulk_weight_N", mass * g.norm(), "N");
  rec.set("bulk_weight_N_per_m", mass * g.norm() / w, "N/m");
  choose_time_step(root, bulk, rec);
  const double dt = bulk.options().dt;

  rec.set("belt_file", belt_file);
  rec.set("belt_scene", stored.record.scene);
  rec.set("belt_field", "/fields/" + stored.field);
  rec.set("belt_speed_m_s", v, "m/s");
  rec.set("pretension_N", sroot.sub("trough").real("pretension"), "N");
  rec.set("idler_spacing_m", lT, "m");
  rec.set("slice_width_m", w, "m");
  rec.set("span_start_x_m", x_a, "m");
  rec.set("span_end_x_m", x_b, "m");
  rec.set("belt_mesh_nodes", static_cast<long long>(nodes.size()));
  rec.set("belt_mesh_triangles", static_cast<long long>(transfer.triangles().size()));

  // Kinematics (docs/scenes.md): the lab frame of the stationary belt shape. The shape stays;
  // the belt's top cover slides along it at v (the mesh wall's surface velocity, projected on
  // each face), the walls move at slice.wall_speed, and the settled bulk is given that speed.
  // t_norm = (centre - x_a) / lT, the centre being midway between the walls (seed 001: 0
  // leaving one station, 1 at the next).
  const double travel = x_b - x0;
  // The walls' x speed at a centre position xc: v, or the x part of the belt surface velocity
  // on the centre line there, v (1 - n_x^2) = v / (1 + s^2), s = dz/dx of the centre line.
  const bool follow_surface = sl.string("wall_speed") == "belt_surface";
  const double eta_c = mesh.knot_lines_y().front() + 0.5 * mesh.width();
  auto wall_speed = [&](double xc) {
    if (!follow_surface) return v;
    const double xr = xc - std::floor((xc - mesh.x0()) / P) * P;  // into [x0, x0 + P)
    const double xi = mesh.x0() + (xr - mesh.x0()) * mesh.length() / P;
    const Vec3 d = mesh.point(x, mesh.sample(xi, eta_c), 1);
    const double slope = d.z() / d.x();
    return v / (1 + slope * slope);
  };
  double v_min = v;
  for (int k = 0; k <= 400; ++k) v_min = std::min(v_min, wall_speed(x0 + travel * k / 400.0));
  // Longest transport; it ends when the centre reaches the next station.
  const double transport_time = 1.05 * travel / v_min;
  const double rest = sl.real("rest_speed");
  const int nb = static_cast<int>(sl.integer("bins"));
  const int nb_run_in = static_cast<int>(std::ceil(run_in / lT * nb - 1e-9));
  std::vector<Bin> bins(static_cast<size_t>(nb_run_in + nb));
  TransportSums tally;
  auto momentum_x = [&] {
    double px = 0;
    for (size_t i = 0; i < bulk.particles().size(); ++i)
      px += bulk.particles().mass[i] * bulk.particles().velocity[i].x();
    return px;
  };
  // Particles that fall off the belt edges have left the slice; they are parked
  // (park_fallen_particles: x kept, so the bulk's x momentum balance is untouched), counted and
  // warned about.
  const double z_fallen = zmin - kFallenBelowBelt_m;
  auto park_fallen = [&] { park_fallen_particles(bulk.particles(), z_fallen); };
  DemDriver driver(bulk, ctx, rec, root, sl.real("settle_time") + transport_time);
  Phase settle{"settle", sl.real("settle_time"), [&] {
                 double vmax = 0;  // of the particles on the belt
                 const auto& pp = bulk.particles();
                 for (size_t i = 0; i < pp.size(); ++i)
                   if (pp.position[i].z() >= z_fallen) vmax = std::max(vmax, pp.velocity[i].norm());
                 return bulk.time() > 0.05 && vmax < rest;
               }};
  settle.each_step = park_fallen;
  settle.end = [&](double elapsed) { rec.set("settle_time_s", elapsed, "s"); };
  auto centre = [&] {
    return 0.5 * (dynamic_cast<dem::PlaneWall&>(bulk.wall(wr)).point().x() +
                  dynamic_cast<dem::PlaneWall&>(bulk.wall(wf)).point().x());
  };
  auto set_wall_speed = [&](double u) {
    dynamic_cast<dem::PlaneWall&>(bulk.wall(wr)).set_velocity(Vec3(u, 0, 0));
    dynamic_cast<dem::PlaneWall&>(bulk.wall(wf)).set_velocity(Vec3(u, 0, 0));
  };
  Phase transport{"transport", transport_time, [&] { return centre() >= x_b; }};
  transport.start = [&](bool resumed) {
    // Setting the speeds again is harmless (a resumed run has them in the restored walls);
    // the bulk is set moving once (a resumed run has it in the restored particles).
    dynamic_cast<dem::MeshWall&>(bulk.wall(wb)).set_surface_velocity(Vec3(v, 0, 0));
    const double u = wall_speed(centre());
    set_wall_speed(u);
    if (resumed) return;
    for (auto& pv : bulk.particles().velocity) pv.x() += u;
    tally.px0 = momentum_x();
  };
  transport.each_step = [&] {
    park_fallen();
    ++tally.steps;
    // Fx: the x force of the particles on the belt, positive against the conveying direction
    // (seed 001 section 2.3: positive = motion resistance). Fw: the walls' x force on the bulk.
    const double fx = bulk.wall(wb).force().x(), fz = bulk.wall(wb).force().z();
    const double fw = -(bulk.wall(wr).force().x() + bulk.wall(wf).force().x());
    tally.impulse += (-fx + fw + mass * g.x()) * dt;
    tally.impulse_scale += (std::abs(fx) + std::abs(fw)) * dt;
    const double xc = centre();
    if (follow_surface) set_wall_speed(wall_speed(xc));
    const double t_norm = (xc - x_a) / lT;
    // The bulk's energy budget over the span: work of the belt (its surface motion included)
    // and of the walls on the bulk, against the change of its energy (kinetic, rotational,
    // gravity, contact elastic); the rest is dissipated.
    if (t_norm >= 1 && tally.in_span && !tally.span_done) {
      tally.span_done = true;
      tally.energy_end = bulk.energy().total();
    } else if (t_norm >= 0 && !tally.span_done) {
      if (!tally.in_span) {
        tally.in_span = true;
        tally.energy_start = bulk.energy().total();
      } else {
        tally.work_in -=
            (bulk.wall(wb).power() + bulk.wall(wr).power() + bulk.wall(wf).power()) * dt;
      }
    }
    const long long b = static_cast<long long>(std::floor(t_norm * nb)) + nb_run_in;
    if (b < 0 || b >= static_cast<long long>(bins.size())) return;
    for (Bin* bin : {&bins[static_cast<size_t>(b)], t_norm >= 0 ? &tally.span : nullptr}) {
      if (!bin) continue;
      bin->fx += fx;
      bin->fx2 += fx * fx;
      bin->fz += fz;
      bin->fw += fw;
      ++bin->n;
    }
  };
  // What the transport's steps carry to the next goes into every restart file; the walls'
  // positions and speeds are in the DEM state.
  auto& checkpoints = ctx.checkpoints();
  checkpoints.bind("bins", bins);
  checkpoints.bind("transport_sums", tally);
  driver.run_phases({settle, transport});
  const double px1 = momentum_x();
  if (!tally.span_done) tally.energy_end = bulk.energy().total();
  const double dissipated = tally.work_in - (tally.energy_end - tally.energy_start);

  // Fx against t_norm (seed 001 figs. 5-8): bin means; the peak over the span's bins.
  auto& series =
      rec.add_series("slice", {"t_norm", "x", "fx", "fx_std", "fz", "fx_walls", "samples"},
                     {"-", "m", "N", "N", "N", "N", "-"});
  std::vector<double> bin_t_norm, bin_fx;
  for (size_t k = 0; k < bins.size(); ++k) {
    const Bin& b = bins[k];
    if (b.n == 0) continue;
    const double t_norm = (static_cast<double>(k) - nb_run_in + 0.5) / nb;
    const double m = b.fx / b.n;
    const double sd = b.n > 1 ? std::sqrt(std::max(0.0, (b.fx2 - b.n * m * m) / (b.n - 1))) : 0.0;
    series.append(
        {t_norm, x_a + t_norm * lT, m, sd, b.fz / b.n, b.fw / b.n, static_cast<double>(b.n)});
    bin_t_norm.push_back(t_norm);
    bin_fx.push_back(m);
  }
  if (tally.span.n == 0)
    throw InputError("slice: no step fell in the measured span (dem.dt " + std::to_string(dt) +
                     " s against " + std::to_string(transport_time) + " s of transport)");
  const double fx_mean = tally.span.fx / tally.span.n;
  // The peak over the span, and the runner-up a quarter span or more from it
  // (profile_peak.hpp): seed 001's Fx has one peak at 0.87 ... 0.90 lT and is small before
  // mid-span, so its runner-up (at 0.62 lT or before) is well below it.
  // The span had steps (checked above), so a bin in t_norm 0 ... 1 holds them: a peak exists.
  const ProfilePeak peak = find_profile_peak(bin_t_norm, bin_fx, 0.0, 1.0, kPeakSeparation);
  rec.set("fx_peak_N", peak.value, "N");
  rec.set("fx_peak_t_norm", peak.position, "-");
  if (peak.second_index >= 0) {
    rec.set("fx_peak_second_N", peak.second_value, "N");
    rec.set("fx_peak_second_t_norm", peak.second_position, "-");
  }
  rec.set("fx_peak_margin", peak.margin, "-");
  // Below a margin of 25 % the maxima trade places with the packing: the fidelity benchmark's
  // slice over an empty belt's shallow sag gave margins 0.22, 0.18 and 0.085 for seeds 1, 2, 3
  // and its peak at 0.145, 0.175 and 0.605 lT; the test's deflected belt gives 0.82 (bench/
  // RESULTS.md "the slice's Fx peak").
  if (peak.margin < kPeakMarginWarning) {
    std::ostringstream os;
    os.precision(3);
    os << "fx_peak_t_norm = " << peak.position << " is not a stable output: Fx at t_norm "
       << peak.second_position << " (" << peak.second_value << " N) is within "
       << 100 * kPeakMarginWarning << " % of the peak (" << peak.value
       << " N); the profile has no single peak (fx_peak_margin " << peak.margin << ")";
    rec.warn(os.str());
  }
  rec.set("fx_mean_N", fx_mean, "N");
  rec.set("fz_mean_N", tally.span.fz / tally.span.n, "N");
  rec.set("fx_walls_mean_N", tally.span.fw / tally.span.n, "N");
  rec.set("t_norm_bin_width", 1.0 / nb, "-");
  // Resistance: at any instant the span holds lT / w slices at every phase of their passage, so
  // the time mean of one slice's Fx over the span times lT / w is the force the bulk exerts on
  // the belt against the conveying direction per idler spacing (seed 001 section 2.3).
  const double U = fx_mean * lT / w;
  rec.set("bulk_flexure_resistance_N", U, "N");
  rec.set("bulk_flexure_resistance_N_per_m", U / lT, "N/m");
  // The same from the energy the slice dissipates over the span, D: the span holds lT / w
  // slices, each dissipating D per passage time lT / v, so the drive supplies D lT / w per
  // lT / v, a force of D / w. Unlike Fx it is blind to a static x force the settled bed may
  // hold between the belt's friction and the walls (it does no work).
  rec.set("bulk_dissipated_J", dissipated, "J");
  rec.set("bulk_flexure_resistance_energy_N", dissipated / w, "N");
  // Hettler's eqs. (3)-(4) with the DIN 22101 bulk share (baselines/hettler_flexure.hpp), for the
  // stored rig: belt and bulk weight over lT.
  rec.set("hettler_bulk_flexure_resistance_N", conveyor::hettler_flexure(design).bulk_N, "N");
  // Bookkeeping check: the bulk's x momentum changes by the impulse of the belt, the walls and
  // gravity (velocity Verlet conserves it to the end-point terms of the trapezoidal rule).
  const double dp = px1 - tally.px0;
  rec.set("bulk_momentum_change_N_s", dp, "N s");
  rec.set("impulse_balance_error",
          std::abs(dp - tally.impulse) / std::max(1e-30, tally.impulse_scale), "-");
  long long fallen = 0;
  for (const auto& p : bulk.particles().position)
    if (p.z() < z_fallen) ++fallen;
  rec.set("particles_fallen_off", fallen);
  if (fallen > 0)
    rec.warn(std::to_string(fallen) + " particles fell off the belt (below its lowest point)");
  rec.set("transport_steps", tally.steps);
  driver.finish();
  // Over every part of a resumed run (docs/restart.md).
  const double wall_s =
      ctx.checkpoints().earlier_wall_time_s() +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  rec.set("wall_time_s", wall_s, "s");
  rec.stats.wall_time_s = wall_s;
  ctx.progress().finish();
}

}  // namespace beltlab::fullmodel::scenes
