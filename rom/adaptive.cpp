#include "adaptive.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/options_validity.hpp"
#include "sampling/sobol.hpp"

namespace beltlab::rom {

namespace {

constexpr int kMaxIntegratedCandidates = 4096;

// The index of the largest value among those not yet chosen (the first of equal ones).
Eigen::Index best_remaining(const Eigen::VectorXd& value, const std::vector<bool>& chosen) {
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < value.size(); ++i)
    if (!chosen[i] && (best < 0 || value[i] > value[best])) best = i;
  return best;
}

}  // namespace

bool AdaptiveOptions::IsValid(std::string* why) const {
  if (criterion != AdaptiveCriterion::kMaximumVariance &&
      criterion != AdaptiveCriterion::kIntegratedVarianceReduction)
    return invalid(why,
                   "adaptive options: unknown criterion; allowed: maximum variance, integrated "
                   "variance reduction");
  if (candidates < 1)
    return invalid(why,
                   "adaptive options: candidates = " + std::to_string(candidates) + "; need >= 1");
  if (criterion == AdaptiveCriterion::kIntegratedVarianceReduction &&
      candidates > kMaxIntegratedCandidates)
    return invalid(why, "adaptive options: candidates = " + std::to_string(candidates) +
                            " for the integrated criterion; allowed: 1.." +
                            std::to_string(kMaxIntegratedCandidates) +
                            " (it holds their covariance)");
  if (!std::isfinite(new_run_noise_variance) || new_run_noise_variance < 0)
    return invalid(why, "adaptive options: new_run_noise_variance = " +
                            std::to_string(new_run_noise_variance) + "; allowed: finite and >= 0");
  return true;
}

AdaptiveChoice next_design_points(const GaussianProcess& gp, int count,
                                  const AdaptiveOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  sampling::SobolOptions sobol;
  sobol.seed = options.seed;
  const Eigen::MatrixXd c = sampling::sobol_points(options.candidates, gp.dimension(), sobol);
  return next_design_points(gp, c, gp.basis_at(c), count, options);
}

AdaptiveChoice next_design_points(const GaussianProcess& gp, const Eigen::MatrixXd& candidates,
                                  const Eigen::MatrixXd& candidate_basis, int count,
                                  const AdaptiveOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const Eigen::Index m = candidates.rows();
  if (count < 1 || count > m)
    throw InputError("adaptive design: count = " + std::to_string(count) + " for " +
                     std::to_string(m) + " candidates; allowed: 1.." + std::to_string(m));
  const bool integrated = options.criterion == AdaptiveCriterion::kIntegratedVarianceReduction;
  if (integrated && m > kMaxIntegratedCandidates)
    throw InputError("adaptive design: " + std::to_string(m) +
                     " candidates for the integrated criterion; allowed: at most " +
                     std::to_string(kMaxIntegratedCandidates));
  const GaussianProcess::CovarianceFactors f = gp.covariance_factors(candidates, candidate_basis);
  const double noise = gp.state().hyperparameters.nugget_variance + options.new_run_noise_variance;

  AdaptiveChoice out;
  out.candidates = candidates;
  out.points.resize(count, candidates.cols());
  out.criterion.resize(count);
  out.variance_at_choice.resize(count);
  std::vector<bool> chosen(m, false);

  // The variances: diag of the posterior covariance, sigma_f^2 - |v_i|^2 + |z_i|^2.
  Eigen::VectorXd var = (gp.state().hyperparameters.signal_variance -
                         f.v.rowwise().squaredNorm().array() + f.z.rowwise().squaredNorm().array())
                            .matrix()
                            .cwiseMax(0.0);
  Eigen::MatrixXd cov;  // the integrated criterion's full covariance, updated in place
  if (integrated) cov = gp.latent_covariance(f, f);
  // The maximum-variance path keeps the rank-one updates' columns phi_t instead (an incremental
  // Cholesky factor of the chosen points' covariance): cov_t(., a) = cov_0(., a) - Phi Phi(a)^T.
  Eigen::MatrixXd phi(m, integrated ? 0 : count);

  for (int t = 0; t < count; ++t) {
    Eigen::Index a;
    if (integrated) {
      const Eigen::VectorXd reduction =
          (cov.colwise().squaredNorm().transpose().array() / (var.array() + noise)).matrix() /
          static_cast<double>(m);
      a = best_remaining(reduction, chosen);
      out.criterion[t] = reduction[a];
    } else {
      a = best_remaining(var, chosen);
      out.criterion[t] = var[a];
    }
    chosen[a] = true;
    out.candidate_index.push_back(static_cast<int>(a));
    out.points.row(t) = candidates.row(a);
    out.variance_at_choice[t] = var[a];
    const double denominator = var[a] + noise;
    if (!(denominator > 0))
      throw InstabilityError(
          "adaptive design: the variance at the chosen point plus the noise "
          "is zero; the GP has no nugget");
    Eigen::VectorXd column;
    if (integrated) {
      column = cov.col(a);
      cov.noalias() -= column * column.transpose() / denominator;
    } else {
      column = gp.latent_covariance(f, f.row(a));
      if (t > 0) column.noalias() -= phi.leftCols(t) * phi.row(a).head(t).transpose();
      phi.col(t) = column / std::sqrt(denominator);
    }
    var = (var.array() - column.array().square() / denominator).matrix().cwiseMax(0.0);
  }
  out.variance_after = var;
  return out;
}

}  // namespace beltlab::rom
