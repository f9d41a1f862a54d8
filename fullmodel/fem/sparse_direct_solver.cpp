#include "sparse_direct_solver.hpp"

#include <chrono>
#include <cmath>

namespace beltlab::fem {

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The symbolic analysis of K's pattern (ordering, elimination tree), timed and counted, the first
// time `solver` sees a matrix: it is reused for every factorisation of the pattern.
template <class Solver>
void analyse_once(Solver& solver, const SparseMatrix& K, bool& analysed, SolverTimings& t) {
  if (analysed) return;
  const auto t0 = std::chrono::steady_clock::now();
  solver.analyzePattern(K);
  t.analyse_s += since(t0);
  ++t.analyses;
  analysed = true;
}
}  // namespace

SparseDirectSolver::SparseDirectSolver() {
  // A failed Cholesky (indefinite tangent) is expected and handled: keep CHOLMOD quiet.
  llt_.cholmod().print = 0;
  // The orderings: a run factorises one pattern hundreds of times after one analysis, so the
  // analysis may search. CHOLMOD tries its whole suite (AMD, METIS, its nested dissections, the
  // natural order) and keeps the least fill, as its cholmod_core.h advises for many
  // factorisations of one pattern; UMFPACK likewise (UMFPACK_ORDERING_BEST: AMD or COLAMD,
  // METIS, and the better of them); on the belt's 2-D meshes nested dissection gives less fill
  // than AMD (bench/RESULTS.md "the belt's factorisations: OpenBLAS and the orderings").
  llt_.cholmod().nmethods = CHOLMOD_MAXMETHODS;
  lu_.umfpackControl()(UMFPACK_ORDERING) = UMFPACK_ORDERING_BEST;
}

bool SparseDirectSolver::solve(const SparseMatrix& K, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                               bool symmetric) {
  if (!factorise(K, symmetric)) return false;
  if (solve_factorised(b, x)) return true;
  // A Cholesky factor whose solve is not finite (as before the factorise/solve split): LU.
  return held_ == "cholmod" && factorise_lu(K) && solve_factorised(b, x);
}

bool SparseDirectSolver::factorise(const SparseMatrix& K, bool symmetric) {
  using clock = std::chrono::steady_clock;
  held_.clear();
  if (symmetric) {
    analyse_once(llt_, K, llt_analysed_, t_);
    const auto t0 = clock::now();
    llt_.factorize(K);
    t_.factorise_s += since(t0);
    ++t_.cholmod_factorisations;
    if (llt_.info() == Eigen::Success) {
      held_ = "cholmod";
      return true;
    }
    ++t_.cholmod_not_positive_definite;
  }
  return factorise_lu(K);
}

bool SparseDirectSolver::factorise_lu(const SparseMatrix& K) {
  using clock = std::chrono::steady_clock;
  held_.clear();
  analyse_once(lu_, K, lu_analysed_, t_);
  const auto t0 = clock::now();
  // Eigen's UmfPackLU keeps pointers into the matrix it factorised (UMFPACK's solve refines
  // with it): factorise a copy that lives as long as the factorisation.
  lu_matrix_ = K;
  lu_.factorize(lu_matrix_);
  t_.factorise_s += since(t0);
  ++t_.umfpack_factorisations;
  if (lu_.info() != Eigen::Success) return false;
  held_ = "umfpack";
  return true;
}

bool SparseDirectSolver::solve_factorised(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (held_.empty()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  if (held_ == "cholmod") {
    x = llt_.solve(b);
    if (llt_.info() != Eigen::Success) x.setConstant(NAN);
  } else {
    x = lu_.solve(b);
  }
  t_.solve_s += since(t0);
  ++t_.solves;
  if (!x.allFinite()) return false;
  last_ = held_;
  return true;
}

}  // namespace beltlab::fem
