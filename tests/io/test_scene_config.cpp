// Scene-file validation: every bad input names the key and the allowed range.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"

using namespace beltlab;

namespace {

toml::table packing_table() {
  return toml::parse(R"(
scene = "packing"
[materials.glass]
density = 2500.0
youngs_modulus = 1.0e7
[[pairs]]
materials = ["glass", "glass"]
restitution = 0.5
friction = 0.5
[packing]
material = "glass"
wall_material = "glass"
)");
}

std::string error_of(toml::table t, std::vector<io::Override> o = {}) {
  try {
    fullmodel::make_scene(std::move(t), o, "test.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a valid scene resolves every default", "[io]") {
  auto s = fullmodel::make_scene(packing_table());
  CHECK(s->root().sub("dem").real("dt") == 0.0);
  CHECK(s->root().sub("dem").sub("contact").string("rolling") == "epsd2");
  CHECK(s->root().sub("materials").sub("glass").real("poisson_ratio") == Approx(0.3));
  CHECK(s->root().list("pairs").at(0).real("rolling_friction") == 0.0);
  // Every resolved leaf is echoed with its unit.
  bool found = false;
  for (const auto& e : s->flatten())
    if (e.key == "dem.gravity") found = (e.unit == "m/s2");
  CHECK(found);
}

TEST_CASE("unknown keys are rejected with the known keys listed", "[io]") {
  auto t = packing_table();
  t.insert("dem", toml::table{{"dtt", 1e-5}});
  const auto msg = error_of(t);
  CHECK_THAT(msg, Catch::Contains("unknown key 'dem.dtt'"));
  CHECK_THAT(msg, Catch::Contains("dt"));
}

TEST_CASE("wrong types and out-of-range values name the key and the range", "[io]") {
  SECTION("type") {
    auto t = packing_table();
    t["packing"].as_table()->insert_or_assign("particles", "many");
    const auto msg = error_of(t);
    CHECK_THAT(msg, Catch::Contains("packing.particles") && Catch::Contains("wrong type"));
  }
  SECTION("range") {
    auto t = packing_table();
    t["materials"]["glass"].as_table()->insert_or_assign("density", -5.0);
    const auto msg = error_of(t);
    CHECK_THAT(msg, Catch::Contains("materials.glass.density") && Catch::Contains("out of range") &&
                        Catch::Contains("kg/m3"));
  }
  SECTION("NaN") {
    auto t = packing_table();
    t["pairs"][0].as_table()->insert_or_assign("friction",
                                               std::numeric_limits<double>::quiet_NaN());
    CHECK_THAT(error_of(t), Catch::Contains("pairs[0].friction") && Catch::Contains("finite"));
  }
  SECTION("choice") {
    CHECK_THAT(error_of(packing_table(), {{"dem.contact.rolling", "epsd3"}}),
               Catch::Contains("epsd2") && Catch::Contains("dem.contact.rolling"));
  }
  SECTION("missing required") {
    auto t = packing_table();
    t["packing"].as_table()->erase("material");
    CHECK_THAT(error_of(t), Catch::Contains("missing key 'packing.material'"));
  }
  SECTION("list length") {
    CHECK_THAT(error_of(packing_table(), {{"dem.gravity", "[0.0, -9.81]"}}),
               Catch::Contains("dem.gravity") && Catch::Contains("expected 3"));
  }
}

TEST_CASE("overrides (--set) reach any key, including bare words and array elements", "[io]") {
  auto s = fullmodel::make_scene(packing_table(), {{"dem.dt", "1e-5"},
                                                   {"dem.contact.rolling", "epsd"},
                                                   {"pairs.0.friction", "0.25"},
                                                   {"packing.diameters", "[0.003, 0.004]"},
                                                   {"packing.mass_fractions", "[0.5, 0.5]"}});
  CHECK(s->root().sub("dem").real("dt") == 1e-5);
  CHECK(s->root().sub("dem").sub("contact").string("rolling") == "epsd");
  CHECK(s->root().list("pairs")[0].real("friction") == 0.25);
  CHECK(s->root().sub("packing").real_list("diameters").size() == 2);
  CHECK_THROWS_AS(io::parse_override("dem.dt"), InputError);
  CHECK_THAT(error_of(packing_table(), {{"dem.nokey", "1"}}), Catch::Contains("dem.nokey"));
  // An array element by its index in brackets is the same key as by its index as a segment.
  const auto bracket = io::parse_override("pairs[0].friction=0.3");
  CHECK(bracket.key == "pairs.0.friction");
  CHECK(bracket.value == "0.3");
  auto b = fullmodel::make_scene(packing_table(), {bracket});
  CHECK(b->root().list("pairs")[0].real("friction") == 0.3);
  CHECK(io::parse_override("impact.particles[12].radius=0.01").key == "impact.particles.12.radius");
  // Without an index, or with one that is not a number, the message names both right forms.
  for (const char* wrong : {"impact.particles[].radius=0.01", "impact.particles[a].radius=0.01",
                            "impact.particles[0.radius=0.01"}) {
    INFO(wrong);
    try {
      io::parse_override(wrong);
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains("impact.particles[0].radius") &&
                                            Catch::Contains("impact.particles.0.radius"));
    }
  }
}

TEST_CASE("unknown scene and TOML syntax errors", "[io]") {
  CHECK_THAT(error_of(toml::parse("scene = \"nosuch\"")), Catch::Contains("known scenes"));
  CHECK_THROWS_WITH(io::read_toml_file("/nonexistent/x.toml"), Catch::Contains("not found"));
}

TEST_CASE("every shipped scene file validates", "[io]") {
  int files = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes")) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path().string());
    CHECK_NOTHROW(fullmodel::load_scene(e.path()));
    ++files;
  }
  CHECK(files >= 3);
}

TEST_CASE("docs/scene_reference.md is the generated key reference", "[io]") {
  // The reference is generated from the schema (beltlab keys --out docs/scene_reference.md): a
  // stale copy would document keys the reader does not accept.
  const auto doc = std::string(BELTLAB_SOURCE_DIR) + "/docs/scene_reference.md";
  std::ifstream is(doc);
  REQUIRE(is.good());
  std::stringstream ss;
  ss << is.rdbuf();
  CHECK(ss.str() == fullmodel::key_reference_markdown());
}
