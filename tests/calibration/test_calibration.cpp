// Calibration: the Ceres layer on analytic problems with known optimum and covariance, the
// surrogate's noise estimate, the calibration loop on analytic "simulators" (identifiable and
// rank-deficient cases, restart, unreachable targets), config errors, and a synthetic-truth
// calibration with the DEM scenes (tiny heaps).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>

#include "calibration/calibrate.hpp"
#include "calibration/design.hpp"
#include "calibration/surrogate.hpp"
#include "calibration/weighted_fit.hpp"
#include "fullmodel/core/error.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/output_files.hpp"

using namespace beltlab;
using namespace beltlab::calibration;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("beltlab_calib_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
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
  const std::vector<std::vector<double>> coef = {{1.0, 2.0, 0.5}, {-0.5, 0.3, 1.5}, {2.0, 1.0, -1.0}};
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
  Surrogate m1(2, Basis::Quadratic, {0, 0, 1, 1, 0, 0});   // 1, x0, x1, x0^2, x1^2, x0 x1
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

TEST_CASE("calibration loop: three identifiable parameters recovered within their reported "
          "uncertainty (analytic simulator)", "[calibration]") {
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
  const auto rep = calibrate(cfg, sim, store);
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
  const auto rep2 = calibrate(cfg, sim2, store2);
  CHECK(sim2.calls == 0);
  CHECK(rep2["dem_runs_new"].value_or(-1LL) == 0);
  CHECK(value_of(rep2, "mu_s") == value_of(rep, "mu_s"));
}

TEST_CASE("calibration loop: repose + wall friction alone give a trade-off curve, not a false "
          "single answer (analytic simulator)", "[calibration]") {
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
  const auto rep = calibrate(cfg, sim, store);
  INFO(io::to_json(rep));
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
  const auto rep = calibrate(cfg, sim, store);
  CHECK(rep["status"].value_or(std::string()) == "not_reachable");
  CHECK(rep["status_message"].value_or(std::string()).find("not reachable") != std::string::npos);
  CHECK(rep["mu_s"]["at_bound"].value_or(false));
  CHECK(rep["dem_runs"].value_or(100LL) < 40);  // it stops instead of spending the budget
}
