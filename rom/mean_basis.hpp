#pragma once
// The regression functions h(x) of the GP's mean h(x)^T beta, beta estimated by generalised
// least squares (universal kriging; Rasmussen and Williams 2006, section 2.7).
#include <Eigen/Dense>
#include <string>

namespace beltlab::rom {

enum class MeanBasis {
  kZero,      // no mean terms (simple kriging about zero)
  kConstant,  // h = (1)
  kLinear,    // h = (1, x_1, ..., x_D)
  kExplicit,  // the caller gives the rows h(x) (N x P at training, one row per prediction)
};

/// "zero", "constant", "linear" or "explicit" (the names in files).
std::string mean_basis_name(MeanBasis basis);
/// The basis of a name written by mean_basis_name; InputError naming `what` otherwise.
MeanBasis mean_basis_from_name(const std::string& name, const std::string& what);

/// P, the number of terms of a built-in basis on D inputs (InputError for kExplicit).
int basis_size(MeanBasis basis, int dimension);
/// The rows h(x_i)^T of a built-in basis at the rows of x (n x P).
Eigen::MatrixXd basis_rows(MeanBasis basis, const Eigen::MatrixXd& x);
/// The same into *h (resized; its storage reused when the size is the same).
void basis_rows_into(MeanBasis basis, const Eigen::Ref<const Eigen::MatrixXd>& x,
                     Eigen::MatrixXd* h);
/// dh/dx (P x D) of a built-in basis; constant for the bases above.
Eigen::MatrixXd basis_jacobian(MeanBasis basis, int dimension);

}  // namespace beltlab::rom
