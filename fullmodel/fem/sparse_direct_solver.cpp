#include "sparse_direct_solver.hpp"

#include <chrono>

namespace beltlab::fem {

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

SparseDirectSolver::SparseDirectSolver() {
  // A failed Cholesky (indefinite tangent) is expected and handled: keep CHOLMOD quiet.
  llt_.cholmod().print = 0;
}

bool SparseDirectSolver::solve(const SparseMatrix& K, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                               bool symmetric) {
  using clock = std::chrono::steady_clock;
  if (symmetric) {
    if (!llt_analysed_) {
      const auto t0 = clock::now();
      llt_.analyzePattern(K);
      t_.analyse_s += since(t0);
      ++t_.analyses;
      llt_analysed_ = true;
    }
    auto t0 = clock::now();
    llt_.factorize(K);
    t_.factorise_s += since(t0);
    ++t_.cholmod_factorisations;
    if (llt_.info() == Eigen::Success) {
      t0 = clock::now();
      x = llt_.solve(b);
      t_.solve_s += since(t0);
      if (llt_.info() == Eigen::Success && x.allFinite()) {
        last_ = "cholmod";
        return true;
      }
    }
  }
  if (!lu_analysed_) {
    const auto t0 = clock::now();
    lu_.analyzePattern(K);
    t_.analyse_s += since(t0);
    ++t_.analyses;
    lu_analysed_ = true;
  }
  auto t0 = clock::now();
  lu_.factorize(K);
  t_.factorise_s += since(t0);
  ++t_.umfpack_factorisations;
  if (lu_.info() != Eigen::Success) return false;
  t0 = clock::now();
  x = lu_.solve(b);
  t_.solve_s += since(t0);
  last_ = "umfpack";
  return x.allFinite();
}

}  // namespace beltlab::fem
