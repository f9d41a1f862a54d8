#pragma once
// The sparsity pattern of the belt's matrices (full storage, CSC), built once from the elements'
// control-point sets, with each element's scatter positions precomputed so that assembly adds
// straight into the value array (no triplets, no symbolic work per Newton iteration).
#include <Eigen/Sparse>
#include <vector>

namespace beltlab::fem {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class BlockPattern {
 public:
  /// element_cps[e]: the control points of element e; 3 dofs per control point.
  BlockPattern(int dofs, const std::vector<std::vector<int>>& element_cps);

  int dofs() const { return dofs_; }
  /// A zero matrix with the pattern.
  SparseMatrix zero_matrix() const { return pattern_; }
  /// Adds the dense element matrix Ke (3n x 3n, n = element_cps[e].size()) to K, scaled.
  /// Thread safe (atomic adds) when K has this pattern.
  void add(SparseMatrix& K, int element, const Eigen::MatrixXd& Ke, double scale = 1.0) const;
  /// Sets the rows and columns of fixed dofs to those of the identity.
  static void fix_dofs(SparseMatrix& K, const std::vector<char>& fixed);

 private:
  int dofs_;
  SparseMatrix pattern_;
  // scatter_[e][a*n*3 + b*3 + c]: index in the value array of (row 3 cp_a, column 3 cp_b + c).
  std::vector<std::vector<int>> scatter_;
  std::vector<int> element_size_;
};

}  // namespace beltlab::fem
