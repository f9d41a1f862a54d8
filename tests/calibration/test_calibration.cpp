// Calibration: the Ceres layer on analytic problems with known optimum and covariance, the
// surrogate's noise estimate, the calibration loop on analytic "simulators" (identifiable and
// rank-deficient cases, restart, unreachable targets), config errors, and a synthetic-truth
// calibration with the DEM scenes (tiny heaps).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "../cli/cli_test_support.hpp"
#include "calibration/calibration_report.hpp"
#include "calibration/calibrator.hpp"
#include "calibration/dem_simulator.hpp"
#include "calibration/surrogate.hpp"
#include "calibration/weighted_fit.hpp"
#include "core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/output_files.hpp"
#include "sampling/latin_hypercube.hpp"

using namespace beltlab;
using namespace beltlab::calibration;
using beltlab::sampling::latin_hypercube;
namespace fs = std::filesystem;

namespace {

/// The test's folder, removed with its files at the end of the test.
beltlab_test::ScratchDir scratch(const std::string& name) {
  return beltlab_test::ScratchDir("beltlab_calib_test_" + name);
}

/// y_t = f_t(params) + N(0, noise_t^2), the noise drawn from the run's seed and parameters so
/// that the same run gives the same value (as a stored DEM run does).
class AnalyticSim : public Simulator {
 public:
  using Fn = std::function<double(int, const std::vector<double>&)>;
  AnalyticSim(Fn f, std::vector<double> noise) : f_(std::move(f)), noise_(std::move(noise)) {}
  std::string key(int t, const std::vector<double>& p, unsigned long long seed) const override {
    std::string k = std::to_string(t) + ":" + std::to_string(seed);
    for (double v : p) k += ":" + std::to_string(v);
    return k;
  }
  RunResult run(int t, const std::vector<double>& p, unsigned long long seed) override {
    ++calls;
    std::seed_seq sq{static_cast<unsigned>(t), static_cast<unsigned>(seed),
                     static_cast<unsigned>(std::hash<std::string>{}(key(t, p, seed)))};
    std::mt19937_64 rng(sq);
    std::normal_distribution<double> n(0.0, 1.0);
    RunResult r;
    r.value = f_(t, p) + noise_[t] * n(rng);
    return r;
  }
  int calls = 0;

 private:
  Fn f_;
  std::vector<double> noise_;
};

/// A config with the given parameters and targets; scene files are not read by AnalyticSim, so
/// any existing file serves.
toml::table analytic_config(int budget, const std::vector<std::array<double, 2>>& bounds,
                            const std::vector<std::pair<double, double>>& targets,
                            int replicates = 2) {
  toml::table cal{{"budget", budget}, {"replicates", replicates}, {"seed", 7}};
  toml::array params;
  const char* names[] = {"mu_s", "mu_r", "mu_w", "mu_4"};
  for (size_t i = 0; i < bounds.size(); ++i) {
    // (toml::array{toml::array{...}} would copy, not nest.)
    toml::array applies;
    applies.push_back(toml::array{"grit", "grit", "friction"});
    params.push_back(toml::table{{"name", names[i]},
                                 {"bounds", toml::array{bounds[i][0], bounds[i][1]}},
                                 {"applies_to", applies}});
  }
  toml::array tg;
  for (size_t t = 0; t < targets.size(); ++t)
    tg.push_back(toml::table{{"name", "target" + std::to_string(t)},
                             {"scene", "repose.toml"},
                             {"result", "angle_of_repose_deg"},
                             {"value", targets[t].first},
                             {"uncertainty", targets[t].second}});
  return toml::table{{"calibration", cal}, {"parameters", params}, {"targets", tg}};
}

const fs::path kScenes = fs::path(BELTLAB_SOURCE_DIR) / "data" / "scenes";

double value_of(const toml::table& rep, const std::string& p) {
  return rep[p]["value"].value_or(NAN);
}
double se_of(const toml::table& rep, const std::string& p) {
  return rep[p]["std_error"].value_or(NAN);
}

}  // namespace

TEST_CASE("Ceres layer: linear-Gaussian model gives the closed-form optimum and covariance",
          "[calibration]") {
  // s_t(x) = a_t + b_t . x with 3 targets, 2 parameters, sigma_t given: the weighted least-squares
  // optimum is x* = (B' W B)^-1 B' W (y - a) and its covariance (B' W B)^-1, W = diag(1/sigma^2).
  const std::vector<std::vector<double>> coef = {
      {1.0, 2.0, 0.5}, {-0.5, 0.3, 1.5}, {2.0, 1.0, -1.0}};
  const std::vector<double> y = {2.1, 1.2, 2.4}, sigma = {0.1, 0.2, 0.05};
  std::vector<Surrogate> models;
  for (const auto& c : coef) models.emplace_back(2, Basis::Linear, c);
  WeightedProblem wp;
  for (auto& m : models) wp.models.push_back(&m);
  wp.target = y;
  wp.sigma = sigma;
  wp.lower = {-10, -10};
  wp.upper = {10, 10};
  const auto sol = solve_weighted(wp, {{0, 0}});
  Eigen::MatrixXd B(3, 2);
  Eigen::VectorXd r(3), w(3);
  for (int t = 0; t < 3; ++t) {
    B(t, 0) = coef[t][1];
    B(t, 1) = coef[t][2];
    r[t] = y[t] - coef[t][0];
    w[t] = 1 / (sigma[t] * sigma[t]);
  }
  const Eigen::MatrixXd A = B.transpose() * w.asDiagonal() * B;
  const Eigen::VectorXd xs = A.ldlt().solve(B.transpose() * w.asDiagonal() * r);
  const Eigen::MatrixXd C = A.inverse();
  // Tolerances: Ceres converges to 1e-12 in function value on a linear problem, so the optimum
  // agrees to round-off (1e-8 is far above it, far below any meaningful parameter scale); the
  // covariance is the same matrix inverted two ways (1e-8 relative).
  REQUIRE(sol.converged);
  CHECK(sol.x[0] == Approx(xs[0]).margin(1e-8));
  CHECK(sol.x[1] == Approx(xs[1]).margin(1e-8));
  REQUIRE(sol.full_rank);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) CHECK(sol.covariance(a, b) == Approx(C(a, b)).epsilon(1e-8));

  // The same with the optimum outside the box: Ceres stops on the bound.
  wp.upper = {xs[0] - 0.1, 10};
  const auto sb = solve_weighted(wp, {{0, 0}});
  CHECK(sb.x[0] == Approx(xs[0] - 0.1).margin(1e-9));
  CHECK(sb.at_bound[0]);
  CHECK_FALSE(sb.at_bound[1]);
}

TEST_CASE("Ceres layer: nonlinear (quadratic) model, known optimum and covariance",
          "[calibration]") {
  // s_1 = x0^2 + x1, s_2 = x0 - x1^2 + 0.5 x0 x1: targets made at x_true, so the optimum is x_true
  // (zero residual) and C = (J' W J)^-1 with the analytic J at x_true.
  const double x0 = 0.6, x1 = 0.3;
  Surrogate m1(2, Basis::Quadratic, {0, 0, 1, 1, 0, 0});  // 1, x0, x1, x0^2, x1^2, x0 x1
  Surrogate m2(2, Basis::Quadratic, {0, 1, 0, 0, -1, 0.5});
  const double y1 = x0 * x0 + x1, y2 = x0 - x1 * x1 + 0.5 * x0 * x1;
  WeightedProblem wp;
  wp.models = {&m1, &m2};
  wp.target = {y1, y2};
  wp.sigma = {0.02, 0.05};
  wp.lower = {0, 0};
  wp.upper = {1, 1};
  const auto sol = solve_weighted(wp, {{0.5, 0.5}, {0.1, 0.9}});
  // Tolerance: zero-residual problem solved to 1e-12 cost; 1e-7 on x is well above round-off.
  CHECK(sol.x[0] == Approx(x0).margin(1e-7));
  CHECK(sol.x[1] == Approx(x1).margin(1e-7));
  Eigen::Matrix2d J;
  J << 2 * x0 / 0.02, 1 / 0.02, (1 + 0.5 * x1) / 0.05, (-2 * x1 + 0.5 * x0) / 0.05;
  const Eigen::Matrix2d C = (J.transpose() * J).inverse();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) CHECK(sol.covariance(a, b) == Approx(C(a, b)).epsilon(1e-6));
}

TEST_CASE("Ceres layer: a rank-deficient problem is reported as such", "[calibration]") {
  // One target, two parameters, s = x0 + x1: only the sum is determined.
  Surrogate m(2, Basis::Linear, {0, 1, 1});
  WeightedProblem wp;
  wp.models = {&m};
  wp.target = {0.8};
  wp.sigma = {0.01};
  wp.lower = {0, 0};
  wp.upper = {1, 1};
  const auto sol = solve_weighted(wp, {{0.2, 0.2}});
  CHECK(sol.x[0] + sol.x[1] == Approx(0.8).margin(1e-8));
  CHECK_FALSE(sol.full_rank);
  CHECK(sol.rank == 1);
  REQUIRE(sol.null_space.cols() == 1);
  // The unconstrained direction is (1, -1)/sqrt(2) up to sign.
  CHECK(std::abs(sol.null_space(0, 0)) == Approx(std::sqrt(0.5)).margin(1e-9));
  CHECK(sol.null_space(0, 0) * sol.null_space(1, 0) < 0);
  CHECK(sol.covariance_message.find("rank deficient") != std::string::npos);
}

TEST_CASE("surrogate: quadratic fit recovers coefficients and the replicate noise",
          "[calibration]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sd = 0.5;
  auto f = [](double a, double b) { return 10 + 4 * a - 2 * b + 3 * a * a + b * b - 2 * a * b; };
  const auto pts = latin_hypercube(30, {0, 0}, {1, 1}, rng);
  std::vector<std::vector<double>> X;
  std::vector<double> Y, W;
  std::vector<int> G;
  for (size_t k = 0; k < pts.size(); ++k)
    for (int r = 0; r < 3; ++r) {
      X.push_back(pts[k]);
      Y.push_back(f(pts[k][0], pts[k][1]) + sd * n(rng));
      W.push_back(1);
      G.push_back(static_cast<int>(k));
    }
  Surrogate s;
  const auto rep = s.fit(2, X, Y, W, G);
  REQUIRE(rep.ok);
  CHECK(s.basis() == Basis::Quadratic);
  // 60 replicate degrees of freedom: the sd estimate has a relative error of about
  // 1/sqrt(2*60) = 9 %; 30 % is more than 3 of those.
  CHECK(rep.replicate_sd == Approx(sd).epsilon(0.3));
  // Each prediction within 4 of its own standard errors of the truth (a 4-sigma check on a few
  // points keeps the false-alarm rate negligible).
  for (auto x : std::vector<std::vector<double>>{{0.2, 0.3}, {0.5, 0.5}, {0.9, 0.1}})
    CHECK(std::abs(s.predict(x) - f(x[0], x[1])) < 4 * s.predict_sd(x));
}

TEST_CASE(
    "calibration loop: three identifiable parameters recovered within their reported "
    "uncertainty (analytic simulator)",
    "[calibration]") {
  // Truth (0.5, 0.2, 0.4); three targets that depend on different combinations, each a smooth
  // nonlinear function with DEM-like noise (0.5 deg).
  const std::vector<double> truth = {0.5, 0.2, 0.4};
  auto f = [](int t, const std::vector<double>& p) {
    if (t == 0) return 10 + 25 * p[0] - 8 * p[0] * p[0] + 30 * p[1];
    if (t == 1) return 5 + 35 * p[2] + 6 * p[1];
    return 20 + 30 * p[0] - 10 * p[1];
  };
  std::vector<std::pair<double, double>> tg;
  for (int t = 0; t < 3; ++t) tg.push_back({f(t, truth), 0.5});
  const auto tab = analytic_config(80, {{0.1, 0.9}, {0.0, 0.5}, {0.1, 0.9}}, tg);
  const auto dir = scratch("ident");
  const auto cfg = parse_calibration_config(tab, kScenes / "calib.toml");
  AnalyticSim sim(f, {0.5, 0.5, 0.5});
  RunStore store(dir / "runs.h5", {"mu_s", "mu_r", "mu_w"}, false);
  const auto rep = calibration_report(calibrate(cfg, sim, store));
  INFO(io::to_json(rep));
  CHECK(rep["status"].value_or(std::string()) == "converged");
  CHECK(rep["covariance"]["full_rank"].value_or(false));
  for (int i = 0; i < 3; ++i) {
    const std::string nm = i == 0 ? "mu_s" : i == 1 ? "mu_r" : "mu_w";
    CHECK(rep["identifiable"][nm].value_or(false));
    // Within 3 reported standard errors (99.7 % for a Gaussian estimate; the noise of the
    // targets and of the runs is Gaussian here).
    CHECK(std::abs(value_of(rep, nm) - truth[i]) <= 3 * se_of(rep, nm));
    CHECK(se_of(rep, nm) < 0.1);  // and the uncertainty is informative, not just large
  }
  CHECK(rep["dem_runs"].value_or(0LL) <= 80);

  // Restart: the same calibration on the same store reruns nothing and reports the same answer.
  RunStore store2(dir / "runs.h5", {"mu_s", "mu_r", "mu_w"}, false);
  AnalyticSim sim2(f, {0.5, 0.5, 0.5});
  const auto rep2 = calibration_report(calibrate(cfg, sim2, store2));
  CHECK(sim2.calls == 0);
  CHECK(rep2["dem_runs_new"].value_or(-1LL) == 0);
  CHECK(value_of(rep2, "mu_s") == value_of(rep, "mu_s"));
}

TEST_CASE(
    "calibration loop: repose + wall friction alone give a trade-off curve, not a false "
    "single answer (analytic simulator)",
    "[calibration]") {
  // Angle of repose depends on mu_s and mu_r only through 20 mu_s + 30 mu_r (a level set is a
  // line); the wall friction on mu_w and mu_r. Truth (0.5, 0.2, 0.4).
  auto f = [](int t, const std::vector<double>& p) {
    if (t == 0) return 10 + 20 * p[0] + 30 * p[1];
    return 5 + 35 * p[2] + 6 * p[1];
  };
  const std::vector<double> truth = {0.5, 0.2, 0.4};
  const auto tab = analytic_config(60, {{0.1, 0.9}, {0.0, 0.5}, {0.1, 0.9}},
                                   {{f(0, truth), 0.5}, {f(1, truth), 0.5}});
  const auto dir = scratch("trade");
  const auto cfg = parse_calibration_config(tab, kScenes / "calib.toml");
  AnalyticSim sim(f, {0.3, 0.3});
  RunStore store(dir / "runs.h5", {"mu_s", "mu_r", "mu_w"}, false);
  const auto rep = calibration_report(calibrate(cfg, sim, store));
  INFO(io::to_json(rep));
  io::write_text_atomically(dir / "report.json",
                            io::to_json(rep));  // for scripts/plot_calibration.py
  CHECK_FALSE(rep["covariance"]["full_rank"].value_or(true));
  CHECK(rep["covariance"]["rank"].value_or(0LL) == 2);
  CHECK_FALSE(rep["identifiable"]["mu_s"].value_or(true));
  CHECK_FALSE(rep["identifiable"]["mu_r"].value_or(true));
  REQUIRE(rep["trade_off"].is_table());
  CHECK(rep["trade_off"]["parameter"].value_or(std::string()) == "mu_s");
  const auto* pts = rep["trade_off"]["points"].as_array();
  REQUIRE(pts);
  // Along the curve, the true angles at each point that is reported as within uncertainty lie
  // within 3 of its combined standard deviations (target uncertainty and surrogate error at that
  // point) of the targets: the curve is right within the uncertainty it states. 3 sigma: 21
  // points are checked, so a 2-sigma bound would fail by chance.
  int within = 0;
  for (const auto& e : *pts) {
    const auto& t = *e.as_table();
    if (!t["within_uncertainty"].value_or(false)) continue;
    ++within;
    const std::vector<double> x = {t["mu_s"].value_or(0.0), t["mu_r"].value_or(0.0),
                                   t["mu_w"].value_or(0.0)};
    for (int k = 0; k < 2; ++k) {
      const std::string nm = "target" + std::to_string(k);
      const double sd = t["surrogate_std_error"][nm].value_or(0.0);
      CHECK(std::abs(f(k, x) - f(k, truth)) <= 3 * std::sqrt(0.25 + sd * sd));
    }
  }
  CHECK(within >= 5);
  const auto* range = rep["mu_s"]["trade_off_range"].as_array();
  REQUIRE(range);
  CHECK((*range)[0].value_or(1.0) <= truth[0]);
  CHECK((*range)[1].value_or(0.0) >= truth[0]);
}

TEST_CASE("calibration: bad configs give clear errors, unreachable targets an honest report",
          "[calibration]") {
  const fs::path src = kScenes / "calib.toml";
  auto msg = [&](const toml::table& t) {
    try {
      parse_calibration_config(t, src);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Reversed bounds.
  auto t1 = analytic_config(40, {{0.9, 0.1}}, {{20, 1}});
  CHECK(msg(t1).find("parameters.mu_s.bounds") != std::string::npos);
  CHECK(msg(t1).find("reversed") != std::string::npos);
  // Zero budget.
  auto t2 = analytic_config(0, {{0.1, 0.9}}, {{20, 1}});
  CHECK(msg(t2).find("calibration.budget = 0") != std::string::npos);
  // A budget that cannot cover the design.
  auto t3 = analytic_config(6, {{0.1, 0.9}, {0.0, 0.5}}, {{20, 1}});
  CHECK(msg(t3).find("cannot cover the initial design") != std::string::npos);
  // No uncertainty.
  auto t4 = analytic_config(40, {{0.1, 0.9}}, {{20, 0}});
  CHECK(msg(t4).find("uncertainty") != std::string::npos);
  // Fixed outside bounds.
  auto t5 = analytic_config(40, {{0.1, 0.9}}, {{20, 1}});
  (*t5["parameters"].as_array())[0].as_table()->insert("fixed", 2.0);
  CHECK(msg(t5).find("outside its bounds") != std::string::npos);

  // A target no parameter set within the bounds can reach: reported, not faked.
  auto f = [](int, const std::vector<double>& p) { return 10 + 20 * p[0]; };
  const auto t6 = analytic_config(40, {{0.1, 0.9}}, {{45.0, 1.0}});
  const auto cfg = parse_calibration_config(t6, src);
  AnalyticSim sim(f, {0.3});
  const auto dir = scratch("unreach");
  RunStore store(dir / "runs.h5", {"mu_s"}, false);
  const auto rep = calibration_report(calibrate(cfg, sim, store));
  CHECK(rep["status"].value_or(std::string()) == "not_reachable");
  CHECK(rep["status_message"].value_or(std::string()).find("not reachable") != std::string::npos);
  CHECK(rep["mu_s"]["at_bound"].value_or(false));
  CHECK(rep["dem_runs"].value_or(100LL) < 40);  // it stops instead of spending the budget
}

TEST_CASE(
    "calibration with DEM: synthetic truth (mu_s, mu_r, mu_w) from a small heap, a wall "
    "friction cell and a poured density, recovered within the reported uncertainty in at most "
    "40 DEM runs",
    "[calibration][dem]") {
  // Targets made by DEM at a known (mu_s, mu_r, mu_w), all three free, with Hettler's grit
  // (data/materials/hettler_grit.toml, 10-20 mm): a lifting-cylinder heap of 800 grains (the
  // heaps of 300-600 beads of 4 mm were measured insensitive to friction: 18.7 / 19.0 / 21.1 deg
  // for mu_s = 0.2 / 0.5 / 0.8; this one spans 18-24 deg over the bounds, scatter 1.25 deg), a
  // wall friction cell of 300 grains, and the poured density of 1000 grains in a 0.16 m box
  // (1208-1341 kg/m3 over the bounds, scatter 1 %). The truth's mu_w = 0.2 is in the sliding
  // regime, where the wall angle is atan(mu_w) with little scatter; the heap and the density
  // weigh mu_s and mu_r differently, which together pin them.
  const fs::path root(BELTLAB_SOURCE_DIR);
  auto make_config = [&](const std::array<double, 3>& value, const std::array<double, 3>& sigma) {
    toml::array params;
    auto param = [&](const char* name, double lo, double hi,
                     std::vector<std::array<std::string, 3>> applies) {
      toml::array ap;
      for (const auto& a : applies) ap.push_back(toml::array{a[0], a[1], a[2]});
      params.push_back(
          toml::table{{"name", name}, {"bounds", toml::array{lo, hi}}, {"applies_to", ap}});
    };
    param("mu_s", 0.2, 0.9, {{{"grit", "grit", "friction"}}});
    param("mu_r", 0.0, 0.5,
          {{{"grit", "grit", "rolling_friction"}}, {{"grit", "belt", "rolling_friction"}}});
    param("mu_w", 0.05, 0.3, {{{"grit", "belt", "friction"}}});
    auto target = [&](const char* name, const char* scene, const char* result, int t,
                      std::vector<std::string> set) {
      toml::array s;
      for (const auto& o : set) s.push_back(o);
      return toml::table{
          {"name", name},      {"scene", (root / scene).string()}, {"result", result},
          {"value", value[t]}, {"uncertainty", sigma[t]},          {"set", s}};
    };
    toml::array tg;
    tg.push_back(
        target("angle_of_repose", "data/scenes/repose.toml", "angle_of_repose_deg", 0,
               {"repose.particles=800", "repose.cylinder_radius=0.09", "repose.cylinder_height=0.2",
                "repose.lift_speed=0.1", "repose.settle_time=0.6", "repose.heap_settle_time=1.0",
                "repose.rest_speed=0.03"}));
    tg.push_back(target("wall_friction", "data/scenes/wall_friction.toml",
                        "wall_friction_angle_deg", 1,
                        {"wall_friction.particles=300", "wall_friction.cell_size=0.1",
                         "wall_friction.shear_speed=0.1", "wall_friction.shear_time=1.0",
                         "wall_friction.normal_stress=1000.0"}));
    tg.push_back(target("bulk_density", "data/scenes/bulk_density.toml", "bulk_density_kg_m3", 2,
                        {"packing.particles=1000", "packing.box_size=[0.16, 0.16, 0.3]"}));
    // 8 design points x 3 targets and 3 verifications, then a refinement round of 3 points and
    // its verification: 39 runs.
    toml::table cal{{"budget", 40},
                    {"replicates", 1},
                    {"initial_points", 8},
                    {"refine_points", 3},
                    {"seed", 7},
                    {"threads", 1},
                    {"material", (root / "data/materials/hettler_grit.toml").string()}};
    return parse_calibration_config(
        toml::table{{"calibration", cal}, {"parameters", params}, {"targets", tg}},
        root / "tests/calibration/synthetic.toml");
  };
  // The "measurement": three DEM runs per target at the truth, with seeds the calibration does
  // not use.
  const std::vector<double> truth = {0.5, 0.2, 0.2};
  const auto cfg0 = make_config({20, 10, 1300}, {1, 1, 10});
  DemSimulator truth_sim(cfg0, {}, 1, true);
  std::array<double, 3> mean{}, se{};
  for (int t = 0; t < 3; ++t) {
    std::vector<double> v;
    for (unsigned long long s = 501; s <= 503; ++s) v.push_back(truth_sim.run(t, truth, s).value);
    double sd = 0;
    for (double x : v) mean[t] += x / 3;
    for (double x : v) sd += (x - mean[t]) * (x - mean[t]) / 2;
    se[t] = std::sqrt(sd / 3);
  }
  // Measurement uncertainty: the standard error of the three runs, at least a realistic floor
  // of a measurement (0.5 deg of heap angle, 0.3 deg of wall friction angle, 5 kg/m3: three runs
  // can show a spuriously small scatter; the sliding wall angle has almost none).
  const std::array<double, 3> u = {std::max(0.5, se[0]), std::max(0.3, se[1]),
                                   std::max(5.0, se[2])};
  const auto cfg = make_config(mean, u);
  const auto dir = scratch("dem");
  DemSimulator sim(cfg, dir / "runs", 1, true);
  RunStore store(dir / "runs.h5", {"mu_s", "mu_r", "mu_w"}, false);
  const auto rep = calibration_report(calibrate(cfg, sim, store));
  INFO(io::to_json(rep));
  io::write_text_atomically(dir / "report.json", io::to_json(rep));
  const long long runs = rep["dem_runs"].value_or(1000LL);
  CHECK(runs <= 40);
  CHECK(rep["status"].value_or(std::string()) != "not_reachable");
  // Recovery: each parameter within 3 of its reported standard errors of the truth (99.7 % for
  // a Gaussian estimate: three parameters from noisy runs, so that the test fails on a defect of
  // the method, not on the draw). A parameter the report calls not identifiable must have the
  // truth inside its reported range as well.
  for (int k = 0; k < 3; ++k) {
    const std::string nm = cfg.parameters[k].name;
    const double v = value_of(rep, nm), s = se_of(rep, nm);
    INFO(nm << " = " << v << " +- " << s << ", truth " << truth[k] << ", identifiable "
            << rep["identifiable"][nm].value_or(false));
    CHECK(std::isfinite(s));
    CHECK(std::abs(v - truth[k]) <= 3 * s);
  }
  // mu_w sits in the sliding regime, so the wall angle pins it: identifiable.
  CHECK(rep["identifiable"]["mu_w"].value_or(false));
  std::printf(
      "[calibration] DEM synthetic truth: repose %.2f +- %.2f deg, wall %.2f +- %.2f deg, "
      "density %.1f +- %.1f kg/m3; mu_s %.3f +- %.3f, mu_r %.3f +- %.3f, mu_w %.4f +- %.4f "
      "(truth 0.5, 0.2, 0.2); %lld DEM runs, %.1f s, %s\n",
      mean[0], u[0], mean[1], u[1], mean[2], u[2], value_of(rep, "mu_s"), se_of(rep, "mu_s"),
      value_of(rep, "mu_r"), se_of(rep, "mu_r"), value_of(rep, "mu_w"), se_of(rep, "mu_w"), runs,
      rep["wall_time_s"].value_or(0.0), rep["status"].value_or(std::string()).c_str());
  // Every DEM run is in the HDF5 store (and its full record in runs/), and a second calibration
  // on the same store runs no DEM at all.
  RunStore reread(dir / "runs.h5", {"mu_s", "mu_r", "mu_w"}, false);
  CHECK(static_cast<long long>(reread.runs().size()) == rep["dem_runs_new"].value_or(-1LL));
  // A run that went unstable is stored as failed (NaN value) and has no record file, but its
  // saved DEM state.
  long ok_runs = 0, failed_runs = 0;
  for (const auto& run : reread.runs()) (std::isfinite(run.value) ? ok_runs : failed_runs) += 1;
  long records = 0, states = 0;
  for (const auto& f : fs::directory_iterator(dir / "runs")) {
    records += f.path().extension() == ".h5" ? 1 : 0;
    states += f.path().string().ends_with("_dem_state.csv") ? 1 : 0;
  }
  CHECK(records == ok_runs);
  CHECK(states == failed_runs);
  struct Counting : Simulator {
    Simulator& inner;
    int calls = 0;
    explicit Counting(Simulator& s) : inner(s) {}
    std::string key(int t, const std::vector<double>& p, unsigned long long s) const override {
      return inner.key(t, p, s);
    }
    RunResult run(int t, const std::vector<double>& p, unsigned long long s) override {
      ++calls;
      return inner.run(t, p, s);
    }
    bool affects(int t, int k) const override { return inner.affects(t, k); }
  } counting(sim);
  const auto rep2 = calibration_report(calibrate(cfg, counting, reread));
  io::write_text_atomically(dir / "report2.json", io::to_json(rep2));
  CHECK(counting.calls == 0);
  CHECK(value_of(rep2, "mu_w") == value_of(rep, "mu_w"));
}

TEST_CASE("the shipped Hettler calibration binds material, sizes and parameters in every target",
          "[calibration]") {
  // data/calibration/hettler_grit.toml: three targets in three scene templates (lifting
  // cylinder, wall friction cell, poured bulk density). Each scene must get the material file's
  // grit (density, stiffness, sizes) and the calibrated frictions, and a parameter whose pairs
  // are not in a scene must not enter that target's surrogate. No DEM runs.
  const fs::path root(BELTLAB_SOURCE_DIR);
  const auto cfg = read_calibration_config(root / "data/calibration/hettler_grit.toml");
  REQUIRE(cfg.targets.size() == 3);
  REQUIRE(cfg.parameters.size() == 3);
  CHECK(cfg.budget >= (cfg.automatic_initial_points() + 1) * cfg.runs_per_point());
  const DemSimulator sim(cfg, {}, 1, true);
  const std::vector<double> params = {0.41, 0.17, 0.63};  // mu_s, mu_r, mu_w
  for (int t = 0; t < 3; ++t) {
    INFO("target " << cfg.targets[t].name);
    const toml::table scene = sim.scene_table(t, params);
    const std::string kind = scene["scene"].value_or(std::string());
    CHECK(scene["materials"]["grit"]["density"].value_or(0.0) == 2650.0);
    CHECK(scene["materials"]["grit"]["youngs_modulus"].value_or(0.0) == 2.0e7);
    bool grit_grit = false;
    for (const auto& e : *scene["pairs"].as_array()) {
      const auto& pt = *e.as_table();
      const auto& mm = *pt["materials"].as_array();
      const std::string a = mm[0].value_or(std::string()), b = mm[1].value_or(std::string());
      if (a == "grit" && b == "grit") {
        grit_grit = true;
        CHECK(pt["friction"].value_or(0.0) == params[0]);
        CHECK(pt["rolling_friction"].value_or(0.0) == params[1]);
      }
      if ((a == "grit") != (b == "grit")) {
        CHECK(pt["restitution"].value_or(0.0) == 0.5);  // the material file's
        if (a == "belt" || b == "belt") CHECK(pt["friction"].value_or(0.0) == params[2]);
      }
    }
    CHECK(grit_grit);
    // Every target's grains are the material file's 10-20 mm classes.
    const auto* d = scene[kind]["diameters"].as_array();
    REQUIRE(d);
    REQUIRE(d->size() == 3);
    CHECK((*d)[2].value_or(0.0) == 0.020);
    CHECK(sim.affects(t, 0));  // mu_s: every target has grit on grit
    CHECK(sim.affects(t, 2) == (cfg.targets[t].name == "wall_friction"));  // mu_w: the belt
  }
}

TEST_CASE("the bulk density target: the poured density falls as friction rises",
          "[calibration][dem]") {
  // data/scenes/bulk_density.toml on a smaller box (1000 grains of 10-20 mm, 4 s a run). Poured
  // frictional spheres pack the looser the higher their friction: from random close packing
  // (0.64) without friction to random loose packing (0.55) at high friction (Silbert, Phys. Rev.
  // E 74, 2006; Song, Wang, Makse, Nature 453, 2008), and rolling friction loosens them further.
  // The box walls and the rough top lower both values here. Measured at the material file's
  // particle density of 2650 kg/m3 on the shipped box (3000 grains): 1475 kg/m3 at (mu_s, mu_r)
  // = (0.2, 0), 1263 at (0.9, 0.5); on this box 1398-1418 (packing fraction 0.528-0.535, seeds
  // 1-3) and 1210 (0.457). Checked: the high-friction bed is at least 5 % lighter (the
  // seed-to-seed scatter on this box is about 1 %, the change 15 %), and both packing
  // fractions are between 0.40 and 0.64.
  const fs::path root(BELTLAB_SOURCE_DIR);
  auto run = [&](double mu_s, double mu_r) {
    const auto scene = fullmodel::load_scene(
        root / "data/scenes/bulk_density.toml",
        {io::parse_override("packing.particles=1000"),
         io::parse_override("packing.box_size=[0.16, 0.16, 0.35]"),
         io::parse_override("pairs.0.friction=" + std::to_string(mu_s)),
         io::parse_override("pairs.0.rolling_friction=" + std::to_string(mu_r))});
    fullmodel::RunOptions options;
    options.quiet = true;
    options.threads = 1;
    return fullmodel::run_scene(scene, options);
  };
  const auto smooth = run(0.2, 0.0), rough = run(0.9, 0.5);
  const double phi_smooth = smooth.real("packing_fraction"),
               phi_rough = rough.real("packing_fraction");
  INFO("packing fraction " << phi_smooth << " (mu_s 0.2, mu_r 0) and " << phi_rough
                           << " (mu_s 0.9, mu_r 0.5); bulk density "
                           << smooth.real("bulk_density_kg_m3") << " and "
                           << rough.real("bulk_density_kg_m3") << " kg/m3");
  CHECK(rough.real("bulk_density_kg_m3") < 0.95 * smooth.real("bulk_density_kg_m3"));
  for (double phi : {phi_smooth, phi_rough}) {
    CHECK(phi > 0.40);
    CHECK(phi < 0.64);
  }
  CHECK(smooth.real("particles_inserted") == 1000);
}

TEST_CASE(
    "a calibration's run that stops unstable saves its DEM state in the runs folder under its name",
    "[calibration][dem]") {
  // The poured bed of bulk_density.toml with 200 grains and an overlap guard at 1e-4 R*, checked
  // every step: every run stops at its first firm contact (a settled contact of these grains
  // overlaps about 1e-3 R*). Each run, alone or in a batch, must leave its state under its own
  // name in the runs folder, and no dem_failure_state.csv (the scene key's default) in the
  // working folder, where one failure's state would overwrite another's.
  const fs::path root(BELTLAB_SOURCE_DIR);
  toml::array applies;
  applies.push_back(toml::array{"grit", "grit", "friction"});
  toml::array params;
  params.push_back(
      toml::table{{"name", "mu_s"}, {"bounds", toml::array{0.2, 0.9}}, {"applies_to", applies}});
  toml::array set{"packing.particles=200", "packing.box_size=[0.1, 0.1, 0.3]",
                  "dem.max_overlap_ratio=1e-4", "dem.guard_every=1"};
  toml::array targets;
  targets.push_back(toml::table{{"name", "bulk_density"},
                                {"scene", (root / "data/scenes/bulk_density.toml").string()},
                                {"result", "bulk_density_kg_m3"},
                                {"value", 1400.0},
                                {"uncertainty", 30.0},
                                {"set", set}});
  const auto cfg = parse_calibration_config(
      toml::table{{"calibration", toml::table{{"budget", 10}, {"seed", 7}, {"threads", 1}}},
                  {"parameters", params},
                  {"targets", targets}},
      root / "tests/calibration/unstable.toml");
  const auto dir = scratch("unstable");
  const fs::path cwd_state = fs::absolute("dem_failure_state.csv");
  const bool cwd_state_before = fs::exists(cwd_state);
  const auto cwd_time_before =
      cwd_state_before ? fs::last_write_time(cwd_state) : fs::file_time_type{};
  DemSimulator sim(cfg, dir.path / "runs", 1, true);
  auto state_of = [&](double mu_s, unsigned long long seed) {
    std::string name = "run_" + sim.key(0, {mu_s}, seed) + "_dem_state.csv";
    std::replace(name.begin(), name.end(), ':', '_');
    return dir.path / "runs" / name;
  };
  // One run in this process: InstabilityError naming the file, which holds the 200 grains.
  try {
    sim.run(0, {0.5}, 1);
    FAIL("the run did not stop at the overlap guard");
  } catch (const InstabilityError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(state_of(0.5, 1).string()) != std::string::npos);
  }
  REQUIRE(fs::exists(state_of(0.5, 1)));
  std::ifstream in(state_of(0.5, 1));
  long lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() || line[0] == '#' ? 0 : 1;
  CHECK(lines == 200);
  // Two runs as a batch: a file each.
  int failed = 0;
  sim.run_all({{0, {0.3}, 2}, {0, {0.7}, 3}},
              [&](size_t, const RunResult&, std::exception_ptr error) { failed += error ? 1 : 0; });
  CHECK(failed == 2);
  CHECK(fs::exists(state_of(0.3, 2)));
  CHECK(fs::exists(state_of(0.7, 3)));
  // Nothing written to the working folder.
  CHECK(fs::exists(cwd_state) == cwd_state_before);
  if (cwd_state_before) CHECK(fs::last_write_time(cwd_state) == cwd_time_before);
}

TEST_CASE(
    "calibration with DEM: a synthetic truth mu_s from the shear cell's angle of internal "
    "friction, recovered within the reported uncertainty",
    "[calibration][dem][shear_cell]") {
  // The internal friction target of a lab's shear tester (the seed's 40 deg), here on the small
  // sheared layer of bench/scenes/shear_cell_spheres.toml (500 beads of 3.6-4.4 mm, pre-sheared
  // at 500 Pa, sheared to failure at 200 and 350 Pa; about 10 s a run on one core). Frictional
  // spheres without rolling resistance: the effective angle rises from about 6 deg (frictionless,
  // Peyneau & Roux 2008) to 18.4 deg at mu_s = 0.1 and 23.7 deg at 0.4 (measured, run error 1.5-
  // 2.8 deg), so the bounds 0.02-0.3 keep the calibration on the steep part, where the angle pins
  // mu_s. Truth 0.1; the "measurement" is three DEM runs at the truth with seeds the
  // calibration does not use.
  const fs::path root(BELTLAB_SOURCE_DIR);
  const double truth = 0.1;
  auto make_config = [&](double value, double sigma) {
    toml::array applies;
    applies.push_back(toml::array{"bead", "bead", "friction"});
    toml::array params;
    params.push_back(
        toml::table{{"name", "mu_s"}, {"bounds", toml::array{0.02, 0.3}}, {"applies_to", applies}});
    toml::array targets;
    targets.push_back(
        toml::table{{"name", "internal_friction"},
                    {"scene", (root / "bench/scenes/shear_cell_spheres.toml").string()},
                    {"result", "effective_angle_of_internal_friction_deg"},
                    {"value", value},
                    {"uncertainty", sigma},
                    {"set", toml::array{"shear_cell.shear_normal_stresses=[200.0, 350.0]"}}});
    // 5 design points and their verification, then refinement rounds of 2 points each: at most
    // 12 runs.
    toml::table cal{{"budget", 12},       {"replicates", 1}, {"initial_points", 5},
                    {"refine_points", 2}, {"seed", 7},       {"threads", 1}};
    return parse_calibration_config(
        toml::table{{"calibration", cal}, {"parameters", params}, {"targets", targets}},
        root / "tests/calibration/synthetic_shear.toml");
  };
  const auto cfg0 = make_config(20, 1);
  DemSimulator truth_sim(cfg0, {}, 1, true);
  std::vector<double> v;
  for (unsigned long long s = 501; s <= 503; ++s) v.push_back(truth_sim.run(0, {truth}, s).value);
  const double mean = (v[0] + v[1] + v[2]) / 3;
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean) / 2;
  // The measurement's uncertainty: the standard error of the three runs, at least 0.5 deg (a
  // shear tester's repeatability; three runs can show a spuriously small scatter).
  const double u = std::max(0.5, std::sqrt(var / 3));
  const auto cfg = make_config(mean, u);
  const auto dir = scratch("dem_shear");
  DemSimulator sim(cfg, dir / "runs", 1, true);
  RunStore store(dir / "runs.h5", {"mu_s"}, false);
  const auto rep = calibration_report(calibrate(cfg, sim, store));
  INFO(io::to_json(rep));
  const double value = value_of(rep, "mu_s"), se = se_of(rep, "mu_s");
  std::printf(
      "[calibration] DEM synthetic truth, shear cell: internal friction %.2f +- %.2f deg; mu_s "
      "%.3f +- %.3f (truth %.2f); %lld DEM runs, %.1f s, %s\n",
      mean, u, value, se, truth, rep["dem_runs"].value_or(0LL), rep["wall_time_s"].value_or(0.0),
      rep["status"].value_or(std::string()).c_str());
  CHECK(rep["dem_runs"].value_or(1000LL) <= 12);
  CHECK(rep["status"].value_or(std::string()) != "not_reachable");
  // The target is met (the reached angle within its uncertainty) and the truth lies within 3 of
  // the reported standard errors (99.7 % for a Gaussian estimate), a band that is itself narrow
  // against the bounds (under half their width), so that an estimate that merely spans the box
  // does not pass.
  CHECK(rep["achieved"]["internal_friction"]["met"].value_or(false));
  CHECK(std::isfinite(se));
  CHECK(std::abs(value - truth) <= 3 * se);
  CHECK(3 * se < 0.5 * (0.3 - 0.02));
}
