// Setting a value at a dotted path of a TOML table: the tables on the way made where missing, and
// the message of a path that runs through a value, for each writer that sets values so (--set
// overrides, a design's value in a scene).
#include <catch2/catch.hpp>

#include <functional>
#include <string>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/toml_paths.hpp"

using namespace beltlab;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

}  // namespace

TEST_CASE("toml paths: the tables on the way are made, the ones there kept", "[io]") {
  toml::table t = toml::parse("[trough]\nidler_spacing = 1.0\n");
  io::parent_table(t, {"trough", "roll", "diameter"}, "x").insert_or_assign("diameter", 0.108);
  CHECK(t["trough"]["roll"]["diameter"].value<double>() == 0.108);
  CHECK(t["trough"]["idler_spacing"].value<double>() == 1.0);
  // A path of one segment: the table itself.
  CHECK(&io::parent_table(t, {"seed"}, "x") == &t);
  conveyor::set_value(t, "belt.width", 0.8);
  CHECK(t["belt"]["width"].value<double>() == 0.8);
  io::apply_overrides(t, {io::parse_override("bulk.fill=0.5")});
  CHECK(t["bulk"]["fill"].value<double>() == 0.5);
}

TEST_CASE("toml paths: a path through a value names the path and the segment", "[io]") {
  toml::table t = toml::parse("trough = 3\n");
  CHECK(message_of([&] {
          io::parent_table(t, {"trough", "roll", "diameter"}, "'key'");
        }) == "'key': 'trough' is a value, not a table");
  CHECK(message_of([&] { conveyor::set_value(t, "trough.idler_spacing", 1.0); }) ==
        "'trough.idler_spacing': 'trough' is a value, not a table");
  CHECK(message_of([&] { io::apply_overrides(t, {io::parse_override("trough.pretension=1")}); }) ==
        "--set trough.pretension: 'trough' is a value, not a table");
  CHECK(t["trough"].value<int64_t>() == 3);
}
