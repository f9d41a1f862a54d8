#include "gaussian_process.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/options_validity.hpp"
#include "core/thread_scope.hpp"
#include "rom/enum_names.hpp"
#include "rom/posterior_rows.hpp"
#include "sampling/sobol.hpp"

namespace beltlab::rom {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Eigen runs its matrix products on every OpenMP thread the process allows. For the few hundred
// runs of a GP the threads' start-up and waiting cost more than they save, badly so on a busy
// machine, so the GP's linear algebra runs on the calling thread (ThreadScope(1) in each entry
// point below); callers parallelise over GPs or over blocks of points instead.
constexpr int kEigenThreads = 1;

bool positive_finite(double v) {
  return std::isfinite(v) && v > 0;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void check_hyperparameters(const Hyperparameters& h, Eigen::Index dim, const std::string& what) {
  if (!positive_finite(h.signal_variance))
    throw InputError(what + ": signal_variance = " + number(h.signal_variance) +
                     "; allowed: finite and > 0");
  if (h.length_scales.size() != dim)
    throw InputError(what + ": " + std::to_string(h.length_scales.size()) + " length_scales for " +
                     std::to_string(dim) + " inputs");
  for (Eigen::Index d = 0; d < dim; ++d)
    if (!positive_finite(h.length_scales[d]))
      throw InputError(what + ": length_scales[" + std::to_string(d) +
                       "] = " + number(h.length_scales[d]) + "; allowed: finite and > 0");
  if (!positive_finite(h.nugget_variance))
    throw InputError(what + ": nugget_variance = " + number(h.nugget_variance) +
                     "; allowed: finite and > 0 (the nugget's lower bound keeps K well "
                     "conditioned)");
}

// The variance the signal-variance bounds are relative to: the residual variance of the
// least-squares fit of the basis (the part of y a GP must explain), else the mean noise, else 1.
double data_variance(const TrainingData& data, const Eigen::MatrixXd& h) {
  const Eigen::Index n = data.y.size(), p = h.cols();
  Eigen::VectorXd r = data.y;
  if (p > 0) r -= h * h.colPivHouseholderQr().solve(data.y);
  const double v = r.squaredNorm() / static_cast<double>(n - p);
  if (positive_finite(v) && v > 1e-300) return v;
  const double noise = training_noise(data).mean();
  return positive_finite(noise) ? noise : 1.0;
}

struct StartRun {
  const MarginalLikelihood* likelihood = nullptr;
  int evaluations = 0;
  double best_value = -kInfinity;
  Eigen::VectorXd best_theta;
};

// NLopt's objective: the log likelihood, maximised. With the nugget inside its bounds K is
// positive definite in exact arithmetic; a point where round-off still breaks the factorisation
// gets a value below any finite likelihood and a zero gradient, so the line search steps back.
double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* run = static_cast<StartRun*>(data);
  ++run->evaluations;
  const Eigen::Map<const Eigen::VectorXd> theta(x, n);
  double value = 0;
  Eigen::VectorXd gradient;
  if (!run->likelihood->evaluate(theta, &value, grad ? &gradient : nullptr)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return -1e300;
  }
  if (grad) std::copy(gradient.data(), gradient.data() + n, grad);
  if (value > run->best_value) {
    run->best_value = value;
    run->best_theta = theta;
  }
  return value;
}

}  // namespace

bool GaussianProcessOptions::IsValid(std::string* why) const {
  try {
    (void)kernel_name(kernel);
    (void)mean_basis_name(mean_basis);
    (void)likelihood_name(likelihood);
  } catch (const InputError& e) {
    return invalid(why, std::string("GP options: ") + e.what());
  }
  auto range = [&](const char* name, double lo, double hi) {
    if (positive_finite(lo) && positive_finite(hi) && lo < hi) return true;
    return invalid(why, "GP options: " + std::string(name) + " bounds [" + number(lo) + ", " +
                            number(hi) + "]; allowed: finite, > 0, min < max");
  };
  if (!range("length_scale", length_scale_min, length_scale_max)) return false;
  if (!range("signal_variance", signal_variance_min, signal_variance_max)) return false;
  if (!range("nugget_ratio", nugget_ratio_min, nugget_ratio_max)) return false;
  if (nugget_ratio_min < 1e-12)
    return invalid(
        why, "GP options: nugget_ratio_min = " + number(nugget_ratio_min) +
                 " below 1e-12: K's condition number (about N / nugget_ratio_min) would exceed "
                 "what a double Cholesky factorisation resolves");
  if (starts < 1 || starts > 1000)
    return invalid(why, "GP options: starts = " + std::to_string(starts) + "; allowed: 1..1000");
  if (max_evaluations < 1)
    return invalid(why, "GP options: max_evaluations = " + std::to_string(max_evaluations) +
                            "; allowed: >= 1");
  if (!(relative_tolerance > 0 && relative_tolerance < 1))
    return invalid(why, "GP options: relative_tolerance = " + number(relative_tolerance) +
                            "; allowed: (0, 1)");
  return true;
}

std::string termination_name(FitTermination termination) {
  // In the order of FitTermination's values.
  static constexpr const char* kNames[] = {"converged", "evaluation limit", "round-off limited",
                                           "optimiser failure"};
  return name_or_error(termination, kNames, "fit termination");
}

std::string FitSummary::BriefReport() const {
  std::ostringstream s;
  s << "GP fit: " << termination_name(termination) << ", log likelihood " << log_likelihood << ", "
    << converged_starts << "/" << starts << " starts converged, " << evaluations
    << " evaluations; signal variance " << hyperparameters.signal_variance << ", nugget "
    << hyperparameters.nugget_variance << ", length scales";
  for (Eigen::Index d = 0; d < hyperparameters.length_scales.size(); ++d)
    s << " " << hyperparameters.length_scales[d];
  for (const auto& b : at_bounds) s << "; " << b;
  return s.str();
}

GaussianProcess GaussianProcess::fit(const TrainingData& data,
                                     const GaussianProcessOptions& options, FitSummary* summary) {
  const ThreadScope serial(kEigenThreads);
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  check_training_data(data, options.mean_basis, "GP training data");
  const int dim = static_cast<int>(data.x.cols());
  const int n_theta = dim + 2;
  if (n_theta > sampling::SobolSequence::kMaxDimension)
    throw InputError("GP training data: " + std::to_string(dim) + " inputs; at most " +
                     std::to_string(sampling::SobolSequence::kMaxDimension - 2) +
                     " (the Sobol' starts' dimensions)");
  const MarginalLikelihood likelihood(data, options.mean_basis, options.kernel, options.likelihood);
  const double variance = data_variance(data, training_basis(data, options.mean_basis));

  // Bounds in theta = (log sigma_f^2, log l, log nugget ratio).
  Eigen::VectorXd lo(n_theta), hi(n_theta);
  lo[0] = std::log(variance * options.signal_variance_min);
  hi[0] = std::log(variance * options.signal_variance_max);
  lo.segment(1, dim).setConstant(std::log(options.length_scale_min));
  hi.segment(1, dim).setConstant(std::log(options.length_scale_max));
  lo[dim + 1] = std::log(options.nugget_ratio_min);
  hi[dim + 1] = std::log(options.nugget_ratio_max);
  const Eigen::VectorXd start_lo = lo + 0.25 * (hi - lo), start_hi = hi - 0.25 * (hi - lo);

  Eigen::MatrixXd starts(options.starts, n_theta);
  starts.row(0) = (0.5 * (start_lo + start_hi)).transpose();
  if (options.starts > 1) {
    sampling::SobolOptions sobol;
    sobol.seed = options.seed;
    const Eigen::MatrixXd u = sampling::sobol_points(options.starts - 1, n_theta, sobol);
    for (int s = 1; s < options.starts; ++s)
      starts.row(s) =
          start_lo.transpose() + u.row(s - 1).cwiseProduct((start_hi - start_lo).transpose());
  }

  FitSummary out;
  out.data_variance = variance;
  out.starts = options.starts;
  double best = -kInfinity;
  Eigen::VectorXd best_theta;
  const std::vector<double> lo_v(lo.data(), lo.data() + n_theta),
      hi_v(hi.data(), hi.data() + n_theta);
  for (int s = 0; s < options.starts; ++s) {
    StartRun run;
    run.likelihood = &likelihood;
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n_theta));
    opt.set_lower_bounds(lo_v);
    opt.set_upper_bounds(hi_v);
    opt.set_max_objective(objective, &run);
    opt.set_ftol_rel(options.relative_tolerance);
    opt.set_xtol_rel(options.relative_tolerance);
    opt.set_maxeval(options.max_evaluations);
    std::vector<double> x(n_theta);
    for (int i = 0; i < n_theta; ++i) x[i] = starts(s, i);
    FitTermination termination = FitTermination::kConverged;
    double f = 0;
    try {
      const nlopt::result result = opt.optimize(x, f);
      if (result == nlopt::MAXEVAL_REACHED || result == nlopt::MAXTIME_REACHED)
        termination = FitTermination::kEvaluationLimit;
    } catch (const nlopt::roundoff_limited&) {
      termination = FitTermination::kRoundoffLimited;
    } catch (const std::runtime_error&) {
      termination = FitTermination::kOptimiserFailure;
    }
    out.evaluations += run.evaluations;
    out.start_log_likelihoods.push_back(run.best_value);
    if (termination == FitTermination::kConverged) ++out.converged_starts;
    if (run.best_value > best) {
      best = run.best_value;
      best_theta = run.best_theta;
      out.termination = termination;
    }
  }
  if (!std::isfinite(best))
    throw InstabilityError(
        "GP fit: no optimiser start gave a finite likelihood (the covariance matrix was never "
        "positive definite); check the data for duplicated inputs with conflicting outputs and "
        "raise nugget_ratio_min");
  const char* names[] = {"signal_variance", "length_scale", "nugget_ratio"};
  for (int i = 0; i < n_theta; ++i) {
    const std::string name = i == 0 ? names[0]
                             : i == n_theta - 1
                                 ? names[2]
                                 : std::string(names[1]) + "[" + std::to_string(i - 1) + "]";
    // Within 1e-6 in the logarithm: the optimiser stopped on the bound.
    if (best_theta[i] < lo[i] + 1e-6)
      out.at_bounds.push_back(name + " at its lower bound " + number(std::exp(lo[i])));
    else if (best_theta[i] > hi[i] - 1e-6)
      out.at_bounds.push_back(name + " at its upper bound " + number(std::exp(hi[i])));
  }
  out.hyperparameters = from_log_parameters(best_theta);
  GaussianProcess gp =
      condition(data, options.kernel, options.mean_basis, out.hyperparameters, options.likelihood);
  out.log_likelihood = gp.state().log_likelihood;
  if (summary) *summary = std::move(out);
  return gp;
}

GaussianProcess GaussianProcess::condition(const TrainingData& data, Kernel kernel, MeanBasis basis,
                                           const Hyperparameters& hp, Likelihood likelihood) {
  const ThreadScope serial(kEigenThreads);
  (void)kernel_name(kernel);
  (void)likelihood_name(likelihood);
  check_training_data(data, basis, "GP training data");
  check_hyperparameters(hp, data.x.cols(), "GP hyperparameters");
  const MarginalLikelihood ml(data, basis, kernel, likelihood);
  Conditioning c;
  if (!ml.condition(hp, &c))
    throw InstabilityError(
        "GP: the covariance matrix is not positive definite at signal "
        "variance " +
        number(hp.signal_variance) + ", nugget " + number(hp.nugget_variance) +
        "; raise the nugget");
  GaussianProcessState s;
  s.kernel = kernel;
  s.mean_basis = basis;
  s.likelihood = likelihood;
  s.hyperparameters = hp;
  s.x = data.x;
  s.h = training_basis(data, basis);
  s.y = data.y;
  s.noise_variance = training_noise(data);
  s.cholesky = std::move(c.cholesky);
  s.alpha = std::move(c.alpha);
  s.beta = std::move(c.beta);
  s.scaling = data.scaling.dimension() ? data.scaling
                                       : UnitCubeScaling::identity(static_cast<int>(data.x.cols()));
  s.log_likelihood = c.log_likelihood;
  return GaussianProcess(std::move(s));
}

GaussianProcess::GaussianProcess(GaussianProcessState state) : state_(std::move(state)) {
  const ThreadScope serial(kEigenThreads);
  const std::string what = "GP state";
  (void)kernel_name(state_.kernel);
  (void)mean_basis_name(state_.mean_basis);
  (void)likelihood_name(state_.likelihood);
  const Eigen::Index n = state_.x.rows(), dim = state_.x.cols(), p = state_.h.cols();
  if (n == 0 || dim == 0) throw InputError(what + ": x is empty");
  auto need = [&](const std::string& field, Eigen::Index rows, Eigen::Index cols,
                  Eigen::Index want_rows, Eigen::Index want_cols, bool finite) {
    if (rows != want_rows || cols != want_cols)
      throw InputError(what + ": " + field + " is " + std::to_string(rows) + " x " +
                       std::to_string(cols) + ", expected " + std::to_string(want_rows) + " x " +
                       std::to_string(want_cols));
    if (!finite) throw InputError(what + ": " + field + " holds non-finite values");
  };
  need("x", n, dim, n, dim, state_.x.allFinite());
  need("h", state_.h.rows(), p, n, p, state_.h.allFinite());
  need("y", state_.y.size(), 1, n, 1, state_.y.allFinite());
  need("noise_variance", state_.noise_variance.size(), 1, n, 1, state_.noise_variance.allFinite());
  need("cholesky", state_.cholesky.rows(), state_.cholesky.cols(), n, n,
       state_.cholesky.allFinite());
  need("alpha", state_.alpha.size(), 1, n, 1, state_.alpha.allFinite());
  need("beta", state_.beta.size(), 1, p, 1, state_.beta.allFinite());
  if ((state_.noise_variance.array() < 0).any())
    throw InputError(what + ": noise_variance has negative values");
  if (state_.mean_basis != MeanBasis::kExplicit &&
      p != rom::basis_size(state_.mean_basis, static_cast<int>(dim)))
    throw InputError(what + ": h has " + std::to_string(p) + " columns; the " +
                     mean_basis_name(state_.mean_basis) + " basis on " + std::to_string(dim) +
                     " inputs has " +
                     std::to_string(rom::basis_size(state_.mean_basis, static_cast<int>(dim))));
  check_hyperparameters(state_.hyperparameters, dim, what + " hyperparameters");
  std::string why;
  if (!state_.scaling.IsValid(&why) || state_.scaling.dimension() != dim)
    throw InputError(what + ": scaling " +
                     (why.empty() ? "has " + std::to_string(state_.scaling.dimension()) +
                                        " inputs, x " + std::to_string(dim)
                                  : why));
  if (!std::isfinite(state_.log_likelihood))
    throw InputError(what + ": log_likelihood is not finite");
  const Eigen::MatrixXd& l = state_.cholesky;
  if (!(l.diagonal().array() > 0).all())
    throw InputError(what + ": cholesky has a diagonal entry <= 0");
  if (l.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff() != 0)
    throw InputError(what + ": cholesky is not lower triangular");

  // The factor must be that of K at the stored hyperparameters, and alpha must solve
  // K alpha = y - H beta. The tolerances are far above the round-off of a Cholesky
  // factorisation and two triangular solves (about N eps relative) and far below any change of
  // a stored value that would alter predictions noticeably.
  const Eigen::MatrixXd k =
      training_covariance(state_.kernel, state_.hyperparameters, state_.x, state_.noise_variance);
  const double k_scale = k.diagonal().maxCoeff();
  const double factor_error =
      (l.triangularView<Eigen::Lower>() * l.transpose() - k).cwiseAbs().maxCoeff();
  if (!(factor_error <= 1e-10 * k_scale))
    throw InputError(what +
                     ": cholesky does not factor the covariance of the stored "
                     "hyperparameters and inputs (largest deviation " +
                     number(factor_error) + " of " + number(k_scale) + ")");
  const Eigen::VectorXd r = state_.y - state_.h * state_.beta;
  const double residual = (k * state_.alpha - r).cwiseAbs().maxCoeff();
  const double scale =
      k.cwiseAbs().maxCoeff() * state_.alpha.lpNorm<1>() + r.lpNorm<Eigen::Infinity>();
  if (!(residual <= 1e-8 * scale))
    throw InputError(what + ": alpha and beta do not solve K alpha = y - H beta (residual " +
                     number(residual) + " of " + number(scale) + ")");

  inv_length_ = state_.hyperparameters.length_scales.cwiseInverse();
  scaled_x_ = state_.x * inv_length_.asDiagonal();
  scaled_x_t_ = scaled_x_.transpose();
  const auto lower = l.triangularView<Eigen::Lower>();
  whitened_basis_ = lower.solve(state_.h);
  // L^-T, for the batch path: v_i^T = k_i^T L^-T as a product (posterior_rows.hpp), which runs
  // several times faster than the blocked triangular solve for the N of a ROM (a few dozen), at
  // the accuracy of a triangular inverse (the error of each v grows with cond(L), not cond(K)).
  inverse_cholesky_t_ = lower.solve(Eigen::MatrixXd::Identity(l.rows(), l.cols())).transpose();
  k_inverse_basis_ = lower.transpose().solve(whitened_basis_);
  if (p > 0) {
    const Eigen::LLT<Eigen::MatrixXd> a(whitened_basis_.transpose() * whitened_basis_);
    if (a.info() != Eigen::Success)
      throw InputError(what +
                       ": H^T K^-1 H is not positive definite (the basis h is rank "
                       "deficient)");
    basis_cholesky_ = a.matrixL();
    inverse_basis_cholesky_t_ = basis_cholesky_.triangularView<Eigen::Lower>()
                                    .solve(Eigen::MatrixXd::Identity(p, p))
                                    .transpose();
    whitened_basis_solved_ = whitened_basis_ * inverse_basis_cholesky_t_;
  } else {
    basis_cholesky_.resize(0, 0);
    inverse_basis_cholesky_t_.resize(0, 0);
    whitened_basis_solved_.resize(state_.x.rows(), 0);
  }
}

Eigen::MatrixXd GaussianProcess::basis_at(const Eigen::MatrixXd& x) const {
  if (state_.mean_basis == MeanBasis::kExplicit)
    throw InputError("GP prediction: the GP's mean basis is explicit; give the basis rows h(x)");
  return basis_rows(state_.mean_basis, x);
}

void GaussianProcess::check_point(const Eigen::VectorXd& x, const Eigen::VectorXd* h) const {
  if (x.size() != dimension())
    throw InputError("GP prediction: x has " + std::to_string(x.size()) + " inputs, the GP " +
                     std::to_string(dimension()));
  if (!x.allFinite()) throw InputError("GP prediction: x is not finite");
  if (!h) return;
  if (state_.mean_basis != MeanBasis::kExplicit)
    throw InputError("GP prediction: basis rows given, but the GP's mean basis is the built-in '" +
                     mean_basis_name(state_.mean_basis) + "'");
  if (h->size() != basis_size() || !h->allFinite())
    throw InputError("GP prediction: h has " + std::to_string(h->size()) +
                     " terms (or non-finite ones); the GP's basis has " +
                     std::to_string(basis_size()));
}

void GaussianProcess::check_points(const Eigen::MatrixXd& x, const Eigen::MatrixXd* h) const {
  if (x.cols() != dimension())
    throw InputError("GP prediction: x has " + std::to_string(x.cols()) + " columns, the GP " +
                     std::to_string(dimension()) + " inputs");
  if (!x.allFinite()) throw InputError("GP prediction: x is not finite");
  if (!h) return;
  if (state_.mean_basis != MeanBasis::kExplicit)
    throw InputError("GP prediction: basis rows given, but the GP's mean basis is the built-in '" +
                     mean_basis_name(state_.mean_basis) + "'");
  if (h->rows() != x.rows() || h->cols() != basis_size() || !h->allFinite())
    throw InputError("GP prediction: h is " + std::to_string(h->rows()) + " x " +
                     std::to_string(h->cols()) + " (or not finite); expected " +
                     std::to_string(x.rows()) + " x " + std::to_string(basis_size()));
}

Prediction GaussianProcess::predict(const Eigen::VectorXd& x) const {
  check_point(x, nullptr);
  return predict_point(x, basis_at(x.transpose()).transpose());
}

Prediction GaussianProcess::predict(const Eigen::VectorXd& x, const Eigen::VectorXd& h) const {
  check_point(x, &h);
  return predict_point(x, h);
}

Prediction GaussianProcess::predict_point(const Eigen::VectorXd& x,
                                          const Eigen::VectorXd& h) const {
  const Eigen::Index n = training_size(), dim = dimension();
  const double sf2 = state_.hyperparameters.signal_variance;
  const Eigen::VectorXd xs = x.cwiseProduct(inv_length_);
  Eigen::VectorXd k(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double q = 0;
    const double* t = scaled_x_t_.col(j).data();
    for (Eigen::Index d = 0; d < dim; ++d) q += (xs[d] - t[d]) * (xs[d] - t[d]);
    k[j] = sf2 * correlation(state_.kernel, q);
  }
  Prediction out;
  // Eq. 2.41: mean = h^T beta + k^T K^-1 (y - H beta).
  out.mean = h.dot(state_.beta) + k.dot(state_.alpha);
  // Eq. 2.42: var = k** - k^T K^-1 k + R^T A^-1 R, R = h - H^T K^-1 k, A = H^T K^-1 H, with
  // v = L^-1 k: k^T K^-1 k = v.v and H^T K^-1 k = (L^-1 H)^T v.
  state_.cholesky.triangularView<Eigen::Lower>().solveInPlace(k);
  double var = sf2 - k.squaredNorm();
  if (basis_size() > 0) {
    Eigen::VectorXd rr = h - whitened_basis_.transpose() * k;
    basis_cholesky_.triangularView<Eigen::Lower>().solveInPlace(rr);
    var += rr.squaredNorm();
  }
  // Round-off can leave a variance a little below zero at a noise-free training point.
  out.latent_variance = std::max(var, 0.0);
  out.observation_variance = out.latent_variance + state_.hyperparameters.nugget_variance;
  return out;
}

BatchPrediction GaussianProcess::predict_batch(const Eigen::MatrixXd& x) const {
  check_points(x, nullptr);
  if (state_.mean_basis == MeanBasis::kExplicit) (void)basis_at(x);  // the InputError
  return predict_rows(x, nullptr);
}

BatchPrediction GaussianProcess::predict_batch(const Eigen::MatrixXd& x,
                                               const Eigen::MatrixXd& h) const {
  check_points(x, &h);
  return predict_rows(x, &h);
}

BatchPrediction GaussianProcess::predict_rows(const Eigen::MatrixXd& x,
                                              const Eigen::MatrixXd* h) const {
  const ThreadScope serial(kEigenThreads);
  const Eigen::Index m = x.rows();
  BatchPrediction out;
  out.mean.resize(m);
  out.latent_variance.resize(m);
  // Buffers reused by every block: a block's kernel matrix is too large for the small-object
  // allocator, and allocating it per block costs page faults.
  BlockWorkspace w;
  for (Eigen::Index b = 0; b < m; b += kBlockRows) {
    const Eigen::Index rows = std::min(kBlockRows, m - b);
    w.hb = h ? h->middleRows(b, rows) : basis_rows(state_.mean_basis, x.middleRows(b, rows));
    block(x.middleRows(b, rows), w.hb, w, out.mean.segment(b, rows),
          out.latent_variance.segment(b, rows));
  }
  out.observation_variance =
      (out.latent_variance.array() + state_.hyperparameters.nugget_variance).matrix();
  return out;
}

void GaussianProcess::predict_block(const Eigen::Ref<const Eigen::MatrixXd>& x, BlockWorkspace& w,
                                    Eigen::Ref<Eigen::VectorXd> mean,
                                    Eigen::Ref<Eigen::VectorXd> latent_variance) const {
  const ThreadScope serial(kEigenThreads);
  basis_rows_into(state_.mean_basis, x, &w.hb);
  block(x, w.hb, w, mean, latent_variance);
}

void GaussianProcess::block(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::MatrixXd& hb,
                            BlockWorkspace& w, Eigen::Ref<Eigen::VectorXd> mean,
                            Eigen::Ref<Eigen::VectorXd> latent_variance) const {
  const double sf2 = state_.hyperparameters.signal_variance;
  // The block's rows padded with zero points to whole chunks of posterior_rows (their values
  // are computed and dropped), then its kernel rows k_i^T and eqs. 2.41 and 2.42 as in
  // predict_point, for the block's points at once (posterior_rows.hpp).
  const Eigen::Index rows = x.rows(), p = basis_size();
  const Eigen::Index padded =
      (rows + kPosteriorChunkRows - 1) / kPosteriorChunkRows * kPosteriorChunkRows;
  w.scaled.resize(padded, x.cols());
  w.scaled.topRows(rows).noalias() = x * inv_length_.asDiagonal();
  w.scaled.bottomRows(padded - rows).setZero();
  w.padded_basis.resize(padded, p);
  w.padded_basis.topRows(rows) = hb;
  w.padded_basis.bottomRows(padded - rows).setZero();
  covariance_rows(state_.kernel, sf2, w.scaled, scaled_x_, &w.k);
  w.mean.resize(padded);
  w.latent_variance.resize(padded);
  const PosteriorFactors factors{state_.alpha,           state_.beta,
                                 inverse_cholesky_t_,    inverse_basis_cholesky_t_,
                                 whitened_basis_solved_, sf2};
  posterior_rows(factors, w.k, w.padded_basis, w.v, w.mean, w.latent_variance);
  mean = w.mean.head(rows);
  // Round-off can leave a variance a little below zero at a noise-free training point.
  latent_variance = w.latent_variance.head(rows).cwiseMax(0.0);
}

PredictionGradient GaussianProcess::predict_gradient(const Eigen::VectorXd& x) const {
  check_point(x, nullptr);
  return gradient_point(x, basis_at(x.transpose()).transpose(),
                        basis_jacobian(state_.mean_basis, dimension()));
}

PredictionGradient GaussianProcess::predict_gradient(const Eigen::VectorXd& x,
                                                     const Eigen::VectorXd& h,
                                                     const Eigen::MatrixXd& dh_dx) const {
  check_point(x, &h);
  if (dh_dx.rows() != basis_size() || dh_dx.cols() != dimension() || !dh_dx.allFinite())
    throw InputError("GP gradient: dh_dx is " + std::to_string(dh_dx.rows()) + " x " +
                     std::to_string(dh_dx.cols()) + " (or not finite); expected " +
                     std::to_string(basis_size()) + " x " + std::to_string(dimension()));
  return gradient_point(x, h, dh_dx);
}

PredictionGradient GaussianProcess::gradient_point(const Eigen::VectorXd& x,
                                                   const Eigen::VectorXd& h,
                                                   const Eigen::MatrixXd& dh_dx) const {
  const Eigen::Index n = training_size(), dim = dimension(), p = basis_size();
  const double sf2 = state_.hyperparameters.signal_variance;
  const Eigen::VectorXd xs = x.cwiseProduct(inv_length_);
  // k and dk/dx (N x D): dk_j/dx_d = -sigma_f^2 g(q_j) (x_d - x_jd) / l_d^2.
  Eigen::VectorXd k(n);
  Eigen::MatrixXd dk(n, dim);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* t = scaled_x_t_.col(j).data();
    double q = 0;
    for (Eigen::Index d = 0; d < dim; ++d) q += (xs[d] - t[d]) * (xs[d] - t[d]);
    k[j] = sf2 * correlation(state_.kernel, q);
    const double slope = -sf2 * correlation_slope(state_.kernel, q);
    for (Eigen::Index d = 0; d < dim; ++d) dk(j, d) = slope * (xs[d] - t[d]) * inv_length_[d];
  }
  PredictionGradient out;
  out.mean = h.dot(state_.beta) + k.dot(state_.alpha);
  out.mean_gradient = dh_dx.transpose() * state_.beta + dk.transpose() * state_.alpha;
  const auto lower = state_.cholesky.triangularView<Eigen::Lower>();
  const Eigen::VectorXd v = lower.solve(k);
  double var = sf2 - v.squaredNorm();
  // d var/dx = -2 (u + W w)^T dk + 2 w^T dh/dx with u = K^-1 k, W = K^-1 H, w = A^-1 R
  // (differentiating eq. 2.42; R = h - W^T k).
  Eigen::VectorXd c = lower.transpose().solve(v);
  Eigen::VectorXd dvar = Eigen::VectorXd::Zero(dim);
  if (p > 0) {
    Eigen::VectorXd z = h - whitened_basis_.transpose() * v;
    const auto la = basis_cholesky_.triangularView<Eigen::Lower>();
    la.solveInPlace(z);
    var += z.squaredNorm();
    const Eigen::VectorXd w = la.transpose().solve(z);
    c += k_inverse_basis_ * w;
    dvar += 2 * dh_dx.transpose() * w;
  }
  dvar -= 2 * dk.transpose() * c;
  var = std::max(var, 0.0);
  out.latent_sd = std::sqrt(var);
  // sd = sqrt(var): d sd = d var / (2 sd); where the variance vanishes (a noise-free training
  // point) the sd has a kink and the gradient is reported as zero.
  out.latent_sd_gradient =
      out.latent_sd > 0 ? (dvar / (2 * out.latent_sd)).eval() : Eigen::VectorXd::Zero(dim).eval();
  return out;
}

GaussianProcess::CovarianceFactors GaussianProcess::CovarianceFactors::row(Eigen::Index i) const {
  return {scaled_x.row(i), v.row(i), z.row(i)};
}

GaussianProcess::CovarianceFactors GaussianProcess::covariance_factors(
    const Eigen::MatrixXd& x, const Eigen::MatrixXd& h) const {
  const ThreadScope serial(kEigenThreads);
  check_points(x, nullptr);
  if (h.rows() != x.rows() || h.cols() != basis_size())
    throw InputError("GP covariance: h is " + std::to_string(h.rows()) + " x " +
                     std::to_string(h.cols()) + "; expected " + std::to_string(x.rows()) + " x " +
                     std::to_string(basis_size()));
  CovarianceFactors f;
  f.scaled_x = x * inv_length_.asDiagonal();
  squared_distances(f.scaled_x, scaled_x_, &f.v);
  correlation_in_place(state_.kernel, f.v);
  f.v *= state_.hyperparameters.signal_variance;
  state_.cholesky.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(f.v);
  f.z = h;
  if (basis_size() > 0) {
    f.z.noalias() -= f.v * whitened_basis_;
    basis_cholesky_.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(f.z);
  }
  return f;
}

Eigen::MatrixXd GaussianProcess::latent_covariance(const CovarianceFactors& a,
                                                   const CovarianceFactors& b) const {
  const ThreadScope serial(kEigenThreads);
  Eigen::MatrixXd c = squared_distances(a.scaled_x, b.scaled_x);
  correlation_in_place(state_.kernel, c);
  c *= state_.hyperparameters.signal_variance;
  c.noalias() -= a.v * b.v.transpose();
  if (basis_size() > 0) c.noalias() += a.z * b.z.transpose();
  return c;
}

}  // namespace beltlab::rom
