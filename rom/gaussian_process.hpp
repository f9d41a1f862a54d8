#pragma once
// Gaussian-process regression with a generalised-least-squares mean (universal kriging):
//   y_i = h(x_i)^T beta + f(x_i) + e_i,  f ~ GP(0, sigma_f^2 r(x, x'; l)),
//   e_i ~ N(0, s_i^2 + nugget),
// s_i^2 each run's own known noise variance, the nugget a fitted homoscedastic extra noise.
// Predictions follow Rasmussen and Williams (2006), eqs. 2.41 and 2.42 (the variance includes
// the uncertainty of beta); hyperparameters maximise the restricted (default) or the profile
// likelihood (marginal_likelihood.hpp) with NLopt's L-BFGS from space-filling starts.
// Inputs are on the unit cube (UnitCubeScaling maps physical inputs there).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "rom/kernel.hpp"
#include "rom/marginal_likelihood.hpp"
#include "rom/mean_basis.hpp"
#include "rom/training_data.hpp"
#include "rom/unit_cube_scaling.hpp"

namespace beltlab::rom {

struct GaussianProcessOptions {
  Kernel kernel = Kernel::kMatern52;
  MeanBasis mean_basis = MeanBasis::kConstant;
  Likelihood likelihood = Likelihood::kRestricted;
  // Search box of the hyperparameters (the optimiser works on their logarithms).
  double length_scale_min = 0.01;  // fractions of the unit cube
  double length_scale_max = 100;
  // Relative to the data's variance about the least-squares fit of the mean basis (or, where
  // that is zero, the mean noise variance, or 1).
  double signal_variance_min = 1e-4;
  double signal_variance_max = 1e3;
  // nugget / signal variance: the lower bound keeps cond(K) below about N / nugget_ratio_min.
  double nugget_ratio_min = 1e-8;
  double nugget_ratio_max = 1e4;
  /// Optimiser starts: the centre of the start box, then scrambled Sobol' points in it. The start
  /// box is the middle half of each log range (the edges are plateaus where gradients vanish).
  int starts = 8;
  int max_evaluations = 400;         // per start
  double relative_tolerance = 1e-9;  // NLopt ftol_rel and xtol_rel
  std::uint64_t seed = 0;            // scrambles the starts
  bool IsValid(std::string* why) const;
};

enum class FitTermination {
  kConverged,         // the best start met the tolerance
  kEvaluationLimit,   // the best start used max_evaluations
  kRoundoffLimited,   // NLopt stopped on round-off; its best point is kept
  kOptimiserFailure,  // NLopt reported a failure; the best point it evaluated is kept
};
std::string termination_name(FitTermination termination);

struct FitSummary {
  FitTermination termination = FitTermination::kConverged;  // of the best start
  double log_likelihood = 0;                                // at the chosen hyperparameters
  Hyperparameters hyperparameters;
  double data_variance = 0;  // what the signal variance bounds are relative to
  int starts = 0;
  int converged_starts = 0;
  int evaluations = 0;  // likelihood evaluations over all starts
  /// The best log likelihood of each start (-infinity where a start found no finite value).
  std::vector<double> start_log_likelihoods;
  /// Hyperparameters at a bound of the search box, e.g. "length_scale[2] at its upper bound
  /// 100" (an input without detectable effect).
  std::vector<std::string> at_bounds;
  std::string BriefReport() const;
};

/// Everything a fitted GP is: what files hold (gaussian_process_hdf5.hpp).
struct GaussianProcessState {
  Kernel kernel = Kernel::kMatern52;
  MeanBasis mean_basis = MeanBasis::kConstant;
  Likelihood likelihood = Likelihood::kRestricted;
  Hyperparameters hyperparameters;
  Eigen::MatrixXd x;               // N x D training inputs, unit cube
  Eigen::MatrixXd h;               // N x P basis rows at x
  Eigen::VectorXd y;               // N outputs
  Eigen::VectorXd noise_variance;  // N known noise variances
  Eigen::MatrixXd cholesky;        // N x N lower L, K = L L^T
  Eigen::VectorXd alpha;           // K^-1 (y - H beta)
  Eigen::VectorXd beta;            // P GLS mean coefficients
  UnitCubeScaling scaling;         // physical inputs -> unit cube
  double log_likelihood = 0;
};

struct Prediction {
  double mean = 0;
  double latent_variance = 0;       // of f(x) + h^T beta, beta's uncertainty included
  double observation_variance = 0;  // latent + nugget: a new run without its own noise
};

struct BatchPrediction {
  Eigen::VectorXd mean, latent_variance, observation_variance;
};

struct PredictionGradient {
  double mean = 0, latent_sd = 0;
  Eigen::VectorXd mean_gradient;       // d mean / dx, unit-cube inputs
  Eigen::VectorXd latent_sd_gradient;  // d sqrt(latent variance) / dx (zero where it is zero)
};

class GaussianProcess {
 public:
  /// Hyperparameters by maximum (restricted) likelihood, then conditioning on the data.
  /// InputError for invalid options or data; InstabilityError if no start gives a finite
  /// likelihood.
  static GaussianProcess fit(const TrainingData& data, const GaussianProcessOptions& options,
                             FitSummary* summary = nullptr);
  /// Conditioning at given hyperparameters (no fit). InstabilityError if K is not positive
  /// definite there.
  static GaussianProcess condition(const TrainingData& data, Kernel kernel, MeanBasis basis,
                                   const Hyperparameters& hyperparameters,
                                   Likelihood likelihood = Likelihood::kRestricted);
  /// From a stored state, checked: sizes, finite values, positive hyperparameters, and that the
  /// Cholesky factor, alpha and beta belong to the data and hyperparameters (InputError naming
  /// the field otherwise).
  explicit GaussianProcess(GaussianProcessState state);

  const GaussianProcessState& state() const { return state_; }
  int dimension() const { return static_cast<int>(state_.x.cols()); }
  int basis_size() const { return static_cast<int>(state_.h.cols()); }
  int training_size() const { return static_cast<int>(state_.x.rows()); }

  /// One point (unit cube), built-in basis.
  Prediction predict(const Eigen::VectorXd& x) const;
  /// One point with its basis row h(x) (MeanBasis::kExplicit).
  Prediction predict(const Eigen::VectorXd& x, const Eigen::VectorXd& h) const;
  /// The rows of x (M x D) in blocks of many points at once (the kernel rows, then
  /// posterior_rows.hpp); built-in basis, or explicit with h (M x P).
  BatchPrediction predict_batch(const Eigen::MatrixXd& x) const;
  BatchPrediction predict_batch(const Eigen::MatrixXd& x, const Eigen::MatrixXd& h) const;
  /// The buffers of predict_block, kept by a caller that predicts many blocks (no allocation
  /// after the first block).
  struct BlockWorkspace {
    Eigen::MatrixXd scaled, k, v, hb, padded_basis;  // v: posterior_rows' scratch
    Eigen::VectorXd mean, latent_variance;
  };
  /// Rows per block that keep a block's kernel matrix (rows x N doubles) in the L2 cache.
  static constexpr Eigen::Index kBlockRows = 256;
  /// Mean and latent variance at the rows of x (at most kBlockRows, unit cube, built-in basis),
  /// written to mean and latent_variance (x.rows() each). Unchecked: the caller has checked the
  /// points (predict_batch does; so does ReducedModel::predict_batch).
  void predict_block(const Eigen::Ref<const Eigen::MatrixXd>& x, BlockWorkspace& w,
                     Eigen::Ref<Eigen::VectorXd> mean,
                     Eigen::Ref<Eigen::VectorXd> latent_variance) const;
  /// Mean and latent standard deviation with their gradients in x; built-in basis, or explicit
  /// with h and its Jacobian dh_dx (P x D).
  PredictionGradient predict_gradient(const Eigen::VectorXd& x) const;
  PredictionGradient predict_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& h,
                                      const Eigen::MatrixXd& dh_dx) const;

  /// The basis rows of a built-in basis at the rows of x (InputError for kExplicit).
  Eigen::MatrixXd basis_at(const Eigen::MatrixXd& x) const;

  /// Factors of the posterior covariance of the latent function at a set of points:
  /// cov(a_i, b_j) = sigma_f^2 r(a_i, b_j) - v_a,i . v_b,j + z_a,i . z_b,j with
  /// v = L^-1 k(X, .) and z = L_A^-1 (h - H^T K^-1 k), A = H^T K^-1 H.
  struct CovarianceFactors {
    Eigen::MatrixXd scaled_x;  // rows x / l
    Eigen::MatrixXd v, z;      // rows v_i^T (N), z_i^T (P)
    CovarianceFactors row(Eigen::Index i) const;
  };
  CovarianceFactors covariance_factors(const Eigen::MatrixXd& x, const Eigen::MatrixXd& h) const;
  Eigen::MatrixXd latent_covariance(const CovarianceFactors& a, const CovarianceFactors& b) const;

 private:
  void check_point(const Eigen::VectorXd& x, const Eigen::VectorXd* h) const;
  void check_points(const Eigen::MatrixXd& x, const Eigen::MatrixXd* h) const;
  Prediction predict_point(const Eigen::VectorXd& x, const Eigen::VectorXd& h) const;
  PredictionGradient gradient_point(const Eigen::VectorXd& x, const Eigen::VectorXd& h,
                                    const Eigen::MatrixXd& dh_dx) const;
  // h null: the built-in basis, block by block.
  BatchPrediction predict_rows(const Eigen::MatrixXd& x, const Eigen::MatrixXd* h) const;
  // One block; hb its basis rows.
  void block(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::MatrixXd& hb,
             BlockWorkspace& w, Eigen::Ref<Eigen::VectorXd> mean,
             Eigen::Ref<Eigen::VectorXd> latent_variance) const;

  GaussianProcessState state_;
  // Derived from the state alone (so a stored GP predicts bitwise as the one that was written).
  Eigen::VectorXd inv_length_;          // 1 / l
  Eigen::MatrixXd scaled_x_;            // N x D, x / l
  Eigen::MatrixXd scaled_x_t_;          // D x N, its transpose (contiguous per training point)
  Eigen::MatrixXd whitened_basis_;      // L^-1 H (N x P)
  Eigen::MatrixXd inverse_cholesky_t_;  // L^-T (N x N)
  Eigen::MatrixXd inverse_basis_cholesky_t_;  // L_A^-T (P x P), L_A = basis_cholesky_
  Eigen::MatrixXd whitened_basis_solved_;     // L^-1 H L_A^-T (N x P)
  Eigen::MatrixXd basis_cholesky_;            // chol(H^T K^-1 H) (P x P)
  Eigen::MatrixXd k_inverse_basis_;           // K^-1 H (N x P)
};

}  // namespace beltlab::rom
