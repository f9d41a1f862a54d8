#include "designer/catalogue.hpp"

#include <toml++/toml.h>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/known_names.hpp"

namespace beltlab::designer {

namespace {

// Reads the keys of one catalogue entry; every message names the file, the entry and the key.
class EntryReader {
 public:
  EntryReader(const std::string& file, std::string entry, const toml::table& t)
      : file_(file), entry_(std::move(entry)), t_(t) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_ + ": entry '" + entry_ + "': key '" + key + "' " + what);
  }

  double number(const std::string& key, double lo, double hi, const std::string& unit,
                bool lo_open = true) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "is missing (" + range(lo, hi, unit, lo_open) + ")");
    double v = 0;
    if (auto f = n->as_floating_point())
      v = f->get();
    else if (auto i = n->as_integer())
      v = static_cast<double>(i->get());
    else
      fail(key, "must be a number (" + range(lo, hi, unit, lo_open) + ")");
    if (!std::isfinite(v) || (lo_open ? v <= lo : v < lo) || v > hi) {
      std::ostringstream os;
      os << "= " << v << " is outside " << range(lo, hi, unit, lo_open);
      fail(key, os.str());
    }
    return v;
  }
  std::string text(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "is missing (a string)");
    if (auto s = n->as_string()) return s->get();
    fail(key, "must be a string");
  }
  const toml::table& table(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n || !n->is_table()) fail(key, "must be a table");
    return *n->as_table();
  }
  const toml::array& array(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n || !n->is_array()) fail(key, "must be an array");
    return *n->as_array();
  }
  EntryReader sub(const std::string& key) const {
    return EntryReader(file_, entry_ + "." + key, table(key));
  }
  EntryReader sub_of(const std::string& suffix, const toml::table& t) const {
    return EntryReader(file_, entry_ + suffix, t);
  }
  void reject_unknown(std::initializer_list<const char*> known) const {
    for (const auto& [k, v] : t_) {
      bool ok = false;
      for (const char* name : known) ok = ok || k.str() == name;
      if (!ok) fail(std::string(k.str()), "is not a known key (known: " + known_names(known) + ")");
    }
  }

 private:
  static std::string range(double lo, double hi, const std::string& unit, bool lo_open) {
    std::ostringstream os;
    os << (lo_open ? "(" : "[") << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
    return os.str();
  }
  const std::string& file_;
  std::string entry_;
  const toml::table& t_;
};

toml::table parse(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": " << e.description() << " (line " << e.source().begin.line << ")";
    throw InputError(os.str());
  }
}

// Two values that must agree (one derived from the other): relative tolerance tol.
void require_consistent(const EntryReader& r, const std::string& key, double value, double expected,
                        double tol, const std::string& how) {
  if (std::abs(value - expected) > tol * std::abs(expected)) {
    std::ostringstream os;
    os << "= " << value << " disagrees with " << how << " = " << expected << " (tolerance "
       << tol * 100 << " %)";
    r.fail(key, os.str());
  }
}

// Calls read(entry) for every table of the array array_name ([[belts]], [[idlers]]) in root, each
// entry named by its "name" key (or its index where that is missing).
template <class Read>
void for_each_entry(const toml::table& root, const std::string& path, const std::string& array_name,
                    Read&& read) {
  const toml::node* arr = root.get(array_name);
  if (!arr || !arr->is_array() || arr->as_array()->empty())
    throw InputError(path + ": needs a non-empty array of [[" + array_name + "]] tables");
  int index = 0;
  for (const auto& node : *arr->as_array()) {
    const std::string where = array_name + "[" + std::to_string(index++) + "]";
    if (!node.is_table()) throw InputError(path + ": " + where + " must be a table");
    const toml::table& t = *node.as_table();
    std::string name = where;
    if (auto n = t.get("name"); n && n->is_string()) name = n->as_string()->get();
    read(EntryReader(path, name, t));
  }
}

}  // namespace

double IdlerClass::roll_load_rating_N(double belt_speed_m_s) const {
  if (!(belt_speed_m_s > 0) || !std::isfinite(belt_speed_m_s))
    throw InputError("roll_load_rating_N: belt_speed_m_s = " + std::to_string(belt_speed_m_s) +
                     " is outside (0, 20] m/s");
  const double rpm = belt_speed_m_s / (std::numbers::pi * roll_diameter_m) * 60;
  const double per_bearing = bearing_dynamic_rating_N * std::cbrt(1e6 / (60 * rpm * design_life_h));
  return 2 * per_bearing;
}

std::vector<BeltEntry> read_belt_catalogue(const std::string& path) {
  const toml::table root = parse(path);
  std::vector<BeltEntry> belts;
  for_each_entry(root, path, "belts", [&](const EntryReader& r) {
    r.reject_unknown({"name", "width", "plies", "rated_strength", "safety_factor_steady", "modulus",
                      "carcass_thickness", "top_cover_thickness", "bottom_cover_thickness",
                      "mass_per_area", "bottom_cover", "scene"});
    BeltEntry b;
    b.name = r.text("name");
    b.width_m = r.number("width", 0.3, 3.2, "m");
    b.plies = static_cast<int>(r.number("plies", 1, 8, "-", false));
    if (b.plies != r.number("plies", 1, 8, "-", false)) r.fail("plies", "must be an integer");
    b.rated_strength_N_per_m = r.number("rated_strength", 1e5, 1e7, "N/m");
    b.safety_factor_steady = r.number("safety_factor_steady", 1, 20, "-");
    b.modulus_N_per_m = r.number("modulus", 1e5, 1e9, "N/m");
    b.carcass_thickness_m = r.number("carcass_thickness", 0, 0.05, "m");
    b.top_cover_thickness_m = r.number("top_cover_thickness", 0, 0.05, "m", false);
    b.bottom_cover_thickness_m = r.number("bottom_cover_thickness", 0, 0.05, "m");
    b.thickness_m = b.carcass_thickness_m + b.top_cover_thickness_m + b.bottom_cover_thickness_m;
    b.mass_per_area_kg_m2 = r.number("mass_per_area", 0, 200, "kg/m2");

    const EntryReader c = r.sub("bottom_cover");
    c.reject_unknown({"relaxed_modulus", "arms", "reference_temperature", "wlf_c1", "wlf_c2"});
    b.bottom_cover.relaxed_modulus_Pa = c.number("relaxed_modulus", 1e5, 1e10, "Pa");
    b.bottom_cover.reference_temperature_K = c.number("reference_temperature", 150, 500, "K");
    b.bottom_cover.wlf_c1 = c.number("wlf_c1", 0, 100, "-", false);
    b.bottom_cover.wlf_c2_K = c.number("wlf_c2", 0, 1000, "K");
    int k = 0;
    for (const auto& arm : c.array("arms")) {
      const std::string suffix = ".bottom_cover.arms[" + std::to_string(k++) + "]";
      if (!arm.is_table())
        r.fail("bottom_cover.arms", "must hold tables {modulus, relaxation_time}");
      const EntryReader a = r.sub_of(suffix, *arm.as_table());
      a.reject_unknown({"modulus", "relaxation_time"});
      b.bottom_cover.arms.push_back(
          {a.number("modulus", 0, 1e10, "Pa"), a.number("relaxation_time", 0, 1e6, "s")});
    }

    const EntryReader s = r.sub("scene");
    static const char* kSceneKeys[] = {"thickness", "density", "Ex", "Ey", "Gxy",
                                       "vxy",       "Dx",      "Dy", "Dxy"};
    s.reject_unknown({"thickness", "density", "Ex", "Ey", "Gxy", "vxy", "Dx", "Dy", "Dxy"});
    const double scene_limits[][2] = {{0, 0.1}, {100, 5000}, {1e5, 1e12}, {1e5, 1e12}, {1e4, 1e11},
                                      {0, 0.5}, {0, 1e5},    {0, 1e5},    {0, 1e5}};
    const char* scene_units[] = {"m", "kg/m3", "Pa", "Pa", "Pa", "-", "N m", "N m", "N m"};
    for (int i = 0; i < 9; ++i)
      b.scene[std::string("belt.") + kSceneKeys[i]] =
          s.number(kSceneKeys[i], scene_limits[i][0], scene_limits[i][1], scene_units[i], i != 5);
    // The scene's shell must be this belt: same thickness, mass per area and membrane stiffness.
    require_consistent(s, "thickness", b.scene["belt.thickness"], b.thickness_m, 1e-6,
                       "carcass + covers");
    require_consistent(s, "density", b.scene["belt.density"] * b.thickness_m, b.mass_per_area_kg_m2,
                       0.01, "mass_per_area (as density x thickness)");
    require_consistent(s, "Ex", b.scene["belt.Ex"] * b.thickness_m, b.modulus_N_per_m, 0.01,
                       "modulus (as Ex x thickness)");
    belts.push_back(std::move(b));
  });
  return belts;
}

std::vector<IdlerClass> read_idler_catalogue(const std::string& path) {
  const toml::table root = parse(path);
  std::vector<IdlerClass> idlers;
  for_each_entry(root, path, "idlers", [&](const EntryReader& r) {
    r.reject_unknown({"name", "standard", "roll_diameter", "rolls_per_station", "bearing",
                      "bearing_dynamic_rating", "design_life", "cema_load_rating_per_set",
                      "station_price", "rotating"});
    IdlerClass c;
    c.name = r.text("name");
    c.standard = r.text("standard");
    c.roll_diameter_m = r.number("roll_diameter", 0.02, 0.5, "m");
    c.rolls_per_station = static_cast<int>(r.number("rolls_per_station", 1, 5, "-", false));
    c.bearing = r.text("bearing");
    c.bearing_dynamic_rating_N = r.number("bearing_dynamic_rating", 100, 1e6, "N");
    c.design_life_h = r.number("design_life", 100, 2e5, "h");
    c.cema_load_rating_per_set_N = r.number("cema_load_rating_per_set", 0, 1e6, "N", false);
    c.station_price = r.number("station_price", 0, 1e6, "currency", false);
    const EntryReader rot = r.sub("rotating");
    rot.reject_unknown({"model", "cema_seal_drag_per_set", "cema_load_coefficient",
                        "bearing_pitch_diameter", "palmgren_f0", "palmgren_f1",
                        "lubricant_viscosity", "seal_torque"});
    const std::string model = rot.text("model");
    auto& p = c.rotating;
    if (model == "cema6")
      p.model = RotatingResistanceModel::kCema6;
    else if (model == "palmgren")
      p.model = RotatingResistanceModel::kPalmgren;
    else
      rot.fail("model", "= \"" + model + "\" is not one of \"cema6\", \"palmgren\"");
    p.roll_diameter_m = c.roll_diameter_m;
    p.rolls_per_station = c.rolls_per_station;
    // Both parameter sets are read (every class can be run with either model).
    p.cema_seal_drag_per_set_N = rot.number("cema_seal_drag_per_set", 0, 100, "N", false);
    p.cema_load_coefficient = rot.number("cema_load_coefficient", 0, 0.01, "-", false);
    p.bearing_pitch_diameter_m = rot.number("bearing_pitch_diameter", 0, 0.3, "m");
    p.palmgren_f0 = rot.number("palmgren_f0", 0, 10, "-");
    p.palmgren_f1 = rot.number("palmgren_f1", 0, 0.01, "-", false);
    p.lubricant_viscosity_mm2_s = rot.number("lubricant_viscosity", 0, 1e4, "mm2/s");
    p.seal_torque_N_m = rot.number("seal_torque", 0, 10, "N m", false);
    idlers.push_back(std::move(c));
  });
  return idlers;
}

const BeltEntry& find_belt(const std::vector<BeltEntry>& belts, const std::string& name,
                           double width_m) {
  for (const auto& b : belts)
    if (b.name == name && std::abs(b.width_m - width_m) <= 5e-4) return b;
  const auto with_width = [](const BeltEntry& b) {
    std::ostringstream os;
    os << b.name << " (" << b.width_m << " m)";
    return os.str();
  };
  std::ostringstream os;
  os << "belt '" << name << "' of width " << width_m << " m is not in the catalogue ("
     << known_names(belts, with_width) << ")";
  throw InputError(os.str());
}

const IdlerClass& find_idler(const std::vector<IdlerClass>& idlers, const std::string& name) {
  for (const auto& c : idlers)
    if (c.name == name) return c;
  throw InputError("idler class '" + name + "' is not in the catalogue (" +
                   known_names(idlers, &IdlerClass::name) + ")");
}

}  // namespace beltlab::designer
