// The typed conveyor design: its key table against the trough scene's schema, its baseline
// inputs against hand calculations (DIN 22101, seed 001 eq. 1), its checks, and its exact passage
// into a scene table.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "conveyor/conveyor_design.hpp"
#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/scene_config.hpp"

using namespace beltlab;
using Catch::Matchers::Contains;

namespace {
const std::string kScenes = std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/";
}

TEST_CASE("every trough design key is the trough scene's own key, with its unit and range",
          "[conveyor]") {
  const io::SceneSchema& trough = fullmodel::scene_schema("trough");
  const io::SceneSchema& slice = fullmodel::scene_schema("slice");
  for (const auto& k : conveyor::design_keys()) {
    INFO(k.spec.path);
    const io::KeySpec* t = trough.find(k.spec.path);
    CHECK((t != nullptr) == bool(k.scenes & conveyor::kTroughScene));
    CHECK((slice.find(k.spec.path) != nullptr) == bool(k.scenes & conveyor::kSliceScene));
    if (!t) continue;
    CHECK(t->unit == k.spec.unit);
    CHECK(t->range_text() == k.spec.range_text());
    CHECK(t->default_text() == k.spec.default_text());
  }
}

TEST_CASE("the design of the shipped trough scene is Hettler's rig (seed 001 section 2.1)",
          "[conveyor]") {
  const auto scene = fullmodel::load_scene(kScenes + "trough.toml");
  const conveyor::ConveyorDesign d = conveyor::read_design(*scene);
  CHECK(d.belt.width_m == 0.8);
  CHECK(d.station.idler_spacing_m == 1.0);
  CHECK(d.station.troughing_angle_deg == 36.0);
  CHECK(d.station.roll_diameter_m == 0.108);
  CHECK(d.station.roll_length_m == 0.315);
  CHECK(d.operation.pretension_N == 10000.0);
  CHECK(d.operation.belt_speed_m_s == 2.0);
  CHECK(d.operation.gravity_m_s2 == 9.81);
  CHECK(d.bulk.bulk_density_kg_m3 == 1400.0);
  CHECK(d.bulk.internal_friction_angle_deg == 40.0);
  CHECK(d.bulk.wall_friction_angle_deg == 27.0);
  CHECK(d.bulk.surcharge_angle_deg == 15.0);
  std::string why;
  CHECK(d.IsValid(&why));
}

TEST_CASE("baseline inputs of a design against DIN 22101 by hand", "[conveyor]") {
  conveyor::ConveyorDesign d;
  d.station.roll_gap_m = 0.0;  // DIN 22101's closed form has no gap
  d.bulk.fill = 0.8;
  d.operation.pretension_N = 12000;
  d.operation.belt_speed_m_s = 3;
  const conveyor::BaselineInputs b = d.to_baseline_inputs();
  // q_belt = m'' B g: 1150 kg/m3 x 0.01 m x 0.8 m x 9.81.
  CHECK(b.belt_weight_N_per_m == Approx(1150 * 0.01 * 0.8 * 9.81).epsilon(1e-14));
  // DIN 22101: b = 0.9 B - 0.05, A1 = 1/4 [l_M + (b - l_M) cos l]^2 tan beta,
  // A2 = [l_M + (b - l_M)/2 cos l] (b - l_M)/2 sin l, with l_M = 0.315, l = 36, beta = 15 deg.
  const double B = 0.8, lM = 0.315, bw = 0.9 * B - 0.05, lam = 36 * M_PI / 180,
               beta = 15 * M_PI / 180;
  const double A1 = 0.25 * std::pow(lM + (bw - lM) * std::cos(lam), 2) * std::tan(beta);
  const double A2 = (lM + 0.5 * (bw - lM) * std::cos(lam)) * 0.5 * (bw - lM) * std::sin(lam);
  // Rounding only (the same formulas in another order): 1e-12.
  CHECK(b.cross_section.area_m2 == Approx(A1 + A2).epsilon(1e-12));
  CHECK(b.bulk_weight_N_per_m == Approx(1400 * 0.8 * (A1 + A2) * 9.81).epsilon(1e-12));
  // Seed 001 eq. (1): z = (q_belt + q_bulk) lT^2 / (8 Fpre).
  const auto sag = conveyor::din_sag(b);
  CHECK(sag.max_sag_m ==
        Approx((b.belt_weight_N_per_m + b.bulk_weight_N_per_m) * 1.0 / (8 * 12000)).epsilon(1e-14));
  // Hettler eq. (3)-(4): 1.321 F^-0.8 (F_B + F_L)^1.4 (0.9 + 0.1 v).
  const double u3 = 1.321 * std::pow(12000.0, -0.8) *
                    std::pow(b.belt_weight_N_per_m + b.bulk_weight_N_per_m, 1.4);
  CHECK(conveyor::hettler_flexure_resistance_N(b) == Approx(u3 * (0.9 + 0.1 * 3)).epsilon(1e-12));
  CHECK(conveyor::hettler_flexure(b).total_N == Approx(u3 * (0.9 + 0.1 * 3)).epsilon(1e-12));
  CHECK(conveyor::hettler_flexure(b).bulk_N ==
        Approx(u3 * (0.9 + 0.1 * 3) * 18.0 / 23.0).epsilon(1e-12));
  // Krause-Hettler takes the design's station, bulk and the belt's weight.
  CHECK(b.krause_hettler.include_belt_weight);
  CHECK(b.krause_hettler.belt_mass_per_area_kg_m2 == Approx(11.5).epsilon(1e-14));
  CHECK(b.krause_hettler.idler_spacing_m == 1.0);
}

TEST_CASE("an impossible design is refused, naming the key and the allowed range", "[conveyor]") {
  const auto refused = [](conveyor::ConveyorDesign d) {
    std::string why;
    CHECK_FALSE(d.IsValid(&why));
    CHECK_THROWS_AS(d.to_baseline_inputs(), InputError);
    return why;
  };
  conveyor::ConveyorDesign d;
  d.belt.width_m = 1.2;  // three rolls of 0.315 m and two gaps reach 0.965 m
  CHECK_THAT(refused(d), Contains("belt.width") && Contains("3 trough.roll.length"));
  d = {};
  d.bulk.wall_friction_angle_deg = 45;
  CHECK_THAT(refused(d), Contains("bulk.wall_friction_angle") && Contains("at most"));
  d = {};
  d.operation.belt_speed_m_s = 40;  // m'_B v^2 = 9.2 kg/m x 1600 = 14.7 kN > 10 kN
  CHECK_THAT(refused(d), Contains("trough.pretension") && Contains("m'_B v^2"));
  d = {};
  d.bulk.free_edge_m = 0.3;  // no bulk left on the side rolls
  CHECK_THAT(refused(d), Contains("bulk.free_edge"));
  d = {};
  d.station.idler_spacing_m = -1;
  CHECK_THAT(refused(d), Contains("trough.idler_spacing") && Contains("(0, 100]"));
  d = {};
  d.belt.vxy = 0.7;  // vxy^2 = 0.49 above Ex / Ey = 0.315: not positive definite
  d.belt.Ey_Pa = 2e9;
  CHECK_THAT(refused(d), Contains("belt.vxy"));
}

TEST_CASE("a design enters a trough scene value for value and comes back exactly", "[conveyor]") {
  conveyor::ConveyorDesign d;
  // Values a %g text would round (6 significant digits).
  d.station.idler_spacing_m = 1.2345678901234567;
  d.operation.pretension_N = 12345.678901234567;
  d.operation.belt_speed_m_s = 2.718281828459045;
  d.belt.Ex_Pa = 6.283185307179586e8;
  d.bulk.fill = 0.7071067811865476;
  const toml::table t = conveyor::to_trough_scene(d, io::read_scene_file(kScenes + "trough.toml"));
  const auto scene = fullmodel::make_scene(t);
  const conveyor::ConveyorDesign back = conveyor::read_design(*scene);
  for (const auto& k : conveyor::design_keys()) {
    if (!(k.scenes & conveyor::kTroughScene)) continue;
    INFO(k.spec.path);
    CHECK(conveyor::design_value(back, k.spec.path) == conveyor::design_value(d, k.spec.path));
  }
  // The template's fidelity keys stay.
  CHECK(scene->root().sub("dem").real("rayleigh_fraction") == 0.2);
  // Not a trough scene: refused.
  CHECK_THROWS_WITH(conveyor::to_trough_scene(d, io::read_toml_file(kScenes + "repose.toml")),
                    Contains("trough scene table was expected"));
}

TEST_CASE("design keys: unknown paths are named, values set by path", "[conveyor]") {
  conveyor::ConveyorDesign d;
  conveyor::set_design_value(d, "trough.pretension", 7000);
  CHECK(d.operation.pretension_N == 7000);
  CHECK(conveyor::design_value(d, "belt.Dy") == 3.0);
  CHECK_THROWS_WITH(conveyor::set_design_value(d, "station.idler_spacing", 1),
                    Contains("not a design key") && Contains("trough.idler_spacing"));
}
