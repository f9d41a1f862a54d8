// The shear cell: the Schulze evaluation of a yield locus against the Mohr-circle construction
// done by hand, the steady friction of sheared sphere packings against published DEM and
// experiments, and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/scenes/yield_locus.hpp"

using namespace beltlab;
using fullmodel::StressPoint;

namespace {
constexpr double kDeg = M_PI / 180;
StressPoint point(double sigma, double tau, double tau_error = 10.0, double sigma_error = 0.0) {
  return {sigma, sigma_error, tau, tau_error};
}
}  // namespace

TEST_CASE("a cohesionless yield locus through its pre-shear point: phi_e = phi_lin",
          "[shear_cell]") {
  const double m = std::tan(30 * kDeg), sp = 2000;
  const auto e = fullmodel::evaluate_yield_locus(
      point(sp, m * sp), {point(500, m * 500), point(1000, m * 1000), point(1500, m * 1500)});
  // Exact data: only round-off (the construction's double root) separates the results from the
  // closed form.
  CHECK(e.linearized_angle_deg == Approx(30.0).epsilon(1e-12));
  CHECK(e.intercept_Pa == Approx(0.0).margin(1e-9));
  CHECK(e.effective_angle_deg == Approx(30.0).epsilon(1e-6));
  // The circle touches the line at the pre-shear point: its centre lies on the normal there,
  // s = sigma_pre (1 + m^2), radius m sigma_pre sqrt(1 + m^2).
  CHECK(e.major_principal_stress_Pa ==
        Approx(sp * (1 + m * m) + m * sp * std::sqrt(1 + m * m)).epsilon(1e-6));
  CHECK(e.unconfined_yield_strength_Pa == Approx(0.0).margin(1e-6));
  CHECK(e.reduced_chi2 == Approx(0.0).margin(1e-12));
}

TEST_CASE("a cohesive yield locus: the Mohr circle of steady flow built by hand", "[shear_cell]") {
  // The line tau = c + tan(35 deg) sigma and a circle about s = 2000 Pa touching it; the
  // pre-shear point on the circle to the right of the tangent point (where the locus ends).
  const double c = 300, phi = 35 * kDeg, m = std::tan(phi);
  const double s = 2000, r = (c + m * s) * std::cos(phi);
  const double sp = 1500, tp = std::sqrt(r * r - (sp - s) * (sp - s));
  REQUIRE(sp > s - r * std::sin(phi));  // right of the tangent point
  const auto e = fullmodel::evaluate_yield_locus(
      point(sp, tp), {point(400, c + m * 400), point(800, c + m * 800), point(1200, c + m * 1200)});
  CHECK(e.linearized_angle_deg == Approx(35.0).epsilon(1e-12));
  CHECK(e.intercept_Pa == Approx(c).epsilon(1e-10));
  CHECK(e.effective_angle_deg == Approx(std::asin(r / s) / kDeg).epsilon(1e-10));
  CHECK(e.major_principal_stress_Pa == Approx(s + r).epsilon(1e-10));
  // The circle through the origin touching the locus: sigma_c = 2 c cos(phi) / (1 - sin(phi)).
  CHECK(e.unconfined_yield_strength_Pa ==
        Approx(2 * c * std::cos(phi) / (1 - std::sin(phi))).epsilon(1e-10));
  CHECK(e.preshear_above_locus_Pa == 0.0);
}

TEST_CASE("the yield locus errors are those of the weighted line fit", "[shear_cell]") {
  // Two points: the slope of the line through them has the error sqrt(u1^2 + u2^2) / (s2 - s1),
  // and phi_lin = atan(m) that over (1 + m^2); the propagation (central differences on a linear
  // dependence) must reproduce it to its differencing error.
  const double u1 = 12, u2 = 20;
  const auto e = fullmodel::evaluate_yield_locus(point(2000, 900, 15),
                                                 {point(500, 260, u1), point(1500, 700, u2)});
  const double m = (700.0 - 260) / 1000, se_m = std::sqrt(u1 * u1 + u2 * u2) / 1000;
  CHECK(e.linearized_angle_std_error_deg == Approx(se_m / (1 + m * m) / kDeg).epsilon(1e-6));
  CHECK(e.intercept_std_error_Pa > 0);
  CHECK(e.effective_angle_std_error_deg > 0);

  // Three points scattered about their line more than their errors say: every error widens by
  // the square root of the reduced chi^2 (computed here by hand for the unweighted case).
  const std::vector<StressPoint> pts = {point(500, 260), point(1000, 520), point(1500, 690)};
  const auto w = fullmodel::evaluate_yield_locus(point(2000, 900), pts);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : pts) {
    sx += p.normal_stress_Pa, sy += p.shear_stress_Pa;
    sxx += p.normal_stress_Pa * p.normal_stress_Pa;
    sxy += p.normal_stress_Pa * p.shear_stress_Pa;
  }
  const double d = 3 * sxx - sx * sx, slope = (3 * sxy - sx * sy) / d,
               icpt = (sxx * sy - sx * sxy) / d;
  double chi2 = 0;
  for (const auto& p : pts) {
    const double res = p.shear_stress_Pa - icpt - slope * p.normal_stress_Pa;
    chi2 += res * res / 100.0;
  }
  CHECK(w.reduced_chi2 == Approx(chi2).epsilon(1e-10));  // one degree of freedom
  REQUIRE(w.reduced_chi2 > 1);
  const double se_slope = std::sqrt(3 / d) * 10 * std::sqrt(w.reduced_chi2);
  CHECK(w.linearized_angle_std_error_deg ==
        Approx(se_slope / (1 + slope * slope) / kDeg).epsilon(1e-6));
}

TEST_CASE("a pre-shear point above the yield locus is flagged, bad loci are refused",
          "[shear_cell]") {
  const double m = std::tan(30 * kDeg);
  const auto e = fullmodel::evaluate_yield_locus(point(2000, m * 2000 + 50),
                                                 {point(500, m * 500), point(1500, m * 1500)});
  CHECK(e.preshear_above_locus_Pa == Approx(50.0).epsilon(1e-9));
  CHECK(e.effective_angle_deg == Approx(30.0).epsilon(1e-9));  // the circle through the locus
  CHECK_THROWS_AS(fullmodel::evaluate_yield_locus(point(2000, 900), {point(500, 260)}),
                  std::invalid_argument);
  CHECK_THROWS_AS(
      fullmodel::evaluate_yield_locus(point(2000, 900), {point(500, 400), point(1500, 300)}),
      std::domain_error);
}

namespace {
io::RunRecord spheres(double friction) {
  auto scene = fullmodel::load_scene(
      std::string(BELTLAB_SOURCE_DIR) + "/bench/scenes/shear_cell_spheres.toml",
      {{"pairs.0.friction", std::to_string(friction)}});
  return fullmodel::run_scene(scene, {.threads = 1, .seed = 3});
}
}  // namespace

TEST_CASE("steady friction of sheared sphere packings against published values",
          "[shear_cell][dem]") {
  // bench/scenes/shear_cell_spheres.toml: 500 beads, 500 Pa, inertial number 0.01, a pre-shear
  // to a shear strain of 2 (its second half measured); about 10 s a run on one core.
  // Frictionless spheres: mu0 = 0.100 in the quasi-static limit (Peyneau & Roux, PRE 78,
  // 011307, 2008: an internal friction angle of 5.76 deg in simple shear), rising with the
  // inertial number as mu - mu0 = d I^0.5, d = 5 mu0 for frictionless shapes (Salerno et al.,
  // PRE 98, 050901, 2018). Tolerance: three of the run's batch-means standard errors (it is one
  // run) plus 0.01 for the rate term (d is given as about 5 mu0; 20 % of its 0.05 here).
  const io::RunRecord r0 = spheres(0.0);
  const double i0 = r0.real("inertial_number");
  const double mu0 = r0.real("steady_friction_coefficient");
  const double se0 = r0.real("steady_friction_coefficient_std_error");
  const double expected0 = 0.100 * (1 + 5 * std::sqrt(i0));
  INFO("frictionless: mu = " << mu0 << " +- " << se0 << " at I = " << i0 << ", expected "
                             << expected0);
  CHECK(i0 == Approx(0.01).epsilon(0.1));  // the nominal rate, within the layer's dilation
  CHECK(std::abs(mu0 - expected0) <= 3 * se0 + 0.01);
  // Frictional spheres, contact friction 0.5: the mu(I) law of glass beads (GDR MiDi, Eur.
  // Phys. J. E 14, 341, 2004; Jop, Forterre & Pouliquen, Nature 441, 727, 2006: mu_s =
  // tan 20.9 deg, mu_2 = tan 32.76 deg, I0 = 0.279), whose beads are frictional spheres of
  // about that contact friction. Tolerance: three standard errors plus 0.03, the allowance for
  // the real beads' roughness and rolling resistance, which the DEM spheres lack (DEM of
  // frictional spheres saturates below glass beads' mu_s; Chialvo, Sun & Sundaresan, PRE 85,
  // 021305, 2012).
  const io::RunRecord r5 = spheres(0.5);
  const double i5 = r5.real("inertial_number");
  const double mu5 = r5.real("steady_friction_coefficient");
  const double se5 = r5.real("steady_friction_coefficient_std_error");
  const double mu_s = std::tan(20.9 * kDeg), mu_2 = std::tan(32.76 * kDeg);
  const double expected5 = mu_s + (mu_2 - mu_s) / (0.279 / i5 + 1);
  INFO("friction 0.5: mu = " << mu5 << " +- " << se5 << " at I = " << i5 << ", expected "
                             << expected5);
  CHECK(std::abs(mu5 - expected5) <= 3 * se5 + 0.03);
  // Contact friction makes the bulk three times as strong: the spread of the published values
  // (0.10 against 0.38) far exceeds both tolerances, so a friction that did not act, or acted
  // on the walls only, fails here.
  CHECK(mu5 - mu0 > 0.15);
  // The sheared packings are the critical-state ones: frictionless near random close packing
  // (0.64), frictional looser.
  CHECK(r0.real("solid_fraction") == Approx(0.64).margin(0.02));
  CHECK(r5.real("solid_fraction") < r0.real("solid_fraction") - 0.03);
}

TEST_CASE("the shear cell refuses bad input naming the key (exit code 2)", "[shear_cell][cli]") {
  const std::string file = std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/shear_cell.toml";
  auto run = [&](const std::string& set) {
    return beltlab_test::run_beltlab("run " + file + " --quiet " + set);
  };
  // Each bad --set and what the message must say.
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"'shear_cell.shear_normal_stresses=[500.0, 2500.0]'",
       {"shear_cell.shear_normal_stresses", "2500", "preshear_normal_stress"}},
      {"'shear_cell.shear_normal_stresses=[500.0]'", {"at least two"}},
      {"'shear_cell.shear_normal_stresses=[500.0, 500.0]'", {"given twice"}},
      {"shear_cell.cell_size=0.05", {"shear_cell.cell_size", "4 x"}},
      {"shear_cell.inertial_number=-0.1", {"shear_cell.inertial_number"}},
      {"shear_cell.particles=60", {"shear_cell.particles"}}};
  for (const auto& [set, says] : cases) {
    const auto r = run("--set " + set);
    INFO("--set " << set << ": " << r.output);
    CHECK(r.code == 2);
    for (const auto& s : says) CHECK_THAT(r.output, Catch::Contains(s));
  }
}
