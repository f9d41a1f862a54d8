#include "builtin_scenes.hpp"

#include <chrono>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "slice_rig.hpp"
#include "slice_transport.hpp"
#include "stored_belt.hpp"
#include "trough_bulk.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Seed 001 figs. 4-8: a slice of bulk between frictionless walls moving with it, carried "
    "at belt speed over the stationary belt deflection of a trough (or trough_empty) run "
    "read from its HDF5 file (a rigid mesh wall, no FEM), from one idler station to the "
    "next; the summed x contact force on the belt against t_norm = position / lT, its peak "
    "and the peak's position, its mean and the bulk flexure resistance it implies.";

void declare_results(io::ResultSchema& r) {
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

void declare_keys(io::SceneSchema& s) {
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

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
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

  // The slice's bulk: the stored trough's conveyor with the slice's own bulk load
  // (conveyor/design_keys.hpp), on the stored belt.
  const dem::MaterialTable materials = read_materials(root);
  const conveyor::ConveyorDesign design =
      conveyor::read_design(config, conveyor::read_design(*stored.config));
  const TroughBulk tb = read_trough_bulk(root, design, materials, rec);
  SliceRig rig = build_slice_rig(root, stored, tb, materials, ctx, rec);

  // Settling, then the transport over the span.
  SliceTransport transport(root, rig, ctx.checkpoints());
  DemDriver driver(*rig.bulk, ctx, rec, root, sl.real("settle_time") + rig.transport_time_s());
  driver.run_phases({transport.settling(rec), transport.transport()});
  transport.record(rec);
  // Hettler's eqs. (3)-(4) with the DIN 22101 bulk share (baselines/hettler_flexure.hpp), for the
  // stored rig: belt and bulk weight over lT.
  rec.set("hettler_bulk_flexure_resistance_N", conveyor::hettler_flexure(design).bulk_N, "N");
  driver.finish();
  // Over every part of a resumed run (docs/restart.md).
  rec.stats.wall_time_s = record_wall_time(rec, t_start, ctx.checkpoints().earlier_wall_time_s());
  ctx.progress().finish();
}

}  // namespace

SceneDefinition slice_scene() {
  return {"slice", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
