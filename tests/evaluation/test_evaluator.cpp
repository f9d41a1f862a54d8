// The shared evaluator: outputs checked against the scene's declared results before any run,
// parameters set as exact doubles, one run and a batch giving the same evaluations.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "evaluation/evaluator.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/scene_config.hpp"

using namespace beltlab;
using Catch::Matchers::Contains;

namespace {

const std::string kScenes = std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/";

/// A packing of 40 spheres settling for 20 ms: a run in well under a second.
toml::table tiny_packing() {
  toml::table t = io::read_toml_file(kScenes + "packing.toml");
  io::apply_overrides(t, {io::parse_override("packing.particles=40"),
                          io::parse_override("packing.box_size=[0.03, 0.03, 0.06]"),
                          io::parse_override("packing.fill_top=0.05"),
                          io::parse_override("packing.settle_time=0.02"),
                          io::parse_override("packing.measure_time=0.005")});
  return t;
}

}  // namespace

TEST_CASE("an evaluator refuses outputs the scene does not declare, before any run",
          "[evaluation]") {
  CHECK_THROWS_WITH(
      evaluation::KeyEvaluator(tiny_packing(), "packing.toml", {}, {"angle_of_repose_deg"}, {}),
      Contains("declares no result 'angle_of_repose_deg'") && Contains("packing_fraction"));
  CHECK_THROWS_WITH(
      evaluation::KeyEvaluator(tiny_packing(), "packing.toml", {{"e", {"pairs.0.restitutionn"}}},
                               {"packing_fraction"}, {}),
      Contains("not a real-valued key"));
  CHECK_THROWS_WITH(
      evaluation::KeyEvaluator(tiny_packing(), "packing.toml", {{"e", {"pairs.5.restitution"}}},
                               {"packing_fraction"}, {}),
      Contains("not an element of its array"));
  evaluation::EvaluatorOptions bad;
  bad.threads = 0;
  CHECK_THROWS_WITH(
      evaluation::KeyEvaluator(tiny_packing(), "packing.toml", {}, {"packing_fraction"}, bad),
      Contains("threads = 0"));
}

TEST_CASE("an evaluator sets parameters as exact doubles; a batch gives what single runs give",
          "[evaluation]") {
  const evaluation::KeyEvaluator e(tiny_packing(), "packing.toml",
                                   {{"restitution", {"pairs.0.restitution"}}},
                                   {"packing_fraction", "coordination_number"}, {});
  // 0.6123456789012345 has 16 significant digits; a %g override text would carry 6.
  const double value = 0.6123456789012345;
  const toml::table t = e.scene_table({value});
  CHECK(fullmodel::make_scene(t)->root().list("pairs")[0].real("restitution") == value);
  CHECK_THROWS_WITH(e.scene_table({0.5, 0.6}), Contains("2 parameter values given, 1 expected"));

  const evaluation::Evaluation one = e.evaluate({value}, 5);
  CHECK(one.output("packing_fraction").unit == "-");
  // A solid fraction: above 0, below the densest packing of equal spheres.
  CHECK(one.output("packing_fraction").value > 0);
  CHECK(one.output("packing_fraction").value < 0.74);
  CHECK(std::isnan(one.output("packing_fraction").std_error));  // the scene gives none
  CHECK_THROWS_WITH(one.output("bed_height_m"), Contains("was not asked for"));
  CHECK(one.record.scene == "packing");

  std::vector<evaluation::Evaluation> batch(2);
  e.evaluate_all({{{value}, 5}, {{0.9}, 6}},
                 [&](size_t i, evaluation::Evaluation&& ev, std::exception_ptr error) {
                   REQUIRE_FALSE(error);
                   batch[i] = std::move(ev);
                 });
  // The same scene, seed and thread count: the same run to the bit.
  CHECK(batch[0].output("packing_fraction").value == one.output("packing_fraction").value);
  CHECK(batch[0].output("coordination_number").value == one.output("coordination_number").value);
  CHECK(batch[1].parameters == std::vector<double>{0.9});
}

TEST_CASE("a design evaluator runs design keys in a trough template", "[evaluation]") {
  const toml::table trough = io::read_scene_file(kScenes + "trough.toml");
  CHECK_THROWS_WITH(evaluation::DesignEvaluator({}, trough, "trough.toml", {"belt.rated_tension"},
                                                {"load_ratio"}, {}),
                    Contains("design-only key"));
  const evaluation::DesignEvaluator e({}, trough, "trough.toml",
                                      {"trough.idler_spacing", "trough.pretension"},
                                      {"load_ratio", "sag_ratio", "middle_normal_N"}, {});
  const toml::table t = e.scene_table({1.3333333333333333, 17777.777777777777});
  const auto scene = fullmodel::make_scene(t);
  CHECK(scene->root().sub("trough").real("idler_spacing") == 1.3333333333333333);
  CHECK(scene->root().sub("trough").real("pretension") == 17777.777777777777);
  // An invalid design is refused before a run, naming its key.
  CHECK_THROWS_WITH(e.scene_table({1.0, -5.0}), Contains("trough.pretension"));
}
