#pragma once
// Sparse direct solves of the Newton systems: CHOLMOD supernodal Cholesky for symmetric positive
// definite tangents, UMFPACK LU where the tangent is unsymmetric (sliding friction) or not
// positive definite (CHOLMOD reports a non-positive pivot). The symbolic analysis (ordering,
// elimination tree) is done once per pattern and reused for every factorisation.
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <string>

#include "block_pattern.hpp"

namespace beltlab::fem {

struct SolverTimings {
  long long cholmod_factorisations = 0, umfpack_factorisations = 0, analyses = 0;
  double analyse_s = 0, factorise_s = 0, solve_s = 0;
};

class SparseDirectSolver {
 public:
  SparseDirectSolver();
  /// Solves K x = b. symmetric: K is symmetric (full storage); CHOLMOD is tried first.
  /// Returns false if both factorisations fail (singular K).
  bool solve(const SparseMatrix& K, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool symmetric);
  const SolverTimings& timings() const { return t_; }
  /// "cholmod" or "umfpack": the method of the last successful solve.
  const std::string& last_method() const { return last_; }

 private:
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt_;
  Eigen::UmfPackLU<SparseMatrix> lu_;
  bool llt_analysed_ = false, lu_analysed_ = false;
  SolverTimings t_;
  std::string last_;
};

}  // namespace beltlab::fem
