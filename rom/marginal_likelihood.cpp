#include "marginal_likelihood.hpp"

#include <cmath>
#include <memory>
#include <numbers>

#include "core/error.hpp"
#include "core/thread_scope.hpp"
#include "rom/enum_names.hpp"

namespace beltlab::rom {

namespace {
// In the order of Likelihood's values.
constexpr const char* kLikelihoodNames[] = {"restricted", "maximum"};
}  // namespace

std::string likelihood_name(Likelihood likelihood) {
  return name_or_error(likelihood, kLikelihoodNames, "likelihood");
}

Likelihood likelihood_from_name(const std::string& name, const std::string& what) {
  return value_or_error<Likelihood>(name, kLikelihoodNames, "likelihood", what);
}

Eigen::VectorXd log_parameters(const Hyperparameters& h) {
  const Eigen::Index dim = h.length_scales.size();
  Eigen::VectorXd theta(dim + 2);
  theta[0] = std::log(h.signal_variance);
  theta.segment(1, dim) = h.length_scales.array().log();
  theta[dim + 1] = std::log(h.nugget_variance / h.signal_variance);
  return theta;
}

Hyperparameters from_log_parameters(const Eigen::VectorXd& theta) {
  const Eigen::Index dim = theta.size() - 2;
  Hyperparameters h;
  h.signal_variance = std::exp(theta[0]);
  h.length_scales = theta.segment(1, dim).array().exp();
  h.nugget_variance = std::exp(theta[dim + 1]) * h.signal_variance;
  return h;
}

namespace {
// K = sigma_f^2 R + S + nugget I into k, with the scaled inputs xs and the scaled squared
// distances q on the way (the gradient needs them).
void build_covariance(Kernel kernel, const Hyperparameters& hp, const Eigen::MatrixXd& x,
                      const Eigen::VectorXd& noise, Eigen::MatrixXd* xs, Eigen::MatrixXd* q,
                      Eigen::MatrixXd* k) {
  xs->noalias() = x * hp.length_scales.cwiseInverse().asDiagonal();
  squared_distances(*xs, *xs, q);
  *k = *q;
  correlation_in_place(kernel, *k);
  *k *= hp.signal_variance;
  k->diagonal() += noise + Eigen::VectorXd::Constant(noise.size(), hp.nugget_variance);
}
}  // namespace

Eigen::MatrixXd training_covariance(Kernel kernel, const Hyperparameters& hp,
                                    const Eigen::MatrixXd& x, const Eigen::VectorXd& noise) {
  Eigen::MatrixXd xs, q, k;
  build_covariance(kernel, hp, x, noise, &xs, &q, &k);
  return k;
}

// Every matrix one evaluation needs, kept between evaluations: N x N matrices are above
// malloc's mmap threshold, and allocating them anew for each evaluation costs more in page
// faults than the factorisation itself.
struct MarginalLikelihood::Workspace {
  Eigen::MatrixXd xs;               // x / l
  Eigen::MatrixXd q;                // scaled squared distances
  Eigen::MatrixXd k;                // K
  Eigen::LLT<Eigen::MatrixXd> llt;  // K = L L^T
  Eigen::MatrixXd hs;               // L^-1 H
  Eigen::LLT<Eigen::MatrixXd> a;    // H^T K^-1 H = L_A L_A^T
  Eigen::VectorXd ys, rs, beta, alpha;
  double quad = 0;              // r^T K^-1 r
  Eigen::MatrixXd l_inv, p, m;  // L^-1, P (then E), M = L_A^-1 (L^-T L^-1 H)^T
};

MarginalLikelihood::MarginalLikelihood(const TrainingData& data, MeanBasis basis, Kernel kernel,
                                       Likelihood likelihood)
    : x_(data.x),
      h_(training_basis(data, basis)),
      y_(data.y),
      noise_(training_noise(data)),
      kernel_(kernel),
      likelihood_(likelihood),
      work_(std::make_unique<Workspace>()) {
  if (h_.cols() > 0) {
    const Eigen::LLT<Eigen::MatrixXd> hth(h_.transpose() * h_);
    half_log_det_hth_ = hth.matrixLLT().diagonal().array().log().sum();
  }
}

MarginalLikelihood::~MarginalLikelihood() = default;

bool MarginalLikelihood::factorise(const Hyperparameters& hp) const {
  Workspace& w = *work_;
  build_covariance(kernel_, hp, x_, noise_, &w.xs, &w.q, &w.k);
  w.llt.compute(w.k);
  if (w.llt.info() != Eigen::Success) return false;
  const auto diagonal = w.llt.matrixLLT().diagonal();
  if (!(diagonal.array() > 0).all() || !diagonal.allFinite()) return false;
  const auto lower = w.llt.matrixL();
  w.hs = lower.solve(h_);
  w.ys = lower.solve(y_);
  w.rs = w.ys;
  w.beta.resize(h_.cols());
  if (h_.cols() > 0) {
    w.a.compute(w.hs.transpose() * w.hs);
    if (w.a.info() != Eigen::Success || !(w.a.matrixLLT().diagonal().array() > 0).all())
      return false;
    w.beta = w.a.solve(w.hs.transpose() * w.ys);
    w.rs.noalias() -= w.hs * w.beta;
  }
  w.quad = w.rs.squaredNorm();
  w.alpha = w.llt.matrixU().solve(w.rs);
  return w.alpha.allFinite() && w.beta.allFinite();
}

double MarginalLikelihood::value() const {
  const Workspace& w = *work_;
  const double n = static_cast<double>(y_.size());
  const double log2pi = std::log(2 * std::numbers::pi);
  const double half_log_det_k = w.llt.matrixLLT().diagonal().array().log().sum();
  if (likelihood_ == Likelihood::kMaximum) return -0.5 * w.quad - half_log_det_k - 0.5 * n * log2pi;
  const double p = static_cast<double>(h_.cols());
  const double half_log_det_a = p > 0 ? w.a.matrixLLT().diagonal().array().log().sum() : 0.0;
  return -0.5 * w.quad - half_log_det_k - half_log_det_a + half_log_det_hth_ -
         0.5 * (n - p) * log2pi;
}

bool MarginalLikelihood::evaluate(const Eigen::VectorXd& theta, double* out_value,
                                  Eigen::VectorXd* gradient) const {
  // On the calling thread, as every GP computation (gaussian_process.cpp says why).
  const ThreadScope serial(1);
  const Eigen::Index n = x_.rows(), dim = x_.cols();
  const Hyperparameters hp = from_log_parameters(theta);
  if (!factorise(hp)) return false;
  *out_value = value();
  if (!std::isfinite(*out_value)) return false;
  if (!gradient) return true;
  Workspace& w = *work_;

  // P = K^-1 (ML) or K^-1 - W A^-1 W^T with W = K^-1 H (REML), from L^-1.
  w.l_inv.setIdentity(n, n);
  w.llt.matrixL().solveInPlace(w.l_inv);
  w.p.noalias() = w.l_inv.transpose() * w.l_inv;
  if (likelihood_ == Likelihood::kRestricted && h_.cols() > 0) {
    // W A^-1 W^T = M^T M with M = L_A^-1 (L^-T L^-1 H)^T.
    w.m.noalias() = (w.l_inv.transpose() * w.hs).transpose();
    w.a.matrixL().solveInPlace(w.m);
    w.p.noalias() -= w.m.transpose() * w.m;
  }
  // E = alpha alpha^T - P, in place: then dl/dtheta_j = 1/2 sum_ik E_ik (dK_j)_ik.
  w.p *= -1;
  w.p.noalias() += w.alpha * w.alpha.transpose();
  const Eigen::MatrixXd& e = w.p;
  gradient->resize(dim + 2);
  // dK/d(log sigma_f^2) = sigma_f^2 R + nugget I = K - S (the nugget is a ratio to sigma_f^2).
  const double trace_e = e.trace();
  (*gradient)[0] = 0.5 * ((e.array() * w.k.array()).sum() - e.diagonal().dot(noise_));
  // dK/d(log ratio) = nugget I.
  (*gradient)[dim + 1] = 0.5 * hp.nugget_variance * trace_e;
  // dK_ik/d(log l_d) = sigma_f^2 g(q_ik) ((x_id - x_kd) / l_d)^2, zero on the diagonal; the
  // symmetric pairs i < k count twice, which cancels the 1/2.
  Eigen::VectorXd g_l = Eigen::VectorXd::Zero(dim);
  for (Eigen::Index kcol = 0; kcol < n; ++kcol)
    for (Eigen::Index i = 0; i < kcol; ++i) {
      const double weight =
          e(i, kcol) * hp.signal_variance * correlation_slope(kernel_, w.q(i, kcol));
      for (Eigen::Index d = 0; d < dim; ++d) {
        const double delta = w.xs(i, d) - w.xs(kcol, d);
        g_l[d] += weight * delta * delta;
      }
    }
  gradient->segment(1, dim) = g_l;
  return gradient->allFinite();
}

bool MarginalLikelihood::condition(const Hyperparameters& hp, Conditioning* out) const {
  const ThreadScope serial(1);
  if (!factorise(hp)) return false;
  out->log_likelihood = value();
  out->cholesky = work_->llt.matrixL();
  out->beta = work_->beta;
  out->alpha = work_->alpha;
  return std::isfinite(out->log_likelihood);
}

}  // namespace beltlab::rom
