#pragma once
// What a calibration found (Ceres's Solver::Summary style): how it ended, the parameter
// estimates with their uncertainty or trade-off range, the targets as the DEM met them, the
// rounds of surrogate optimisation and DEM verification, the surrogates and every DEM run used.
// calibration_report.hpp writes it as the JSON report.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

namespace beltlab::calibration {

enum class CalibrationTermination {
  kConverged,     // every target met within its uncertainty by a DEM verification
  kBudgetSpent,   // the DEM run budget (or the rounds) ran out first; the best verified point
  kNotReachable,  // a target lies outside what the parameter bounds can give
};
/// "converged", "budget_spent", "not_reachable" (the report's status).
const char* termination_name(CalibrationTermination termination);

struct ParameterEstimate {
  std::string name;
  double value = 0;
  double lower = 0, upper = 0;  // bounds
  bool fixed = false;
  bool identifiable = false;  // free, and pinned by the targets (standard error < bounds / 4)
  bool at_bound = false;      // free, within 1e-6 (normalised) of a bound
  std::optional<double> std_error;
  std::optional<std::pair<double, double>> trade_off_range;
  std::string note;    // why it is not identifiable
  std::string caveat;  // why the standard error is not a confidence interval
};

/// The covariance of the free parameters (physical units) of the weighted fit on the
/// surrogates at the reported point.
struct CovarianceSummary {
  std::vector<std::string> parameters;  // the free ones
  Eigen::MatrixXd matrix;
  bool full_rank = false;
  int rank = 0;
  Eigen::VectorXd jacobian_singular_values;
  Eigen::MatrixXd null_space;  // columns, normalised parameter space
  std::string message;
};

/// The DEM verification of the reported point for one target.
struct Verification {
  double dem_mean = 0, dem_std_error = 0, deviation = 0, tolerance = 0;
  bool met = false;
};

struct TargetOutcome {
  std::string name, result, scene;
  double value = 0, uncertainty = 0;  // measured
  std::optional<Verification> verified;
  std::optional<std::pair<double, double>> dem_range;  // of every DEM run of the target
  std::string note;                                    // the target lies outside every DEM run
  int replicates = 1;
  double surrogate = 0, surrogate_std_error = 0, dem_noise_sd = 0;  // at the reported point
};

/// One round: the surrogate optimum and its DEM verification.
struct CalibrationRound {
  int round = 0;
  double surrogate_locality_radius = -1;    // normalised units; -1: global (every run weighed 1)
  std::vector<std::string> surrogate_fits;  // per target: its fit's message
  std::vector<double> surrogate_optimum;    // physical, every parameter
  double surrogate_cost = 0;
  std::string outcome;  // what stopped the round short of a verification; empty: verified
  std::vector<double> verified_dem_mean;  // per target (empty: not verified)
  bool met = false;
};

struct TradeOffPoint {
  std::vector<double> parameters;                      // physical, every parameter
  std::vector<double> surrogate, surrogate_std_error;  // per target
  bool within_uncertainty = false;
};

/// Where the targets do not pin every parameter: the curve along the swept parameter on which
/// the surrogates meet the targets equally well.
struct TradeOff {
  std::string parameter;  // the swept one
  std::vector<TradeOffPoint> points;
};

struct SurrogateSummary {
  std::string basis;
  std::vector<double> coefficients;
  std::vector<bool> active;  // per free parameter
  double noise_sd = 0;
  std::string fit;
};

struct ObservedRun {
  int target = 0;
  std::vector<double> parameters;  // physical, every parameter
  double value = 0;
};

struct CalibrationSummary {
  CalibrationTermination termination = CalibrationTermination::kBudgetSpent;
  std::string message;
  std::vector<ParameterEstimate> parameters;  // every parameter, in config order
  CovarianceSummary covariance;
  std::vector<TargetOutcome> targets;
  std::optional<TradeOff> trade_off;
  std::vector<CalibrationRound> rounds;
  std::vector<SurrogateSummary> surrogates;  // per target, over the free parameters
  std::vector<ObservedRun> runs;             // every DEM run that entered the fits
  int dem_runs = 0, dem_runs_new = 0, dem_runs_reused = 0, dem_runs_failed = 0, budget = 0;
  double wall_time_s = 0, dem_wall_time_s = 0;

  bool converged() const { return termination == CalibrationTermination::kConverged; }
};

}  // namespace beltlab::calibration
