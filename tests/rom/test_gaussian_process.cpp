// The Gaussian process: closed forms for one and two training points, the likelihood's and the
// predictions' gradients against finite differences, the batch path against the single one,
// and the recovery of a known function from noisy samples.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "rom/gaussian_process.hpp"
#include "rom/marginal_likelihood.hpp"
#include "rom_test_data.hpp"

using namespace beltlab;
using namespace beltlab::rom;

namespace {

double matern52(double q) {
  const double t = std::sqrt(5 * q);
  return (1 + t + 5 * q / 3) * std::exp(-t);
}
double squared_exponential(double q) {
  return std::exp(-q / 2);
}

Hyperparameters hyper(double sf2, std::vector<double> l, double nugget) {
  Hyperparameters h;
  h.signal_variance = sf2;
  h.length_scales = Eigen::Map<Eigen::VectorXd>(l.data(), static_cast<Eigen::Index>(l.size()));
  h.nugget_variance = nugget;
  return h;
}

// Round-off of the closed forms and of the GP's Cholesky path: a few ulps of O(1) numbers.
constexpr double kClosedForm = 1e-12;

}  // namespace

TEST_CASE("GP: one training point against the closed form", "[rom]") {
  // y = f(x0) + e, zero mean: K = sf2 + s^2 + nugget, mean(x) = k(x) y0 / K,
  // var(x) = sf2 - k(x)^2 / K, k(x) = sf2 r(q).
  TrainingData d;
  d.x = Eigen::RowVector2d(0.3, 0.6);
  d.y = Eigen::VectorXd::Constant(1, 2.0);
  d.noise_variance = Eigen::VectorXd::Constant(1, 0.04);
  const Hyperparameters h = hyper(1.5, {0.2, 0.5}, 0.01);
  const double big_k = 1.5 + 0.04 + 0.01;
  for (const Kernel kernel : {Kernel::kMatern52, Kernel::kSquaredExponential}) {
    const GaussianProcess gp = GaussianProcess::condition(d, kernel, MeanBasis::kZero, h);
    const auto r = kernel == Kernel::kMatern52 ? matern52 : squared_exponential;
    // At the training point, and 0.2 away on both axes: q = (0.2/0.2)^2 + (0.2/0.5)^2 = 1.16.
    for (const auto& [x, q] :
         {std::pair{Eigen::Vector2d(0.3, 0.6), 0.0}, std::pair{Eigen::Vector2d(0.5, 0.4), 1.16}}) {
      const double k = 1.5 * r(q);
      const Prediction p = gp.predict(x);
      CHECK(p.mean == Approx(k * 2.0 / big_k).epsilon(kClosedForm));
      CHECK(p.latent_variance == Approx(1.5 - k * k / big_k).epsilon(kClosedForm));
      CHECK(p.observation_variance == Approx(1.5 - k * k / big_k + 0.01).epsilon(kClosedForm));
    }
  }
}

TEST_CASE("GP: two training points with a constant mean against the 2x2 inverse by hand", "[rom]") {
  TrainingData d;
  d.x.resize(2, 1);
  d.x << 0.2, 0.7;
  d.y = Eigen::Vector2d(1.0, 3.0);
  d.noise_variance = Eigen::Vector2d(0.05, 0.1);
  const double sf2 = 2.0, l = 0.4, nu = 0.02;
  const GaussianProcess gp =
      GaussianProcess::condition(d, Kernel::kMatern52, MeanBasis::kConstant, hyper(sf2, {l}, nu));
  const double k12 = sf2 * matern52(std::pow(0.5 / l, 2));
  const double k11 = sf2 + 0.05 + nu, k22 = sf2 + 0.1 + nu;
  const double det = k11 * k22 - k12 * k12;
  // K^-1 = [k22, -k12; -k12, k11] / det.
  auto kinv = [&](double a, double b) {  // K^-1 (a, b)^T
    return std::pair{(k22 * a - k12 * b) / det, (-k12 * a + k11 * b) / det};
  };
  const auto [i1, i2] = kinv(1, 1);
  const double one_kinv_one = i1 + i2;
  const auto [y1, y2] = kinv(1.0, 3.0);
  const double beta = (y1 + y2) / one_kinv_one;  // GLS: (1^T K^-1 1)^-1 1^T K^-1 y
  CHECK(gp.state().beta[0] == Approx(beta).epsilon(kClosedForm));
  for (double x : {0.2, 0.45, 0.9}) {
    const double ka = sf2 * matern52(std::pow((x - 0.2) / l, 2));
    const double kb = sf2 * matern52(std::pow((x - 0.7) / l, 2));
    const auto [a1, a2] = kinv(1.0 - beta, 3.0 - beta);
    const auto [u1, u2] = kinv(ka, kb);
    const double mean = beta + ka * a1 + kb * a2;
    // R&W eq. 2.42: sf2 - k^T K^-1 k + (1 - 1^T K^-1 k)^2 / (1^T K^-1 1).
    const double r = 1 - (u1 + u2);
    const double var = sf2 - (ka * u1 + kb * u2) + r * r / one_kinv_one;
    const Prediction p = gp.predict(Eigen::VectorXd::Constant(1, x));
    CHECK(p.mean == Approx(mean).epsilon(kClosedForm));
    CHECK(p.latent_variance == Approx(var).epsilon(kClosedForm));
  }
}

TEST_CASE("GP: the marginal likelihood's gradient against central differences", "[rom]") {
  auto f = [](const Eigen::VectorXd& x) { return std::sin(3 * x[0]) + x[1] * x[1] - x[2]; };
  TrainingData d = test::sample(f, 25, 3, 0.1, 7, true);
  for (int i = 0; i < 25; ++i) d.noise_variance[i] = 0.01 + 0.002 * i;  // heteroscedastic
  const Eigen::VectorXd theta = log_parameters(hyper(0.8, {0.3, 0.7, 1.5}, 0.04));
  for (const Kernel kernel : {Kernel::kMatern52, Kernel::kSquaredExponential})
    for (const Likelihood like : {Likelihood::kRestricted, Likelihood::kMaximum}) {
      const MarginalLikelihood ml(d, MeanBasis::kLinear, kernel, like);
      double value = 0;
      Eigen::VectorXd g;
      REQUIRE(ml.evaluate(theta, &value, &g));
      // Central differences with step 1e-5 in log space: truncation ~1e-10 times the third
      // derivative, cancellation ~1e-16 |l| / 1e-5 ~ 1e-10 for |l| ~ 10; 1e-6 is far above
      // both and far below any error in a term of the gradient.
      const double step = 1e-5;
      for (Eigen::Index j = 0; j < theta.size(); ++j) {
        Eigen::VectorXd tp = theta, tm = theta;
        tp[j] += step;
        tm[j] -= step;
        double vp = 0, vm = 0;
        REQUIRE(ml.evaluate(tp, &vp, nullptr));
        REQUIRE(ml.evaluate(tm, &vm, nullptr));
        INFO(kernel_name(kernel) << ", " << likelihood_name(like) << ", parameter " << j);
        CHECK(g[j] == Approx((vp - vm) / (2 * step)).margin(1e-6).epsilon(1e-6));
      }
    }
}

TEST_CASE("GP: gradients of the mean and sd against central differences; batch = single", "[rom]") {
  auto f = [](const Eigen::VectorXd& x) { return std::cos(4 * x[0]) * x[1] + x[2]; };
  const TrainingData d = test::sample(f, 30, 3, 0.05, 3, true);
  for (const Kernel kernel : {Kernel::kMatern52, Kernel::kSquaredExponential}) {
    const GaussianProcess gp = GaussianProcess::condition(d, kernel, MeanBasis::kLinear,
                                                          hyper(0.5, {0.4, 0.6, 0.9}, 1e-3));
    for (const Eigen::Vector3d& x :
         {Eigen::Vector3d(0.21, 0.5, 0.77), Eigen::Vector3d(0.9, 0.1, 0.3)}) {
      const PredictionGradient g = gp.predict_gradient(x);
      const Prediction p = gp.predict(x);
      CHECK(g.mean == Approx(p.mean).epsilon(kClosedForm));
      CHECK(g.latent_sd == Approx(std::sqrt(p.latent_variance)).epsilon(1e-10));
      // Step 1e-6 on the unit cube: truncation ~1e-12 x the third derivative (length scales
      // >= 0.4), cancellation ~1e-10; 1e-6 relative separates them from a wrong term.
      INFO(kernel_name(kernel));
      test::check_against_differences(
          g, [&](const Eigen::VectorXd& y) { return gp.predict(y); }, x, 1e-6, 1e-6);
    }
    // 300 points: more than one block of the batch path. The two paths do the same arithmetic in
    // another order (blocked triangular solves): a few ulps of the signal variance.
    const Eigen::MatrixXd xs = sampling::sobol_points(300, 3);
    const BatchPrediction b = gp.predict_batch(xs);
    for (int i = 0; i < 300; ++i) {
      const Prediction p = gp.predict(xs.row(i).transpose());
      REQUIRE(b.mean[i] == Approx(p.mean).margin(1e-12));
      REQUIRE(b.latent_variance[i] == Approx(p.latent_variance).margin(1e-12));
      REQUIRE(b.observation_variance[i] == Approx(p.observation_variance).margin(1e-12));
    }
  }
}

TEST_CASE("GP: the batch path = the single points for every basis and kernel", "[rom]") {
  // The batch path's own arithmetic (posterior_rows: chunks of 16 points, padded) against the
  // single point's triangular solves, for each built-in basis (P = 0, 1, D + 1), at random points
  // and at the training points themselves, where the latent variance is the difference of two
  // nearly equal terms. 37 points: two whole chunks and a padded one.
  const MeanBasis basis = GENERATE(MeanBasis::kZero, MeanBasis::kConstant, MeanBasis::kLinear);
  const Kernel kernel = GENERATE(Kernel::kMatern52, Kernel::kSquaredExponential);
  auto f = [](const Eigen::VectorXd& x) { return std::sin(5 * x[0]) + x[1] * x[2]; };
  const TrainingData d = test::sample(f, 21, 3, 0.01, 5, true);
  const GaussianProcess gp =
      GaussianProcess::condition(d, kernel, basis, hyper(0.7, {0.3, 0.5, 0.8}, 1e-4));
  Eigen::MatrixXd xs(37, 3);
  xs.topRows(16) = sampling::sobol_points(16, 3);
  xs.bottomRows(21) = d.x;
  const BatchPrediction b = gp.predict_batch(xs);
  for (Eigen::Index i = 0; i < xs.rows(); ++i) {
    const Prediction p = gp.predict(xs.row(i).transpose());
    INFO(kernel_name(kernel) << ", basis " << static_cast<int>(basis) << ", point " << i);
    // The two paths round differently (another order of the same products, an exponential
    // within 1 ulp): up to 1e-15 here (1e-16 fails in most points, so the check is not
    // vacuous). 1e-13, some 150 ulps of the signal variance 0.7, leaves room for another
    // compiler's rounding and is 1e-9 of the latent variance at the training points (2e-4).
    // epsilon(0): Approx's default relative 1.2e-5 would hide any difference.
    CHECK(b.mean[i] == Approx(p.mean).epsilon(0).margin(1e-13));
    CHECK(b.latent_variance[i] == Approx(p.latent_variance).epsilon(0).margin(1e-13));
  }
}

TEST_CASE("GP: Branin recovered from noisy runs to below their noise", "[rom]") {
  // 80 runs of Branin (range 0.4 ... 308) with noise sd 2, each run's noise variance given.
  const double noise_sd = 2.0;
  const TrainingData d = test::sample(test::branin, 80, 2, noise_sd, 11, true);
  GaussianProcessOptions o;
  o.mean_basis = MeanBasis::kLinear;
  o.starts = 4;
  FitSummary s;
  const GaussianProcess gp = GaussianProcess::fit(d, o, &s);
  INFO(s.BriefReport());
  CHECK(s.termination != FitTermination::kOptimiserFailure);
  const Eigen::MatrixXd xt =
      sampling::sobol_points(1024, 2, {sampling::SobolScrambling::kLinearMatrixDigitalShift, 99});
  const BatchPrediction p = gp.predict_batch(xt);
  double se = 0, z2 = 0;
  for (int i = 0; i < xt.rows(); ++i) {
    const double e = p.mean[i] - test::branin(xt.row(i).transpose());
    se += e * e;
    z2 += e * e / p.latent_variance[i];
  }
  const double rms = std::sqrt(se / xt.rows());
  INFO("RMS error " << rms << ", RMS standardised error " << std::sqrt(z2 / xt.rows()));
  // A GP that averages neighbouring runs predicts the function better than one run measures
  // it: the error against the truth must be below the runs' noise sd.
  CHECK(rms < noise_sd);
  // Its latent sd must describe that error: RMS of error / sd between 1/2 and 2 (a factor two
  // either way is the loosest claim of calibrated uncertainty worth making).
  CHECK(std::sqrt(z2 / xt.rows()) > 0.5);
  CHECK(std::sqrt(z2 / xt.rows()) < 2.0);
}

TEST_CASE("GP: invalid options and data are refused with the field named", "[rom]") {
  const TrainingData d = test::sample(test::branin, 10, 2, 0.0, 1, false);
  GaussianProcessOptions o;
  std::string why;
  o.length_scale_min = -1;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("length_scale") != std::string::npos);
  o = {};
  o.nugget_ratio_min = 1e-14;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("nugget_ratio_min") != std::string::npos);
  o = {};
  o.starts = 0;
  CHECK_THROWS_WITH(GaussianProcess::fit(d, o), Catch::Contains("starts"));
  TrainingData bad = d;
  bad.x(3, 1) = 1.5;
  CHECK_THROWS_WITH(GaussianProcess::fit(bad, {}), Catch::Contains("x(3, 1)"));
  bad = d;
  bad.noise_variance = Eigen::VectorXd::Constant(10, 0.1);
  bad.noise_variance[4] = -1;
  CHECK_THROWS_WITH(GaussianProcess::fit(bad, {}), Catch::Contains("row 4"));
  bad = d;
  bad.h = Eigen::MatrixXd::Ones(10, 1);
  CHECK_THROWS_WITH(GaussianProcess::fit(bad, {}), Catch::Contains("kExplicit"));
  // An explicit basis with a repeated column.
  o = {};
  o.mean_basis = MeanBasis::kExplicit;
  bad.h = Eigen::MatrixXd::Ones(10, 2);
  CHECK_THROWS_WITH(GaussianProcess::fit(bad, o), Catch::Contains("rank 1"));
  const GaussianProcess gp = GaussianProcess::condition(d, Kernel::kMatern52, MeanBasis::kConstant,
                                                        hyper(1, {0.3, 0.3}, 1e-6));
  CHECK_THROWS_AS(gp.predict(Eigen::VectorXd::Zero(3)), InputError);
  CHECK_THROWS_AS(gp.predict(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Ones(1)), InputError);
}
