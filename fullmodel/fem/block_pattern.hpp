#pragma once
// The sparsity pattern of the belt's matrices (full storage, CSC), built once from the elements'
// control-point sets, with each element's scatter positions precomputed so that assembly adds
// straight into the value array (no triplets, no symbolic work per Newton iteration).
#include <Eigen/Sparse>
#include <utility>
#include <vector>

namespace beltlab::fem {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class BlockPattern {
 public:
  /// element_cps[e]: the control points of element e; 3 dofs per control point.
  BlockPattern(int dofs, const std::vector<std::vector<int>>& element_cps);
  /// With a period dof (index period_dof, the last one) and each element's period shifts, and
  /// extra couplings between control points of different elements (pairs (a, b): the 3 x 3
  /// blocks (a, b) and (b, a); belt self-contact, belt_self_contact.hpp).
  BlockPattern(int dofs, const std::vector<std::vector<int>>& element_cps,
               std::vector<std::vector<double>> element_shifts, int period_dof,
               const std::vector<std::pair<int, int>>& coupled_cps = {});

  int dofs() const { return dofs_; }
  /// A zero matrix with the pattern.
  SparseMatrix zero_matrix() const { return pattern_; }
  /// The same zero matrix, not copied: for whoever copies it only where it assembles a
  /// tangent (NewtonSystem::pattern).
  const SparseMatrix& zero_pattern() const { return pattern_; }
  /// Adds the dense element matrix Ke (3n x 3n, n = element_cps[e].size()) to K, scaled (K must
  /// have this pattern). No atomics: concurrent calls must be on elements that share no control
  /// point (ElementColouring). The (P, P) term is shared by all elements: given period_period,
  /// it is added to *period_period instead (for the caller to sum in a fixed order and add with
  /// add_period_period); without it, into K (serial use only).
  void add(SparseMatrix& K, int element, const Eigen::MatrixXd& Ke, double scale = 1.0,
           double* period_period = nullptr) const;
  /// As add, with the x coordinates of the element's points depending on P with these
  /// coefficients instead of the element's shifts (roll contact: minus the roll's own shift).
  void add(SparseMatrix& K, int element, const Eigen::MatrixXd& Ke, double scale,
           const std::vector<double>& period_shifts, double* period_period = nullptr) const;
  /// Adds value to the (P, P) entry; nothing without a period dof.
  void add_period_period(SparseMatrix& K, double value) const;
  /// Adds the dense matrix Ke (3n x 3n) over the control points cps (any, e.g. of two elements
  /// in contact), scaled, looking each entry up in K's pattern (serial use).
  /// Returns false, adding nothing, if a block is not in the pattern.
  bool add_dense(SparseMatrix& K, const std::vector<int>& cps, const Eigen::MatrixXd& Ke,
                 double scale = 1.0) const;
  /// -1: no period dof.
  int period_dof() const { return period_dof_; }
  /// Sets the rows and columns of fixed dofs to those of the identity.
  static void fix_dofs(SparseMatrix& K, const std::vector<char>& fixed);

 private:
  int dofs_;
  SparseMatrix pattern_;
  // scatter_[e][a*n*3 + b*3 + c]: index in the value array of (row 3 cp_a, column 3 cp_b + c).
  std::vector<std::vector<int>> scatter_;
  std::vector<int> element_size_;
  // Period dof: element shifts, value-array index of (local dof k, P) and (P, local dof k)
  // per element, and of (P, P).
  int period_dof_ = -1;
  std::vector<std::vector<double>> shifts_;
  std::vector<std::vector<int>> to_period_, from_period_;
  int period_period_ = -1;
  void add_blocks(SparseMatrix& K, int element, const Eigen::MatrixXd& Ke, double scale) const;
  void add_period_terms(SparseMatrix& K, int element, const Eigen::MatrixXd& Ke, double scale,
                        const std::vector<double>& shifts, double* period_period) const;
};

}  // namespace beltlab::fem
