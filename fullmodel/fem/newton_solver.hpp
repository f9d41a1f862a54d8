#pragma once
// Newton-Raphson for the belt's nonlinear equations r(x) = f_ext - f_int(x) = 0, safeguarded by a
// backtracking line search on |r| (Dennis & Schnabel, Numerical Methods for Unconstrained
// Optimization, sec. 6.3) and an optional pseudo-transient tangent shift K + mu s I with
// mu ~ |r|/|r0| (Kelley & Keyes, SIAM J. Numer. Anal. 35, 1998), which keeps the first
// iterations well posed while a belt still floats free of its rolls and vanishes at convergence.
#include <functional>
#include <string>
#include <vector>

#include "block_pattern.hpp"
#include "fullmodel/core/error.hpp"
#include "sparse_direct_solver.hpp"

namespace beltlab::fem {

struct NewtonOptions {
  int max_iterations = 40;
  double relative_tolerance = 1e-9;  // |r| <= tol * force scale
  double absolute_tolerance = 1e-9;  // N: |r| floor (problems with no net load)
  int line_search_halvings = 10;
  int nonmonotone_iterations = 4;      // iterations allowed to raise |r| (bounded below)
  double residual_growth_limit = 1e6;  // largest accepted rise of |r| in those iterations
  double increment_tolerance = 1e-13;  // |dx|_inf / (1 + |x|_inf) at round-off level
  double tangent_shift = 0.0;          // mu0 relative to the mean tangent diagonal; 0: off
  bool verbose = false;                // print each iteration to stderr (BELTLAB_NEWTON_VERBOSE)
  std::string failure_state_path;      // where a failed solve saves x and r (CSV); empty: none
};

/// Evaluates the residual r = f_ext - f_int at x and, if K is not null, the tangent -dr/dx into
/// K (which has the system's pattern). Sets `symmetric` (false: UMFPACK) and `force_scale`
/// (a magnitude of the forces in play for the relative tolerance).
struct NewtonSystem {
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r, SparseMatrix* K, bool& symmetric,
                     double& force_scale)>
      evaluate;
  SparseMatrix pattern;
  std::vector<char> fixed;  // 1: dof prescribed (its value stays as given in x)
};

struct NewtonReport {
  int iterations = 0;
  std::vector<double> residuals;  // |r| before each iteration and at the end, N
  double assemble_s = 0, solve_s = 0;
};

/// Newton non-convergence: the message holds the step label, residual history and where the
/// state was saved.
class NewtonFailure : public InstabilityError {
 public:
  NewtonFailure(const std::string& what, NewtonReport report)
      : InstabilityError(what), report_(std::move(report)) {}
  const NewtonReport& report() const { return report_; }

 private:
  NewtonReport report_;
};

class NewtonSolver {
 public:
  explicit NewtonSolver(NewtonOptions options = {}) : opt_(std::move(options)) {}
  /// Solves in place; throws NewtonFailure. label names the step for the diagnosis.
  NewtonReport solve(const NewtonSystem& system, Eigen::VectorXd& x, const std::string& label);
  SparseDirectSolver& linear_solver() { return linear_; }
  NewtonOptions& options() { return opt_; }
  long long total_iterations() const { return total_iterations_; }

 private:
  NewtonOptions opt_;
  SparseDirectSolver linear_;
  long long total_iterations_ = 0;
};

}  // namespace beltlab::fem
