// Material files (fullmodel/io/material_file.hpp): a scene that takes its bulk material and its
// pairs from a file resolves to the same material table as the scene that writes them inline;
// a calibration's result written with --material-out is such a file (round trip); bad files and
// keys given twice are refused with a message naming the key and the file.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "calibration/calibrated_material.hpp"
#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/scenes/dem_scene_support.hpp"

using namespace beltlab;
namespace fs = std::filesystem;

namespace {

const std::string kScenes = std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/";

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) : dir(fs::temp_directory_path() / name) {
    fs::remove_all(dir);
    fs::create_directories(dir / "materials");
  }
  ~Scratch() { fs::remove_all(dir); }
  void write(const fs::path& rel, const std::string& text) const {
    std::ofstream(dir / rel) << text;
  }
};

// The wall friction scene's grit and its two pairs, as a material file.
const char* kGritFile = R"(
[material]
name = "grit"
density = 2500.0
youngs_modulus = 5.0e6
poisson_ratio = 0.3
restitution = 0.5

[[pairs]]
materials = ["grit", "grit"]
restitution = 0.5
friction = 0.5
rolling_friction = 0.1

[[pairs]]
materials = ["grit", "belt"]
restitution = 0.5
friction = 0.5
rolling_friction = 0.1

[measured]
bulk_density_kg_m3 = 1400.0
)";

/// The shipped wall friction scene without its grit and grit pairs, taking them from a file.
toml::table scene_taking_grit_from(const std::string& file) {
  toml::table t = io::read_toml_file(kScenes + "wall_friction.toml");
  t["materials"].as_table()->erase("grit");
  t.erase("pairs");
  toml::array files;
  files.push_back(file);
  t.insert("material_files", files);
  return t;
}

void check_same_materials(const dem::MaterialTable& a, const dem::MaterialTable& b) {
  REQUIRE(a.size() == b.size());
  for (int i = 0; i < a.size(); ++i) {
    const int j = b.id_of(a.material(i).name);
    REQUIRE(j >= 0);
    CHECK(a.material(i).density_kg_m3 == b.material(j).density_kg_m3);
    CHECK(a.material(i).youngs_modulus_Pa == b.material(j).youngs_modulus_Pa);
    CHECK(a.material(i).poisson_ratio == b.material(j).poisson_ratio);
    for (int k = 0; k < a.size(); ++k) {
      const int l = b.id_of(a.material(k).name);
      REQUIRE(a.has_pair(i, k) == b.has_pair(j, l));
      if (!a.has_pair(i, k)) continue;
      const auto& p = a.properties(i, k);
      const auto& q = b.properties(j, l);
      CHECK(p.restitution == q.restitution);
      CHECK(p.friction == q.friction);
      CHECK(p.rolling_friction == q.rolling_friction);
      CHECK(p.rolling_damping == q.rolling_damping);
    }
  }
}

dem::MaterialTable materials_of(toml::table t, const std::string& source) {
  return fullmodel::read_materials(fullmodel::make_scene(std::move(t), {}, source)->root());
}

}  // namespace

TEST_CASE("a scene's material file gives the same materials and pairs as inline keys", "[io]") {
  const Scratch s("beltlab_material_file_same");
  s.write("materials/grit.toml", kGritFile);
  std::ofstream(s.dir / "scene.toml") << scene_taking_grit_from("materials/grit.toml");
  const auto from_file = io::read_scene_file(s.dir / "scene.toml");
  CHECK_FALSE(from_file.contains("material_files"));
  CHECK(from_file["materials"]["grit"]["source"].value_or(std::string()) == "materials/grit.toml");
  const auto inline_table = io::read_toml_file(kScenes + "wall_friction.toml");
  check_same_materials(materials_of(inline_table, kScenes + "wall_friction.toml"),
                       materials_of(from_file, (s.dir / "scene.toml").string()));
  // load_scene reads the file the same way; a table with material_files given to make_scene
  // is expanded against its source's folder.
  check_same_materials(
      fullmodel::read_materials(fullmodel::load_scene(s.dir / "scene.toml")->root()),
      materials_of(scene_taking_grit_from("materials/grit.toml"), (s.dir / "scene.toml").string()));
}

TEST_CASE("material files: keys given twice and bad files are refused by name", "[io]") {
  const Scratch s("beltlab_material_file_bad");
  s.write("materials/grit.toml", kGritFile);
  const fs::path scene = s.dir / "scene.toml";
  const auto expand = [&](toml::table t) { io::expand_material_files(t, s.dir, "scene.toml"); };

  SECTION("a material key in both the scene and the file") {
    toml::table t = scene_taking_grit_from("materials/grit.toml");
    t["materials"].as_table()->insert("grit", toml::table{{"density", 2600.0}});
    CHECK_THROWS_WITH(expand(t), Catch::Contains("materials.grit.density") &&
                                     Catch::Contains("both in the scene and in the material file"));
  }
  SECTION("a pair in both") {
    toml::table t = scene_taking_grit_from("materials/grit.toml");
    toml::array pairs;
    pairs.push_back(toml::table{
        {"materials", toml::array{"belt", "grit"}}, {"restitution", 0.5}, {"friction", 0.4}});
    t.insert("pairs", pairs);
    CHECK_THROWS_WITH(expand(t), Catch::Contains("pair belt-grit") &&
                                     Catch::Contains("both in the scene and in the material file"));
  }
  SECTION("the same file twice") {
    toml::table t = scene_taking_grit_from("materials/grit.toml");
    t["material_files"].as_array()->push_back("materials/grit.toml");
    CHECK_THROWS_WITH(expand(t), Catch::Contains("two material files"));
  }
  SECTION("a missing file") {
    CHECK_THROWS_WITH(expand(scene_taking_grit_from("materials/none.toml")),
                      Catch::Contains("materials/none.toml") && Catch::Contains("not found"));
  }
  SECTION("not a list") {
    toml::table t = scene_taking_grit_from("materials/grit.toml");
    t.insert_or_assign("material_files", "materials/grit.toml");
    CHECK_THROWS_WITH(expand(t), Catch::Contains("material_files must be a list"));
  }
  SECTION("an unknown section, a material without name, a pair of other materials") {
    s.write("materials/extra.toml", std::string(kGritFile) + "\n[wall_friction]\nparticles = 3\n");
    CHECK_THROWS_WITH(expand(scene_taking_grit_from("materials/extra.toml")),
                      Catch::Contains("unknown section 'wall_friction'"));
    s.write("materials/noname.toml", "[material]\ndensity = 2500.0\n");
    CHECK_THROWS_WITH(expand(scene_taking_grit_from("materials/noname.toml")),
                      Catch::Contains("[material] needs name"));
    s.write("materials/other.toml",
            "[material]\nname = \"grit\"\ndensity = 2500.0\nyoungs_modulus = 5e6\n"
            "[[pairs]]\nmaterials = [\"belt\", \"belt\"]\nrestitution = 0.5\nfriction = 0.5\n");
    CHECK_THROWS_WITH(expand(scene_taking_grit_from("materials/other.toml")),
                      Catch::Contains("does not involve the file's material 'grit'"));
  }
  SECTION("a key of the file unknown to material files") {
    s.write("materials/typo.toml", "[material]\nname = \"grit\"\ndensty = 2500.0\n");
    CHECK_THROWS_WITH(expand(scene_taking_grit_from("materials/typo.toml")),
                      Catch::Contains("unknown key material.densty"));
  }
  // And through the scene reader, with the scene file named.
  std::ofstream(scene) << scene_taking_grit_from("materials/none.toml");
  CHECK_THROWS_AS(fullmodel::load_scene(scene), InputError);
}

TEST_CASE("a calibration's material file round trip: calibrate -> file -> scene", "[io]") {
  // A calibration result (as calibrate() returns it) at known parameter values.
  calibration::CalibrationConfig cfg;
  cfg.source = "hettler_grit.toml";
  cfg.material.given = true;
  cfg.material.name = "grit";
  cfg.material.density_kg_m3 = 2500.0;
  cfg.material.youngs_modulus_Pa = 5.0e6;
  cfg.material.poisson_ratio = 0.3;
  cfg.material.restitution = 0.45;
  cfg.material.diameters_m = {0.004};
  cfg.material.mass_fractions = {1.0};
  cfg.parameters = {{"mu_s", 0.2, 0.9, std::nullopt, {{"grit", "grit", "friction"}}, ""},
                    {"mu_r",
                     0.0,
                     0.5,
                     std::nullopt,
                     {{"grit", "grit", "rolling_friction"}, {"grit", "belt", "rolling_friction"}},
                     ""},
                    {"mu_w", 0.2, 0.9, std::nullopt, {{"grit", "belt", "friction"}}, ""}};
  calibration::CalibrationSummary summary;
  summary.termination = calibration::CalibrationTermination::kConverged;
  for (const auto& [name, value] : {std::pair{"mu_s", 0.6123456789012345},
                                    {"mu_r", 0.1234567890123457},
                                    {"mu_w", 0.5098765432109876}}) {
    calibration::ParameterEstimate e;
    e.name = name;
    e.value = value;
    e.std_error = 0.01;
    e.identifiable = true;
    summary.parameters.push_back(e);
  }
  const toml::table file = calibration::calibrated_material(cfg, summary, "beltlab calibrate x",
                                                            "test", "2026-12-24T00:00:00Z");
  const Scratch s("beltlab_material_file_calibrated");
  s.write("materials/calibrated.toml", calibration::calibrated_material_text(file));
  std::ofstream(s.dir / "scene.toml") << scene_taking_grit_from("materials/calibrated.toml");
  const dem::MaterialTable t =
      fullmodel::read_materials(fullmodel::load_scene(s.dir / "scene.toml")->root());
  const int grit = t.id_of("grit"), belt = t.id_of("belt");
  REQUIRE(grit >= 0);
  REQUIRE(belt >= 0);
  // The values to the bit (the TOML text keeps every digit of a double).
  CHECK(t.properties(grit, grit).friction == 0.6123456789012345);
  CHECK(t.properties(grit, grit).rolling_friction == 0.1234567890123457);
  CHECK(t.properties(grit, belt).friction == 0.5098765432109876);
  CHECK(t.properties(grit, belt).rolling_friction == 0.1234567890123457);
  CHECK(t.properties(grit, grit).restitution == 0.45);
  CHECK(t.properties(grit, belt).restitution == 0.45);
  CHECK(t.material(grit).density_kg_m3 == 2500.0);
  // Provenance and uncertainty travel with it.
  const toml::table back = io::read_toml_file(s.dir / "materials/calibrated.toml");
  CHECK(back["calibration"]["status"].value_or(std::string()) == "converged");
  CHECK(back["calibration"]["parameters"]["mu_s"]["std_error"].value_or(0.0) == 0.01);
  // A parameter that sets a pair without the material is refused.
  cfg.parameters[2].applies_to = {{"belt", "steel", "friction"}};
  CHECK_THROWS_WITH(calibration::calibrated_material(cfg, summary, "", "", ""),
                    Catch::Contains("does not involve the material 'grit'"));
  cfg.material.given = false;
  CHECK_THROWS_WITH(calibration::calibrated_material(cfg, summary, "", "", ""),
                    Catch::Contains("names no material file"));
}
