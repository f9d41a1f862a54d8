#include "design_keys.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/io/toml_paths.hpp"

namespace beltlab::conveyor {

namespace {

// The default of every key is the ConveyorDesign's member initialiser, read off this one.
const ConveyorDesign kDefaults{};

DesignKey key(const char* path, const char* unit, double& (*value)(ConveyorDesign&), double min,
              double max, const char* doc, unsigned scenes, bool min_inclusive = true,
              bool max_inclusive = true) {
  ConveyorDesign d = kDefaults;
  return {io::real_key(path, unit, value(d), min, max, doc, min_inclusive, max_inclusive), scenes,
          value};
}

constexpr unsigned kTrough = kTroughScene;
constexpr unsigned kBoth = kTroughScene | kSliceScene;
constexpr double kInf = INFINITY;

// Paths, units, ranges and descriptions are those the scenes have always declared (the key
// reference, docs/scene_reference.md, is generated from them).
std::vector<DesignKey> make_keys() {
  using D = ConveyorDesign;
  return {
      key(
          "belt.width", "m", [](D& d) -> double& { return d.belt.width_m; }, 0.0, 10.0,
          "belt width B", kTrough, false),
      key(
          "belt.thickness", "m", [](D& d) -> double& { return d.belt.thickness_m; }, 0.0, 0.2,
          "belt thickness", kTrough, false),
      key(
          "belt.density", "kg/m3", [](D& d) -> double& { return d.belt.density_kg_m3; }, 0.0, 2e4,
          "mean density (mass per area / thickness)", kTrough, false),
      key(
          "belt.Ex", "Pa", [](D& d) -> double& { return d.belt.Ex_Pa; }, 0.0, 1e13,
          "membrane Young's modulus along the belt (carcass)", kTrough, false),
      key(
          "belt.Ey", "Pa", [](D& d) -> double& { return d.belt.Ey_Pa; }, 0.0, 1e13,
          "membrane Young's modulus across the belt", kTrough, false),
      key(
          "belt.Gxy", "Pa", [](D& d) -> double& { return d.belt.Gxy_Pa; }, 0.0, 1e13,
          "in-plane shear modulus", kTrough, false),
      key(
          "belt.vxy", "-", [](D& d) -> double& { return d.belt.vxy; }, 0.0, 10.0,
          "major Poisson ratio (vxy^2 < Ex/Ey)", kTrough),
      key(
          "belt.Dx", "N m", [](D& d) -> double& { return d.belt.Dx_N_m; }, 0.0, 1e9,
          "bending stiffness per width, along the belt", kTrough, false),
      key(
          "belt.Dy", "N m", [](D& d) -> double& { return d.belt.Dy_N_m; }, 0.0, 1e9,
          "transverse bending stiffness per length", kTrough, false),
      key(
          "belt.Dxy", "N m", [](D& d) -> double& { return d.belt.Dxy_N_m; }, 0.0, 1e9,
          "torsional stiffness (Mxy = Dxy 2 kxy)", kTrough, false),
      key(
          "belt.kelvin_voigt_time", "s", [](D& d) -> double& { return d.belt.kelvin_voigt_time_s; },
          0.0, kInf, "Kelvin-Voigt retardation time (stiffness-proportional damping)", kTrough),
      key(
          "belt.speed", "m/s", [](D& d) -> double& { return d.operation.belt_speed_m_s; }, 0.0,
          100.0, "belt speed v (Eulerian view: effective tension T - m' v^2)", kTrough),
      key(
          "belt.top_cover", "m", [](D& d) -> double& { return d.belt.top_cover_m; }, 0.0, 0.1,
          "carrying-side cover thickness", kDesignOnly),
      key(
          "belt.bottom_cover", "m", [](D& d) -> double& { return d.belt.bottom_cover_m; }, 0.0, 0.1,
          "pulley-side cover thickness (indented by the rolls)", kDesignOnly),
      key(
          "belt.rated_tension", "N/m", [](D& d) -> double& { return d.belt.rated_tension_N_per_m; },
          0.0, 1e8, "nominal breaking strength per belt width (EP 630: 630 N/mm = 6.3e5 N/m)",
          kDesignOnly, false),
      key(
          "trough.idler_spacing", "m", [](D& d) -> double& { return d.station.idler_spacing_m; },
          0.0, 100.0, "station spacing lT", kTrough, false),
      key(
          "trough.troughing_angle", "deg",
          [](D& d) -> double& { return d.station.troughing_angle_deg; }, 0.0, 80.0,
          "wing-roll angle", kTrough),
      key(
          "trough.roll_gap", "m", [](D& d) -> double& { return d.station.roll_gap_m; }, 0.0, 1.0,
          "clearance between centre and wing roll ends", kTrough),
      key(
          "trough.pretension", "N", [](D& d) -> double& { return d.operation.pretension_N; }, 0.0,
          1e8, "belt tension T (Fpre)", kTrough, false),
      key(
          "trough.roll.diameter", "m", [](D& d) -> double& { return d.station.roll_diameter_m; },
          0.0, 5.0, "roll diameter", kTrough, false),
      key(
          "trough.roll.length", "m", [](D& d) -> double& { return d.station.roll_length_m; }, 0.0,
          10.0, "roll length (bearing span)", kTrough, false),
      key(
          "trough.roll.edge_radius", "m",
          [](D& d) -> double& { return d.station.roll_edge_radius_m; }, 0.0, 1.0,
          "rounding radius of the roll edges", kTrough, false),
      key(
          "bulk.bulk_density", "kg/m3", [](D& d) -> double& { return d.bulk.bulk_density_kg_m3; },
          0.0, 2e4, "bulk density of the real material", kBoth, false),
      key(
          "bulk.surcharge_angle", "deg", [](D& d) -> double& { return d.bulk.surcharge_angle_deg; },
          0.0, 45.0,
          "slope of the bulk surface of the DIN 22101 cross section (dynamic angle of repose)",
          kBoth),
      key(
          "bulk.fill", "-", [](D& d) -> double& { return d.bulk.fill; }, 0.0, 1.5,
          "bulk as a fraction of the full DIN 22101 cross section", kBoth, false),
      key(
          "bulk.free_edge", "m", [](D& d) -> double& { return d.bulk.free_edge_m; }, 0.0, 1.0,
          "unloaded belt edge along the belt (0: DIN 22101, 0.05 B + 0.025 m)", kBoth),
      key(
          "bulk.internal_friction_angle", "deg",
          [](D& d) -> double& { return d.bulk.internal_friction_angle_deg; }, 0.0, 89.0,
          "angle of internal friction, for the Krause-Hettler baseline only", kTrough),
      key(
          "bulk.wall_friction_angle", "deg",
          [](D& d) -> double& { return d.bulk.wall_friction_angle_deg; }, 0.0, 89.0,
          "wall friction angle against the belt, for the Krause-Hettler baseline only", kTrough),
  };
}

/// The View of the table that holds the last segment of a dotted path.
io::SceneConfig::View parent_view(const io::SceneConfig& config,
                                  const std::vector<std::string>& segments) {
  io::SceneConfig::View v = config.root();
  for (size_t i = 0; i + 1 < segments.size(); ++i) v = v.sub(segments[i]);
  return v;
}

}  // namespace

const std::vector<DesignKey>& design_keys() {
  static const std::vector<DesignKey> keys = make_keys();
  return keys;
}

const DesignKey& design_key(const std::string& path) {
  for (const auto& k : design_keys())
    if (k.spec.path == path) return k;
  throw InputError("'" + path + "' is not a design key; the design keys: " +
                   known_names(design_keys(), [](const DesignKey& k) { return k.spec.path; }));
}

void add_design_key(io::SceneSchema& schema, const std::string& path) {
  schema.add(design_key(path).spec);
}

void declare_design_keys(io::SceneSchema& s) {
  s.describe_section("belt", "the conveyor belt (membrane moduli per thickness, x along)");
  s.describe_section("trough", "the three-roll troughed idler station and its spacing");
  s.describe_section("bulk", "the bulk material and its load (DIN 22101 cross section)");
  s.describe_section("loads", "gravity");
  s.add(io::vec3_key("loads.gravity", "m/s2", std::vector<double>{0, 0, -9.81}, "gravity"));
  for (const auto& k : design_keys()) s.add(k.spec);
}

ConveyorDesign read_design(const io::SceneConfig& config, const ConveyorDesign& base) {
  ConveyorDesign d = base;
  for (const auto& k : design_keys()) {
    if (!config.schema().find(k.spec.path)) continue;
    const auto segments = io::split_path(k.spec.path);
    k.value(d) = parent_view(config, segments).real(segments.back());
  }
  if (config.schema().find("loads.gravity"))
    d.operation.gravity_m_s2 = config.root().sub("loads").vec3("gravity").norm();
  return d;
}

void set_value(toml::table& table, const std::string& path, double value) {
  const auto segments = io::split_path(path);
  io::parent_table(table, segments, "'" + path + "'").insert_or_assign(segments.back(), value);
}

double design_value(const ConveyorDesign& design, const std::string& path) {
  ConveyorDesign copy = design;
  return design_key(path).value(copy);
}

void set_design_value(ConveyorDesign& design, const std::string& path, double value) {
  design_key(path).value(design) = value;
}

namespace {

toml::table with_design_keys(const ConveyorDesign& design, toml::table scene, unsigned use,
                             const char* scene_name) {
  if (std::string why; !design.IsValid(&why)) throw InputError("the design: " + why);
  const std::string name = scene["scene"].value_or(std::string());
  if (name != scene_name)
    throw InputError("a " + std::string(scene_name) + " scene table was expected, got scene '" +
                     name + "'");
  ConveyorDesign d = design;
  for (const auto& k : design_keys())
    if (k.scenes & use) set_value(scene, k.spec.path, k.value(d));
  return scene;
}

void set_gravity(toml::table& scene, const char* path, double g) {
  const auto segments = io::split_path(path);
  toml::table* t = scene[segments[0]].as_table();
  if (!t) {
    scene.insert(segments[0], toml::table{});
    t = scene[segments[0]].as_table();
  }
  t->insert_or_assign(segments[1], toml::array{0.0, 0.0, -g});
}

}  // namespace

toml::table to_trough_scene(const ConveyorDesign& design, toml::table scene) {
  scene = with_design_keys(design, std::move(scene), kTroughScene, "trough");
  // The trough scene checks that both gravities agree (one gravity for belt and bulk).
  set_gravity(scene, "loads.gravity", design.operation.gravity_m_s2);
  set_gravity(scene, "dem.gravity", design.operation.gravity_m_s2);
  return scene;
}

toml::table to_slice_scene(const ConveyorDesign& design, toml::table scene) {
  scene = with_design_keys(design, std::move(scene), kSliceScene, "slice");
  set_gravity(scene, "dem.gravity", design.operation.gravity_m_s2);
  return scene;
}

}  // namespace beltlab::conveyor
