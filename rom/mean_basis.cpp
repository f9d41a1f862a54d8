#include "mean_basis.hpp"

#include "core/error.hpp"
#include "rom/enum_names.hpp"

namespace beltlab::rom {

namespace {
// In the order of MeanBasis's values.
constexpr const char* kBasisNames[] = {"zero", "constant", "linear", "explicit"};

void require_built_in(MeanBasis basis, const std::string& what) {
  if (basis != MeanBasis::kZero && basis != MeanBasis::kConstant && basis != MeanBasis::kLinear)
    throw InputError(what + ": the mean basis is '" + mean_basis_name(basis) +
                     "'; only zero, constant and linear are built in (give the basis rows "
                     "for an explicit one)");
}
}  // namespace

std::string mean_basis_name(MeanBasis basis) {
  return name_or_error(basis, kBasisNames, "mean basis");
}

MeanBasis mean_basis_from_name(const std::string& name, const std::string& what) {
  return value_or_error<MeanBasis>(name, kBasisNames, "mean basis", what);
}

int basis_size(MeanBasis basis, int dimension) {
  require_built_in(basis, "basis size");
  return basis == MeanBasis::kZero ? 0 : basis == MeanBasis::kConstant ? 1 : 1 + dimension;
}

void basis_rows_into(MeanBasis basis, const Eigen::Ref<const Eigen::MatrixXd>& x,
                     Eigen::MatrixXd* h) {
  const int p = basis_size(basis, static_cast<int>(x.cols()));
  h->resize(x.rows(), p);
  if (p > 0) h->col(0).setOnes();
  if (basis == MeanBasis::kLinear) h->rightCols(x.cols()) = x;
}

Eigen::MatrixXd basis_rows(MeanBasis basis, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd h;
  basis_rows_into(basis, x, &h);
  return h;
}

Eigen::MatrixXd basis_jacobian(MeanBasis basis, int dimension) {
  const int p = basis_size(basis, dimension);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(p, dimension);
  if (basis == MeanBasis::kLinear) j.bottomRows(dimension).setIdentity();
  return j;
}

}  // namespace beltlab::rom
