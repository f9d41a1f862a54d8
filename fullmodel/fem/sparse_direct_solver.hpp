#pragma once
// Sparse direct solves of the Newton systems: CHOLMOD supernodal Cholesky for symmetric positive
// definite tangents, UMFPACK LU where the tangent is unsymmetric (sliding friction) or not
// positive definite (CHOLMOD reports a non-positive pivot). The symbolic analysis (ordering,
// elimination tree) is done once per pattern and reused for every factorisation.
//
// factorise() and solve_factorised() split solve(): a modified Newton iteration (Dennis &
// Schnabel, Numerical Methods for Unconstrained Optimization, sec. 6.5 / Kelley, Iterative
// Methods for Linear and Nonlinear Equations, sec. 5.4 "the chord method") keeps the last
// factorisation and solves with it again.
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <string>

#include "block_pattern.hpp"

namespace beltlab::fem {

struct SolverTimings {
  long long cholmod_factorisations = 0, umfpack_factorisations = 0, analyses = 0;
  // CHOLMOD factorisations that found the matrix not positive definite, and went to UMFPACK
  long long cholmod_not_positive_definite = 0;
  long long solves = 0;  // back-substitutions (more than factorisations when one is reused)
  double analyse_s = 0, factorise_s = 0, solve_s = 0;
};

class SparseDirectSolver {
 public:
  SparseDirectSolver();
  /// Solves K x = b. symmetric: K is symmetric (full storage); CHOLMOD is tried first.
  /// Returns false if both factorisations fail (singular K). Equivalent to factorise() then
  /// solve_factorised().
  bool solve(const SparseMatrix& K, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool symmetric);
  /// Factorises K and keeps the factorisation (CHOLMOD first if symmetric, else or if CHOLMOD
  /// finds K not positive definite UMFPACK, as solve()). False: both failed, none is held.
  bool factorise(const SparseMatrix& K, bool symmetric);
  /// Solves with the held factorisation. False if none is held or x is not finite.
  bool solve_factorised(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  /// A factorisation is held (the last factorise() succeeded).
  bool has_factorisation() const { return !held_.empty(); }
  /// Drops the held factorisation (the next solve_factorised() fails until factorise()).
  void forget_factorisation() { held_.clear(); }
  const SolverTimings& timings() const { return t_; }
  /// "cholmod" or "umfpack": the method of the last successful solve.
  const std::string& last_method() const { return last_; }

 private:
  bool factorise_lu(const SparseMatrix& K);
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt_;
  Eigen::UmfPackLU<SparseMatrix> lu_;
  SparseMatrix lu_matrix_;  // the matrix lu_ factorised (it points into it)
  bool llt_analysed_ = false, lu_analysed_ = false;
  SolverTimings t_;
  std::string last_;
  std::string held_;  // method of the held factorisation; empty: none
};

}  // namespace beltlab::fem
