// Krause-Hettler idler loads (baselines/krause_hettler.hpp): a hand computation for Hettler's rig,
// limiting cases, force equilibrium and input checks.
#include <catch2/catch.hpp>
#include <cmath>
#include <initializer_list>

#include "baselines/input_checks.hpp"
#include "baselines/krause_hettler.hpp"
#include "baselines/roll_bearing_forces.hpp"
#include "core/error.hpp"

using namespace beltlab::baselines;
using Catch::Matchers::Contains;

namespace {

// Hettler's rig with grit (seed 001 section 2.1; data/rigs/hettler_rig.toml): B = 0.8 m,
// l_M = l_S = 0.315 m, gap 0.01 m, lambda = 36 deg, free edge 0.065 m (DIN), beta = 15 deg,
// rho = 1400 kg/m3, phi = 40 deg, delta = 27 deg, lT = 1 m, passive (the default).
KrauseHettlerInput hettler_rig() {
  return KrauseHettlerInput{};
}

// Vertical force balance of the roll forces on the bulk over lT (the axial force of a side roll
// is the wall shear; it has a vertical part too): F_m + 2 (F_s cos lambda + F_ax sin lambda).
double vertical_roll_forces(const KrauseHettlerLoads& r) {
  const auto& c = r.section;
  return r.middle_roll_normal_n +
         2 * (r.side_roll_normal_n * c.cos_lambda + r.side_roll_axial_n * c.sin_lambda);
}

}  // namespace

TEST_CASE("Krause-Hettler loads of Hettler's rig match a hand computation", "[baselines]") {
  // The defaults of KrauseHettlerInput are Hettler's rig; the test pins them.
  const auto in = hettler_rig();
  REQUIRE(in.trough.belt_width_m == 0.8);
  REQUIRE(in.trough.troughing_angle_deg == 36.0);
  REQUIRE(in.stress_state == StressState::Passive);
  const auto r = krause_hettler_loads(in);
  // Hand computation (6 significant digits carried; sin 36 = 0.587785, cos 36 = 0.809017,
  // tan 15 = 0.267949, tan 27 = 0.509525, sin 40 = 0.642788):
  //  a    = (0.315 + 0.01)/2                 = 0.1625 m   flat half-width (bend mid-gap)
  //  xi_e = 0.4 - 0.1625 - 0.065             = 0.1725 m   loaded belt on a side roll
  //  y_e  = 0.1625 + 0.1725 cos 36           = 0.302055 m
  //  z_e  = 0.1725 sin 36                    = 0.101393 m
  //  A1   = y_e^2 tan 15                     = 0.024447 m2
  //  A2   = (a + y_e) z_e                    = 0.047103 m2
  //  A    = 0.071550 m2;  rho g A = 1400 9.81 0.071550 = 982.66 N/m
  //  K_p  = (1 + 0.642788)/(1 - 0.642788)   = 4.59891
  //  c_n  = cos^2 36 + K_p sin^2 36          = 0.654508 + 4.59891 0.345492 = 2.24339
  //  c_t  = (1 - K_p) sin 36 cos 36          = -1.71138, beyond the cap tan 27 c_n = 1.14307,
  //         so c_t = -1.14307 (the bulk pushes the belt up-slope: axial force < 0)
  //  h_bend = z_e + (y_e - a) tan 15         = 0.138787 m; h_centre = z_e + y_e tan 15 = 0.182328 m
  //  int h dxi (side) = h_bend xi_e / 2      = 0.0119704 m2
  //  int h dy (middle) = a (h_centre + h_bend) = 0.0521813 m2
  //  F_side  = rho g c_n int h dxi lT        = 13734 2.24339 0.0119704 = 368.82 N
  //  F_axial = rho g c_t int h dxi lT        = -187.92 N
  //  excess per side = (c_n cos 36 + c_t sin 36 - cos 36) int h dxi = 0.334049 0.0119704 =
  //  0.00399874 F_middle = rho g (0.0521813 - 2 0.00399874) lT = 13734 0.0441838 = 606.82 N zeta =
  //  606.82 / 368.82 = 1.6453 bearings: line load at the bend w_b = rho g c_n h_bend lT = 4276.12
  //  N/m, at the roll's inner end (xi = 5 mm) 4152.18 N/m; strip over the half gap (4276.12 +
  //  4152.18)/2 0.005 = 21.07 N; on the roll a triangle over 0.1675 m: 347.75 N at 0.1675/3 from
  //  the inner end, so outer = 347.75 0.05583 / 0.315 = 61.64 N, inner = 21.07 + 347.75 - 61.64 =
  //  307.18 N.
  // Tolerance: 1e-4 relative, the rounding of the hand computation (6 digits, ~1e-5 per step).
  const double tol = 1e-4;
  CHECK(r.section.area_m2 == Approx(0.071550).epsilon(tol));
  CHECK(r.bulk_weight_n == Approx(982.66).epsilon(tol));
  CHECK(r.lateral_stress_ratio == Approx(4.59891).epsilon(tol));
  CHECK(r.side_roll_normal_n == Approx(368.82).epsilon(tol));
  CHECK(r.side_roll_axial_n == Approx(-187.92).epsilon(tol));
  CHECK(r.middle_roll_normal_n == Approx(606.82).epsilon(tol));
  CHECK(r.load_ratio == Approx(1.6453).epsilon(tol));
  CHECK(r.side_inner_bearing_n == Approx(307.18).epsilon(tol));
  CHECK(r.side_outer_bearing_n == Approx(61.64).epsilon(tol));
  CHECK(r.wall_friction_capped);
  CHECK(r.wall_shear_ratio == Approx(1.71138 / 2.24339).epsilon(tol));
  // The bearings share the side roll's normal force (lever rule); round-off only.
  CHECK(r.side_inner_bearing_n + r.side_outer_bearing_n ==
        Approx(r.side_roll_normal_n).epsilon(1e-12));
}

TEST_CASE("Krause-Hettler roll forces carry the bulk weight of DIN 22101's section over lT",
          "[baselines]") {
  // The weight the rolls carry is computed here on its own, from DIN 22101's cross section
  // (rolls without gap, l_M = 0.315 m, b = 0.9 B - 0.05 = 0.67 m, beta = 15 deg):
  //   A1 = 1/4 [l_M + (b - l_M) cos lambda]^2 tan beta,
  //   A2 = [l_M + (b - l_M)/2 cos lambda] (b - l_M)/2 sin lambda,
  // and W = rho g (A1 + A2) lT. The roll forces' vertical sum must equal it in every stress
  // state: a wrong section, a lost side part or a wrong projection of the wall shear shows.
  // Tolerance 1e-12 relative: the two are the same quantity written in other terms, so only
  // round-off of a few dozen operations remains (~1e-15 each).
  const double l_m = 0.315, b = 0.9 * 0.8 - 0.05, beta = 15.0 * M_PI / 180;
  const double rho = 1400, g = 9.81, l_t = 1.2;
  for (double lambda_deg : {0.0, 20.0, 36.0, 45.0, 60.0}) {
    const double lambda = lambda_deg * M_PI / 180;
    const double a1 = 0.25 * std::pow(l_m + (b - l_m) * std::cos(lambda), 2) * std::tan(beta);
    const double a2 =
        (l_m + 0.5 * (b - l_m) * std::cos(lambda)) * 0.5 * (b - l_m) * std::sin(lambda);
    const double weight_n = rho * g * (a1 + a2) * l_t;
    for (auto state : {StressState::Active, StressState::Passive, StressState::AtRest,
                       StressState::Hydrostatic}) {
      auto in = hettler_rig();
      in.trough.troughing_angle_deg = lambda_deg;
      in.trough.roll_gap_m = 0;
      in.stress_state = state;
      in.idler_spacing_m = l_t;
      REQUIRE(in.bulk.bulk_density_kg_m3 == rho);
      REQUIRE(in.gravity_m_s2 == g);
      const auto r = krause_hettler_loads(in);
      INFO("lambda " << lambda_deg << " state " << stress_state_name(state));
      CHECK(vertical_roll_forces(r) == Approx(weight_n).epsilon(1e-12));
    }
  }
}

TEST_CASE("the cross section is DIN 22101's when the rolls have no gap", "[baselines]") {
  // DIN 22101 with l_M = 0.315 m, b = 0.9 B - 0.05 = 0.67 m, lambda = 36, beta = 15 deg:
  //  A1 = 1/4 [l_M + (b - l_M) cos 36]^2 tan 15 = 1/4 (0.315 + 0.355 0.809017)^2 0.267949
  //     = 1/4 0.602201^2 0.267949 = 0.0242929 m2
  //  A2 = [l_M + (b - l_M)/2 cos 36] (b - l_M)/2 sin 36 = 0.458600 0.1775 0.587785 = 0.0478466 m2
  // Tolerance 1e-5 relative (hand rounding to 6 digits).
  auto g = hettler_rig().trough;
  g.roll_gap_m = 0;
  const auto c = trough_cross_section(g);
  CHECK(c.roof_area_m2 == Approx(0.0242929).epsilon(1e-5));
  CHECK(c.trough_area_m2 == Approx(0.0478466).epsilon(1e-5));
  CHECK(din_free_belt_edge_m(0.8) == Approx(0.065).epsilon(1e-12));
}

TEST_CASE("hydrostatic K = 1: no wall shear, each roll carries its own overburden", "[baselines]") {
  // With K = 1 the stress is isotropic: p_n = rho g h on every belt element and tau = 0, so
  //  F_side   = rho g int h dxi lT = 13734 0.0119704 = 164.40 N   (hand values of the rig above)
  //  F_middle = rho g int h dy  lT = 13734 0.0521813 = 716.66 N
  // whatever the wall friction. Tolerance 1e-4 (hand rounding).
  for (double delta : {0.0, 27.0, 40.0}) {
    auto in = hettler_rig();
    in.stress_state = StressState::Hydrostatic;
    in.bulk.wall_friction_angle_deg = delta;
    const auto r = krause_hettler_loads(in);
    CHECK(r.lateral_stress_ratio == 1.0);
    CHECK(r.side_roll_axial_n == 0.0);
    CHECK_FALSE(r.wall_friction_capped);
    CHECK(r.side_roll_normal_n == Approx(164.40).epsilon(1e-4));
    CHECK(r.middle_roll_normal_n == Approx(716.66).epsilon(1e-4));
  }
}

TEST_CASE("flat belt (lambda = 0): K does not matter, each roll carries the bulk above it",
          "[baselines]") {
  // On a flat belt the side rolls are horizontal: p_n = sigma_v whatever K, no shear. The bulk
  // is the DIN roof only (a triangle of half-width y_e = a + xi_e = 0.335 m, slope 15 deg):
  //  h(y) = (0.335 - y) tan 15; middle column |y| <= 0.1625:
  //  int h dy = 2 [0.335 0.1625 - 0.1625^2/2] tan 15 = 2 0.0412344 0.267949 = 0.0220974 m2
  //  side: h_bend = 0.1725 tan 15 = 0.0462212 m; int h dxi = 0.0462212 0.1725 / 2 = 0.00398658 m2
  //  F_middle = 13734 0.0220974 = 303.49 N, F_side = 13734 0.00398658 = 54.752 N.
  // Tolerance 1e-4 (hand rounding); between the states 1e-12 (the same arithmetic, K times 0).
  auto in = hettler_rig();
  in.trough.troughing_angle_deg = 0;
  in.stress_state = StressState::Active;
  const auto active = krause_hettler_loads(in);
  in.stress_state = StressState::Passive;
  const auto passive = krause_hettler_loads(in);
  CHECK(passive.middle_roll_normal_n == Approx(active.middle_roll_normal_n).epsilon(1e-12));
  CHECK(passive.side_roll_normal_n == Approx(active.side_roll_normal_n).epsilon(1e-12));
  CHECK(passive.side_roll_axial_n == 0.0);
  CHECK(passive.middle_roll_normal_n == Approx(303.49).epsilon(1e-4));
  CHECK(passive.side_roll_normal_n == Approx(54.752).epsilon(1e-4));
  CHECK(passive.middle_roll_normal_n + 2 * passive.side_roll_normal_n ==
        Approx(passive.bulk_weight_n).epsilon(1e-12));
}

TEST_CASE("below the wall friction cap K only splits the side load into normal and shear",
          "[baselines]") {
  // With delta = phi = 40 deg the Rankine shear of the active and at-rest states stays below
  // tan(delta) p_n (shear ratios 0.51 and 0.42 < 0.839), so p_n cos + tau sin = sigma_v cos and
  // the middle roll carries exactly its column, 716.66 N, for both; the side normal load is
  // larger for the larger K. Tolerance 1e-12 between the two states (the same column integral).
  auto in = hettler_rig();
  in.bulk.wall_friction_angle_deg = 40;
  in.stress_state = StressState::Active;
  const auto active = krause_hettler_loads(in);
  in.stress_state = StressState::AtRest;
  const auto at_rest = krause_hettler_loads(in);
  CHECK_FALSE(active.wall_friction_capped);
  CHECK_FALSE(at_rest.wall_friction_capped);
  CHECK(active.middle_roll_normal_n == Approx(at_rest.middle_roll_normal_n).epsilon(1e-12));
  CHECK(active.middle_roll_normal_n == Approx(716.66).epsilon(1e-4));
  CHECK(at_rest.side_roll_normal_n > active.side_roll_normal_n);
  CHECK(active.side_roll_axial_n > 0);  // the loosened bulk drags the belt down-slope
}

TEST_CASE("the passive state loads the side rolls more than the active one", "[baselines]") {
  // Seed 001: Krause-Hettler's load ratio is much smaller than measured, its side roll load
  // higher; of the states only the passive one lowers zeta (header of krause_hettler.hpp).
  auto in = hettler_rig();
  in.stress_state = StressState::Active;
  const auto active = krause_hettler_loads(in);
  const auto passive = krause_hettler_loads(hettler_rig());
  CHECK(passive.load_ratio < active.load_ratio);
  CHECK(passive.side_inner_bearing_n > active.side_inner_bearing_n);
  in.stress_state = StressState::Custom;
  in.lateral_stress_ratio = passive.lateral_stress_ratio;
  CHECK(krause_hettler_loads(in).middle_roll_normal_n ==
        Approx(passive.middle_roll_normal_n).epsilon(1e-12));
}

TEST_CASE("the belt weight option adds exactly the belt's weight", "[baselines]") {
  // Belt 11.5 kg/m2 x 9.81 x 0.8 m x 1 m = 90.252 N over lT; the balance of the roll forces then
  // holds with bulk + belt. Tolerance 1e-12 (exact in the formulas, round-off only).
  auto in = hettler_rig();
  const auto bulk_only = krause_hettler_loads(in);
  in.include_belt_weight = true;
  in.belt_mass_per_area_kg_m2 = 11.5;
  const auto r = krause_hettler_loads(in);
  CHECK(r.belt_weight_n == Approx(90.252).epsilon(1e-12));
  CHECK(vertical_roll_forces(r) == Approx(r.bulk_weight_n + r.belt_weight_n).epsilon(1e-12));
  CHECK(r.side_inner_bearing_n + r.side_outer_bearing_n ==
        Approx(r.side_roll_normal_n).epsilon(1e-12));
  // The centre roll gets the flat belt, 11.5 9.81 0.325 = 36.665 N, on top of the bulk.
  CHECK(r.middle_roll_normal_n - bulk_only.middle_roll_normal_n == Approx(36.665).epsilon(1e-4));
}

TEST_CASE("lever rule for a roll under a linear line load", "[baselines]") {
  // Uniform 100 N/m over the whole 0.3 m span: 30 N, half on each bearing (symmetric).
  auto f = bearing_forces_linear_load(0.3, 0.0, 0.3, 100, 100);
  CHECK(f.inner_n == Approx(15.0).epsilon(1e-12));
  CHECK(f.outer_n == Approx(15.0).epsilon(1e-12));
  // Triangle 100 -> 0 N/m over the span: 15 N at L/3 from the inner end -> 10 N inner, 5 N outer.
  f = bearing_forces_linear_load(0.3, 0.0, 0.3, 100, 0);
  CHECK(f.inner_n == Approx(10.0).epsilon(1e-12));
  CHECK(f.outer_n == Approx(5.0).epsilon(1e-12));
  // Uniform load on the middle third [0.1, 0.2]: symmetric, 5 N each.
  f = bearing_forces_linear_load(0.3, 0.1, 0.2, 100, 100);
  CHECK(f.inner_n == Approx(5.0).epsilon(1e-12));
  CHECK(f.outer_n == Approx(5.0).epsilon(1e-12));
  CHECK_THROWS_AS(bearing_forces_linear_load(0.3, 0.1, 0.4, 1, 1), beltlab::InputError);
}

TEST_CASE("bad Krause-Hettler input throws InputError naming the parameter and range",
          "[baselines]") {
  auto expect = [](KrauseHettlerInput in, const char* name) {
    try {
      krause_hettler_loads(in);
      FAIL("no InputError for " << name);
    } catch (const beltlab::InputError& e) {
      CHECK_THAT(e.what(), Contains(name));
    }
  };
  auto in = hettler_rig();
  in.trough.belt_width_m = -0.8;
  expect(in, "belt_width_m");
  in = hettler_rig();
  in.trough.troughing_angle_deg = 95;
  expect(in, "troughing_angle_deg");
  in = hettler_rig();
  in.trough.free_belt_edge_m = 0.3;  // leaves nothing on the side rolls
  expect(in, "free_belt_edge_m");
  in = hettler_rig();
  in.trough.belt_width_m = 1.6;  // the belt would overhang the side rolls
  expect(in, "belt_width_m");
  in = hettler_rig();
  in.bulk.wall_friction_angle_deg = 45;  // > phi
  expect(in, "wall_friction_angle_deg");
  in = hettler_rig();
  in.idler_spacing_m = 0;
  expect(in, "idler_spacing_m");
  in = hettler_rig();
  in.stress_state = StressState::Custom;  // no K given
  expect(in, "lateral_stress_ratio");
  in = hettler_rig();
  in.include_belt_weight = true;  // without the belt's mass
  expect(in, "belt_mass_per_area_kg_m2");
  in = hettler_rig();
  in.trough.troughing_angle_deg = 0;
  in.trough.surcharge_angle_deg = 0;  // no bulk at all
  expect(in, "surcharge_angle_deg");
  CHECK_THROWS_AS(stress_state_from_name("loose"), beltlab::InputError);
}
