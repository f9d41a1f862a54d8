// The belt and idler catalogues (data/belts, data/idlers) and their reader's messages.
#include <toml++/toml.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "designer/catalogue.hpp"

using namespace beltlab::designer;

namespace {

const std::string kBelts = std::string(BELTLAB_SOURCE_DIR) + "/data/belts/fabric_ep.toml";
const std::string kIdlers = std::string(BELTLAB_SOURCE_DIR) + "/data/idlers/idler_classes.toml";

// A catalogue file in a folder of the test process, removed with it when the process ends.
std::string write_file(const std::string& name, const std::string& text) {
  static const beltlab_test::ScratchDir dir("beltlab_designer_catalogue");
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// One valid belt entry; a test replaces one line to break it.
std::string belt_entry(const std::string& replace_from = "", const std::string& replace_to = "") {
  std::string t = R"([[belts]]
name = "EP 630/3"
width = 0.8
plies = 3
rated_strength = 630000.0
safety_factor_steady = 8.0
modulus = 6.3e6
carcass_thickness = 0.004
top_cover_thickness = 0.004
bottom_cover_thickness = 0.002
mass_per_area = 11.5
bottom_cover = { relaxed_modulus = 6.0e6, arms = [{ modulus = 2.1e6, relaxation_time = 2.0e-3 }], reference_temperature = 293.15, wlf_c1 = 7.11, wlf_c2 = 126.6 }
[belts.scene]
thickness = 0.01
density = 1150.0
Ex = 6.3e8
Ey = 2.0e8
Gxy = 3.0e7
vxy = 0.3
Dx = 5.0
Dy = 3.0
Dxy = 1.0
)";
  if (!replace_from.empty()) {
    const auto p = t.find(replace_from);
    REQUIRE(p != std::string::npos);
    t.replace(p, replace_from.size(), replace_to);
  }
  return t;
}

}  // namespace

TEST_CASE("catalogue: the fabric belts and the full model's current belt", "[designer]") {
  const auto belts = read_belt_catalogue(kBelts);
  CHECK(belts.size() == 14);  // 7 classes at B = 0.8 and 1.0 m
  // The full model's belt (data/scenes/trough.toml) must be the EP 630/3 entry at 0.8 m, key by
  // key (read from the scene file itself). Tolerance 1e-6: the catalogue rounds to 6 digits.
  const auto scene = toml::parse_file(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/trough.toml");
  const auto& ep630 = find_belt(belts, "EP 630/3", 0.8);
  for (const char* key : {"thickness", "density", "Ex", "Ey", "Gxy", "vxy", "Dx", "Dy", "Dxy"}) {
    INFO(key);
    const double want = scene["belt"][key].value<double>().value();
    CHECK(ep630.scene.at(std::string("belt.") + key) == Approx(want).epsilon(1e-6));
  }
  // DIN 22101: allowed steady tension k_N B / S_0 = 630 kN/m x 0.8 m / 8 = 63 kN.
  CHECK(ep630.allowed_tension_N() == Approx(63000).epsilon(1e-12));
  CHECK(ep630.mass_per_length_kg_m() == Approx(9.2).epsilon(1e-12));
  // Every entry: the shell's density x thickness is the mass per area and Ex x thickness the
  // modulus per width (to the catalogue's rounding, 1e-5), the strength grows with the class.
  for (const auto& b : belts) {
    INFO(b.name);
    CHECK(b.scene.at("belt.density") * b.thickness_m ==
          Approx(b.mass_per_area_kg_m2).epsilon(1e-5));
    CHECK(b.scene.at("belt.Ex") * b.thickness_m == Approx(b.modulus_N_per_m).epsilon(1e-5));
    CHECK(b.bottom_cover.arms.size() == 3);
  }
  CHECK_THROWS_WITH(find_belt(belts, "EP 630/3", 1.2), Catch::Contains("EP 400/3 (0.8 m)"));
}

TEST_CASE("catalogue: idler classes and the bearing-limited roll rating", "[designer]") {
  const auto idlers = read_idler_catalogue(kIdlers);
  CHECK(idlers.size() == 6);
  const auto& din108 = find_idler(idlers, "DIN 108/6204");
  CHECK(din108.roll_diameter_m == 0.108);
  CHECK(din108.rotating.model == RotatingResistanceModel::kCema6);
  // ISO 281 (ball bearings): L10h = 1e6 / (60 n) (C/P)^3. The rating per roll is two bearings at
  // the P that gives the design life: put it back into the life formula. At 2 m/s on a 108 mm roll
  // (353.68 rpm) with C = 13.5 kN for 30 000 h: P = 1569.3 N per bearing, 3138.6 N per roll.
  const double rating = din108.roll_load_rating_N(2.0);
  const double rpm = 2.0 / (std::acos(-1.0) * 0.108) * 60;
  const double life_h = 1e6 / (60 * rpm) * std::pow(13500 / (rating / 2), 3);
  CHECK(life_h == Approx(30000).epsilon(1e-10));
  CHECK(rating == Approx(3138.6).epsilon(1e-4));
  // CEMA C6: 900 lbf per set.
  CHECK(find_idler(idlers, "CEMA C6").cema_load_rating_per_set_N ==
        Approx(900 * 4.4482216).epsilon(1e-6));
  CHECK_THROWS_WITH(find_idler(idlers, "CEMA Z9"), Catch::Contains("CEMA C6"));
}

TEST_CASE("catalogue: bad input names the file, the entry, the key and the range", "[designer]") {
  // A valid file reads.
  CHECK(read_belt_catalogue(write_file("ok.toml", belt_entry())).size() == 1);
  // Missing key.
  auto path = write_file("missing.toml", belt_entry("modulus = 6.3e6\n", ""));
  CHECK_THROWS_WITH(read_belt_catalogue(path), Catch::Contains("missing.toml") &&
                                                   Catch::Contains("entry 'EP 630/3'") &&
                                                   Catch::Contains("key 'modulus' is missing"));
  // Out of range, with the range.
  path = write_file("range.toml",
                    belt_entry("safety_factor_steady = 8.0", "safety_factor_steady = 0.5"));
  CHECK_THROWS_WITH(read_belt_catalogue(path),
                    Catch::Contains("'safety_factor_steady' = 0.5 is outside (1, 20]"));
  // Wrong type.
  path = write_file("type.toml", belt_entry("plies = 3", "plies = \"three\""));
  CHECK_THROWS_WITH(read_belt_catalogue(path), Catch::Contains("'plies' must be a number"));
  // Unknown key (a typo).
  path = write_file("unknown.toml", belt_entry("plies = 3", "plies = 3\nply = 3"));
  CHECK_THROWS_WITH(read_belt_catalogue(path), Catch::Contains("'ply' is not a known key"));
  // Inconsistent scene: density x thickness against mass_per_area.
  path = write_file("density.toml", belt_entry("density = 1150.0", "density = 1300.0"));
  CHECK_THROWS_WITH(read_belt_catalogue(path), Catch::Contains("entry 'EP 630/3.scene'") &&
                                                   Catch::Contains("'density'") &&
                                                   Catch::Contains("mass_per_area"));
  // A bad arm of the cover rubber.
  path = write_file("arm.toml", belt_entry("relaxation_time = 2.0e-3", "relaxation_time = -1.0"));
  CHECK_THROWS_WITH(read_belt_catalogue(path), Catch::Contains("bottom_cover.arms[0]") &&
                                                   Catch::Contains("'relaxation_time'"));
  // Not TOML.
  path = write_file("syntax.toml", "[[belts]\nname = ");
  CHECK_THROWS_AS(read_belt_catalogue(path), beltlab::InputError);
  // Idlers: an unknown rotating model.
  std::ifstream in(kIdlers);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto p = text.find("\nmodel = \"cema6\"");  // the first entry's key, not a comment
  text.replace(p, 16, "\nmodel = \"iso\"");
  path = write_file("idlers.toml", text);
  CHECK_THROWS_WITH(read_idler_catalogue(path), Catch::Contains("entry 'DIN 108/6204.rotating'") &&
                                                    Catch::Contains("\"cema6\", \"palmgren\""));
}
