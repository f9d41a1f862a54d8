// The design problem on the analytic baselines (designer/design_problem, conveyor_designer): the
// main resistance's parts against the resistance models called directly, a constrained optimum
// known in closed form with its active constraint and multiplier, an infeasible design space
// named, the best of several catalogue belts kept.
#include <catch2/catch.hpp>
#include <cmath>

#include "baselines/trough_cross_section.hpp"
#include "core/error.hpp"
#include "designer/catalogue.hpp"
#include "designer/conveyor_designer.hpp"
#include "designer/design_problem.hpp"
#include "tests/designer/synthetic_rom.hpp"

using namespace beltlab;
using namespace beltlab::designer;
using Catch::Matchers::Contains;

namespace {

const std::string kData = std::string(BELTLAB_SOURCE_DIR) + "/data/";

const std::vector<BeltEntry>& belts() {
  static const auto b = read_belt_catalogue(kData + "belts/fabric_ep.toml");
  return b;
}

/// Hettler's rig as the designer's base, lT and F free within the given bounds.
DesignSettings hettler_settings(double f_max, double sag_limit = 0.01) {
  DesignSettings s;
  s.base = designer_test::hettler_rig();
  s.variables = {{"idler_spacing", "trough.idler_spacing", "m", 0.8, 2.0, {}},
                 {"pretension", "trough.pretension", "N", 5000.0, f_max, {}}};
  s.idler = find_idler(read_idler_catalogue(kData + "idlers/idler_classes.toml"), "DIN 108/6204");
  s.sag_ratio_limit = sag_limit;
  s.roll_rotating_mass_kg = 3.5;
  return s;
}

BeltOption base_belt(const DesignSettings& s) {
  BeltOption b;
  b.name = "design file belt";
  b.belt = s.base.belt;
  b.bottom_cover = find_belt(belts(), "EP 630/3", 0.8).bottom_cover;
  b.safety_factor = 8;
  return b;
}

/// q = (m'_B + m'_L) g of Hettler's rig: the belt's 11.5 kg/m2 over 0.8 m and grit of 1400 kg/m3
/// filling the DIN 22101 section of the station.
double hettler_weight_per_metre() {
  const conveyor::ConveyorDesign d = designer_test::hettler_rig();
  const double area = baselines::trough_cross_section(d.trough_geometry()).area_m2;
  return (11.5 * 0.8 + 1400 * area) * 9.81;
}

}  // namespace

TEST_CASE("design problem: the resistance's parts are the resistance models' at the model's loads",
          "[designer]") {
  const DesignSettings s = hettler_settings(30000);
  const DesignProblem p(s, base_belt(s), false);
  const BaselineConveyorModel model;
  const conveyor::ConveyorDesign d = p.design_at({1.25, 12000.0});
  CHECK(d.station.idler_spacing_m == 1.25);
  CHECK(d.operation.pretension_N == 12000.0);
  const ModelOutputs y = model.predict(d);
  const DesignPoint pt = p.evaluate(d, y);
  // Indentation: the middle roll's load over its 0.315 m, a side roll's over the belt's 0.2325 m
  // on it ((0.8 - 0.315) / 2 - 0.01); three rolls per station over lT.
  IndentationInput in;
  in.roll_diameter_m = 0.108;
  in.belt_speed_m_s = 2.0;
  in.cover_thickness_m = 0.002;
  in.normal_load_N = y.mean[kMiddleRollLoad];
  in.load_width_m = 0.315;
  const auto& rubber = find_belt(belts(), "EP 630/3", 0.8).bottom_cover;
  const double middle = indentation_rolling_resistance(in, rubber).resistance_N;
  in.normal_load_N = y.mean[kSideRollLoad];
  in.load_width_m = 0.2325;
  const double side = indentation_rolling_resistance(in, rubber).resistance_N;
  // Exact arithmetic on the same calls: to round-off.
  CHECK(pt.parts.indentation_N_per_m == Approx((middle + 2 * side) / 1.25).epsilon(1e-12));
  // CEMA: 0.00068 x the three rolls' loads + A_i per set (2.3 lbf, the catalogue's 10.2309 N),
  // over lT.
  const double cema = 0.00068 * (y.mean[kMiddleRollLoad] + 2 * y.mean[kSideRollLoad]) + 10.2309;
  CHECK(pt.parts.idler_rotating_N_per_m == Approx(cema / 1.25).epsilon(1e-12));
  CHECK(pt.parts.bulk_flexure_N_per_m == Approx(y.mean[kBulkFlexure] / 1.25).epsilon(1e-12));
  // The DIN sag (q lT / 8 F) and DIN 22101's carrying-side F'_H = f g (3 m_roll / lT + m'_B +
  // m'_L), f = 0.02: to round-off.
  const double q = hettler_weight_per_metre();
  CHECK(pt.din_sag_ratio == Approx(q * 1.25 / (8 * 12000)).epsilon(1e-9));
  CHECK(pt.din22101_N_per_m == Approx(0.02 * (9.81 * 3 * 3.5 / 1.25 + q)).epsilon(1e-9));
  CHECK(pt.stations_per_100m == Approx(80.0));
}

TEST_CASE(
    "designer: a constrained optimum known in closed form, its active constraint and "
    "multiplier",
    "[designer]") {
  // On the baselines the main resistance falls with the pretension (flexure ~ F^-0.8, nothing
  // else depends on it) and, below lT ~ 1.9 m, with the idler spacing (the seal drag per
  // station spread over more belt outweighs the flexure's and indentation's growth). With
  // F <= 12 kN the optimum is therefore F* = 12 kN on its bound and lT* where the DIN 22101 sag
  // reaches its limit: q lT* / (8 F*) = 0.01, lT* = 0.08 F* / q = 0.897 m.
  const DesignSettings s = hettler_settings(12000);
  const BaselineConveyorModel model;
  DesignOptions o;
  o.pareto_points = 0;
  const DesignSummary r = optimise_design(s, base_belt(s), {base_belt(s)}, model, o);
  REQUIRE(r.feasible());
  const BeltOptimum& b = r.optimum();
  INFO(b.summary.FullReport());
  const double q = hettler_weight_per_metre();
  const double lT = 0.08 * 12000 / q;
  // COBYLA to x_tolerance_rel 1e-10 on a constraint met to 1e-8 of its scale: lT to 1e-6.
  CHECK(b.summary.x[0] == Approx(lT).epsilon(1e-6));
  CHECK(b.summary.x[1] == Approx(12000).epsilon(1e-9));
  REQUIRE(b.summary.constraints[0].name == "sag ratio, DIN 22101 (q lT / 8 F)");
  CHECK(b.summary.constraints[0].active);
  for (std::size_t i = 1; i < b.summary.constraints.size(); ++i)
    CHECK_FALSE(b.summary.constraints[i].active);
  CHECK(b.summary.variables[1].at_upper);

  // The multipliers from the KKT condition: lambda dg/dlT = -df/dlT with dg/dlT = q / (8 F),
  // mu = -df/dF - lambda dg/dF with dg/dF = -q lT / (8 F^2); df from central differences of the
  // problem itself (h = 1e-4 m and 1 N: truncation ~ h^2 f''' / 6 below 1e-7 relative).
  const DesignProblem p(s, base_belt(s), false);
  const auto f = [&](double l, double F) {
    const auto d = p.design_at({l, F});
    return p.evaluate(d, model.predict(d)).objective;
  };
  const double dfdl = (f(lT + 1e-4, 12000) - f(lT - 1e-4, 12000)) / 2e-4;
  const double dfdF = (f(lT, 12001) - f(lT, 11999)) / 2;
  REQUIRE(dfdl < 0);  // the premise: the spacing would grow without the sag limit
  const double lambda = -dfdl / (q / (8 * 12000));
  const double mu = -dfdF + lambda * q * lT / (8 * 12000.0 * 12000.0);
  // The optimiser's own gradients are central differences of 1e-6 of the range at its x (lT to
  // 1e-6): the multipliers agree to 1e-4.
  CHECK(b.summary.constraints[0].multiplier == Approx(lambda).epsilon(1e-4));
  CHECK(b.summary.constraints[0].sensitivity == Approx(-lambda).epsilon(1e-4));
  CHECK(b.summary.variables[1].bound_multiplier == Approx(mu).epsilon(1e-3));
  // The breakdown at the optimum is the design point's.
  CHECK(b.point.objective == Approx(b.summary.objective).epsilon(1e-12));
  CHECK(b.point.din_sag_ratio == Approx(0.01).epsilon(1e-7));
}

TEST_CASE("designer: an infeasible design space is reported, naming the constraint", "[designer]") {
  // A sag limit of 0.002 cannot hold: the least sag in the box, at lT = 0.8 m and F = 30 kN, is
  // q 0.8 / (8 x 30 kN) = 0.0036.
  const DesignSettings s = hettler_settings(30000, 0.002);
  const BaselineConveyorModel model;
  const DesignSummary r = optimise_design(s, base_belt(s), {base_belt(s)}, model, {});
  CHECK_FALSE(r.feasible());
  const BeltOptimum& b = r.belts.at(0);
  INFO(b.summary.FullReport());
  CHECK(b.summary.termination == OptimizerTermination::kInfeasible);
  REQUIRE(b.summary.violated_constraints.size() == 1);
  CHECK(b.summary.violated_constraints[0] == "sag ratio, DIN 22101 (q lT / 8 F)");
  const double least = hettler_weight_per_metre() * 0.8 / (8 * 30000);
  CHECK(b.summary.max_scaled_violation == Approx((least - 0.002) / 0.002).epsilon(1e-5));
  CHECK(r.pareto.empty());
  CHECK_THAT(r.pareto_note, Contains("no feasible design"));
}

TEST_CASE("designer: every catalogue belt optimised, the best kept, its front swept",
          "[designer]") {
  const DesignSettings s = hettler_settings(30000);
  std::vector<BeltOption> options;
  for (const char* name : {"EP 400/3", "EP 630/3", "EP 1000/5"})
    options.push_back(belt_option_of(find_belt(belts(), name, 0.8), 0.8, 0.002));
  const BaselineConveyorModel model;
  DesignOptions o;
  o.pareto_points = 4;
  const DesignSummary r = optimise_design(s, base_belt(s), options, model, o);
  REQUIRE(r.feasible());
  REQUIRE(r.belts.size() == 3);
  for (const auto& b : r.belts) {
    CHECK(b.summary.feasible);
    CHECK(r.optimum().summary.objective <= b.summary.objective);
  }
  // The lightest belt has the least flexure resistance (Hettler: ~ (F_B + F_L)^1.4): it wins.
  CHECK(r.optimum().belt.name == "EP 400/3");
  // The catalogue belt's own data are on the design: thickness, mass, rating.
  CHECK(r.optimum().point.design.belt.thickness_m == Approx(0.0087));
  CHECK(r.optimum().point.design.belt.rated_tension_N_per_m == Approx(4e5));
  // The sweep: lT held at 100 / n for n from 50 (lT = 2 m) to 125 (0.8 m) stations per 100 m;
  // no sweep point beats the optimum (the sweep's optimiser is the same, on fewer variables).
  REQUIRE(r.pareto.size() == 4);
  CHECK(r.pareto.front().stations_per_100m == Approx(50.0));
  CHECK(r.pareto.back().stations_per_100m == Approx(125.0));
  for (const auto& pt : r.pareto) {
    CHECK(pt.feasible);
    CHECK(pt.main_resistance_N_per_m >= r.optimum().summary.objective * (1 - 1e-9));
  }
  // The fewest stations are never dominated.
  CHECK(r.pareto.front().pareto_optimal);
  // A belt of another width is refused, naming both widths.
  CHECK_THROWS_WITH(belt_option_of(find_belt(belts(), "EP 630/3", 1.0), 0.8, 0.002),
                    Contains("1 m wide") && Contains("0.8 m"));
}
