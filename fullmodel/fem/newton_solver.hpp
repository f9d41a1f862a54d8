#pragma once
// Newton-Raphson for the belt's nonlinear equations r(x) = f_ext - f_int(x) = 0, safeguarded by a
// backtracking line search on |r| (Dennis & Schnabel, Numerical Methods for Unconstrained
// Optimization, sec. 6.3) and an optional pseudo-transient tangent shift K + mu s I with
// mu ~ |r|/|r0| (Kelley & Keyes, SIAM J. Numer. Anal. 35, 1998), which keeps the first
// iterations well posed while a belt still floats free of its rolls and vanishes at convergence.
//
// Optionally a modified Newton (chord) iteration (Dennis & Schnabel, sec. 6.5 and 8.3; Kelley,
// Iterative Methods for Linear and Nonlinear Equations, SIAM 1995, sec. 5.4): the iteration
// matrix is factorised at one iterate and reused over the following iterations and, for systems
// with the same non-empty NewtonSystem::reuse_key (e.g. the dynamic steps of one dt), over the
// following solves. Only the residual is evaluated while a factorisation is reused. Convergence
// is tested on the true residual, so the solution meets the same tolerance as full Newton; the
// iteration is linear instead of quadratic, and it refactorises at the current iterate when
// the residual falls by less than reuse_contraction in one iteration (or rises: the step is
// then rejected), or after reuse_max_solves solves on one factorisation.
#include <functional>
#include <string>
#include <vector>

#include "block_pattern.hpp"
#include "core/error.hpp"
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
  // Largest accepted increment |dx|_inf per iteration (a trust region on the displacements,
  // m); a longer Newton direction is scaled down to it before the line search. 0: no limit.
  double max_increment = 0.0;
  bool verbose = false;            // print each iteration to stderr (BELTLAB_NEWTON_VERBOSE)
  std::string failure_state_path;  // where a failed solve saves x and r (CSV); empty: none
  // Modified Newton (see the header comment); false: a factorisation per iteration.
  bool reuse_factorisation = false;
  double reuse_contraction = 0.25;  // refactorise when |r_k+1| / |r_k| exceeds it, (0, 1)
  int reuse_max_solves = 0;         // solves on one factorisation before a new one; 0: no limit
  // Modified Newton only: factorise the symmetric part (K + K^T)/2 of an unsymmetric tangent
  // (sliding roll friction), so that CHOLMOD can be used (SparseDirectSolver: UMFPACK if it is
  // not positive definite, counted as such). The residual stays the true one; the iteration
  // converges as long as the dropped antisymmetric part is small against K (it contracts by
  // about |K_s^-1 K_a| per iteration), which reuse_contraction checks.
  bool symmetric_iteration_matrix = false;
  /// False (with the reason) if a value is out of range.
  bool IsValid(std::string* why) const;
};

/// Evaluates the residual r = f_ext - f_int at x and, if K is not null, the tangent -dr/dx into
/// K (which has the system's pattern). Sets `symmetric` (false: UMFPACK) and `force_scale`
/// (a magnitude of the forces in play for the relative tolerance).
struct NewtonSystem {
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r, SparseMatrix* K, bool& symmetric,
                     double& force_scale)>
      evaluate;
  /// The tangent's sparsity as a zero matrix, not owned (it outlives the solve): the solver
  /// copies it only where it evaluates a tangent (a modified Newton step mostly does not, and a
  /// copy per dynamic step of the trough's belt cost as much as a residual).
  const SparseMatrix* pattern = nullptr;
  std::vector<char> fixed;  // 1: dof prescribed (its value stays as given in x)
  /// Modified Newton: solves of systems with the same non-empty key may reuse each other's
  /// factorisation (the same equations at a nearby state, e.g. dynamic steps of one dt and
  /// rho_inf); empty: a solve starts with a factorisation of its own.
  std::string reuse_key;
};

struct NewtonReport {
  int iterations = 0;
  std::vector<double> residuals;  // |r| before each iteration and at the end, N
  double assemble_s = 0, solve_s = 0;
  int factorisations = 0;        // of the iteration matrix
  int residual_evaluations = 0;  // all evaluations, with or without the tangent
  int tangent_evaluations = 0;
};

/// What the modified Newton's held factorisation was made from: the matrix given to the linear
/// solver (the tangent, or its symmetric part, with the fixed dofs and the shift applied), how it
/// was given (symmetric: CHOLMOD first), the equations it serves (NewtonSystem::reuse_key, size)
/// and the solves that used it. The sparse solvers' symbolic analyses depend on the pattern only
/// (CHOLMOD's ordering; UMFPACK uses the values for statistics only, umfpack_symbolic.h), so
/// factorising the same matrix again gives the same factor bit for bit: a restart file that
/// holds it lets a resumed run iterate as the unbroken run did (docs/restart.md).
struct HeldFactorisation {
  SparseMatrix matrix;
  bool symmetric = true;
  std::string key;
  Eigen::Index size = 0;
  int solves = 0;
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
  /// Modified Newton: the source of the factorisation held for the next solves; nullptr when
  /// none is held (full Newton, a failed solve, nothing factorised yet).
  const HeldFactorisation* held_factorisation() const;
  /// Factorises `held.matrix` again and holds it for the solves of `held.key`, as the solve
  /// that made it left it; false (nothing held) if the factorisation fails.
  bool restore_held_factorisation(HeldFactorisation held);

 private:
  NewtonReport solve_modified(const NewtonSystem& system, Eigen::VectorXd& x,
                              const std::string& label);
  /// The non-convergence message of both iterations (what, step label, why, residual history,
  /// tolerance); saves the state to failure_state_path if one is set and says where.
  /// Scales dx down to |dx|_inf = max_increment where it is longer.
  void limit_increment(Eigen::VectorXd& dx) const;
  std::string failure_diagnosis(const std::string& what, const std::string& label,
                                const std::string& why, const NewtonReport& report,
                                double force_scale, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& r) const;
  NewtonOptions opt_;
  SparseDirectSolver linear_;
  long long total_iterations_ = 0;
  /// Forgets the held factorisation (linear solver and source).
  void drop_held();
  // Modified Newton: what the held factorisation belongs to (held_.key empty: none held).
  HeldFactorisation held_;
};

}  // namespace beltlab::fem
