#pragma once
// The posterior mean and latent variance of a conditioned Gaussian process at many points from
// their kernel rows (Rasmussen and Williams 2006, eqs. 2.41 and 2.42, universal kriging), in
// the whitened form of GaussianProcess:
//   mean_i = k_i . alpha + h_i . beta
//   var_i  = sf2 - |v_i|^2 + |z_i|^2,   v_i = U^T k_i,   z_i = A^T h_i - W^T v_i
// with U = L^-T (upper triangular, so v_ic = sum_{j <= c} k_ij U_jc), A = L_A^-T and
// W = L^-1 H L_A^-T. Sixteen points at a time in vector registers through every step: the same
// multiply-adds per point as the matrix products it stands for (N (N + 1) / 2 + N P + P^2 +
// N + P), without their packing of k and v into panels and their stores of v and z, which for
// the few dozen training points of a reduced model cost as much as the arithmetic.
#include <Eigen/Dense>

namespace beltlab::rom {

/// The conditioned GP's factors the batch path reads (references into the GP, which owns them).
struct PosteriorFactors {
  const Eigen::VectorXd& alpha;                     // K^-1 (y - H beta) (N)
  const Eigen::VectorXd& beta;                      // GLS mean coefficients (P)
  const Eigen::MatrixXd& inverse_cholesky_t;        // U = L^-T (N x N), upper triangular
  const Eigen::MatrixXd& inverse_basis_cholesky_t;  // A = L_A^-T (P x P)
  const Eigen::MatrixXd& whitened_basis_solved;     // W = L^-1 H L_A^-T (N x P)
  double signal_variance;                           // sf2
};

/// Points per pass: two registers of lanes.
inline constexpr Eigen::Index kPosteriorChunkRows = 16;

/// Mean and latent variance (before clipping at zero) at the rows of k (kernel rows, M x N,
/// M a multiple of kPosteriorChunkRows) with basis rows hb (M x P), into mean and
/// latent_variance (M each). v_chunk is scratch (resized to kPosteriorChunkRows x N).
void posterior_rows(const PosteriorFactors& f, const Eigen::MatrixXd& k, const Eigen::MatrixXd& hb,
                    Eigen::MatrixXd& v_chunk, Eigen::Ref<Eigen::VectorXd> mean,
                    Eigen::Ref<Eigen::VectorXd> latent_variance);

}  // namespace beltlab::rom
