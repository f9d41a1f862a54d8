#pragma once
// The Ceres layer: bounded, weighted least squares of response models against targets,
//   min_x sum_t ((s_t(x) - y_t) / sigma_t)^2,  lower <= x <= upper,
// with the covariance of the weighted problem, C = (J'J)^-1 (or its pseudo-inverse where J is
// rank deficient, with the unconstrained directions reported).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "surrogate.hpp"

namespace beltlab::calibration {

struct WeightedProblem {
  std::vector<const Surrogate*> models;  // one per target, all over the same dim parameters
  std::vector<double> target, sigma;     // per target
  std::vector<double> lower, upper;      // per parameter
  /// Parameters held at their start value (trade-off sweeps); empty: none.
  std::vector<bool> held;
};

struct WeightedSolution {
  std::vector<double> x;
  std::vector<double> residuals;  // (s_t(x) - y_t) / sigma_t
  double cost = 0;                // 0.5 sum r^2 (Ceres' convention)
  bool converged = false;
  std::string solver_message;
  // Covariance of the free parameters from Ceres (full dim x dim; zero rows for held ones).
  Eigen::MatrixXd covariance;
  bool full_rank = false;
  int rank = 0;
  Eigen::VectorXd singular_values;  // of J (residuals x free parameters), descending
  Eigen::MatrixXd null_space;       // columns: directions J does not see (parameter space)
  std::vector<bool> at_bound;       // per parameter, within 1e-6 of a bound
  std::string covariance_message;
};

/// Relative singular value below which a direction counts as unconstrained.
inline constexpr double kRankTolerance = 1e-6;

/// Residuals, Jacobian rank, null space and Ceres covariance of the problem at x (no solve).
WeightedSolution analyse_weighted(const WeightedProblem& problem, const std::vector<double>& x);

/// Solves from each start and keeps the lowest cost; then analyse_weighted at the optimum.
WeightedSolution solve_weighted(const WeightedProblem& problem,
                                const std::vector<std::vector<double>>& starts);

}  // namespace beltlab::calibration
