#pragma once
// The calibration loop (docs/calibration.md "Method"): a Latin-hypercube design over the
// parameter bounds -> one noise-aware surrogate per target (surrogate.hpp) -> Ceres bounded
// weighted least squares on the surrogates (weighted_fit.hpp) -> DEM verification of the
// optimum -> a design refined around it (local weights, smaller box) until every target is met
// within its uncertainty, a target proves out of reach, or the DEM run budget is spent. Every
// DEM run is stored (RunStore) as it finishes; a restarted calibration reuses stored runs.
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "calibration_config.hpp"
#include "calibration_summary.hpp"
#include "run_store.hpp"
#include "sampling/latin_hypercube.hpp"
#include "simulator.hpp"
#include "surrogate.hpp"
#include "weighted_fit.hpp"

namespace beltlab::calibration {

struct CalibrationOptions {
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
};

class Calibrator {
 public:
  /// The config must be valid (CalibrationConfig::IsValid); the store holds the runs of earlier
  /// attempts, which are reused where a planned run has the same key.
  Calibrator(const CalibrationConfig& config, Simulator& simulator, RunStore& store,
             CalibrationOptions options = {});
  /// Runs the calibration to its end.
  CalibrationSummary run();

 private:
  using Point = sampling::Point;  // normalised free parameters, each in [0, 1]
  /// A DEM run that entered the fits.
  struct Observation {
    int target = 0;
    Point x;
    double value = 0;
    int group = 0;  // the design point it belongs to (its replicates share it)
  };
  /// A point verified by DEM: the mean per target and its chi-square against the targets.
  struct Verified {
    Point x;
    std::vector<double> mean;
    double chi2 = 0;
    bool met = false;
  };

  std::vector<double> physical(const Point& x) const;
  double span(int k) const;  // upper - lower bound of free parameter k
  /// Runs every replicate of every target at each point, as many points as the budget allows,
  /// as one batch (the simulator may spread it over MPI ranks); returns the mean per target of
  /// each point run.
  std::vector<std::vector<double>> run_points(const std::vector<Point>& points,
                                              const std::string& phase, int round);
  /// Fits every target's surrogate to the observations, weighted by the distance to centre
  /// (Gaussian of the radius; an infinite radius weighs every run 1).
  void fit_surrogates(const Point& centre, double radius);
  /// sigma_t at x: measurement uncertainty and surrogate error, combined.
  void set_sigma(const Point& x);
  WeightedProblem weighted_problem() const;
  /// The surrogates' weighted optimum from start, mid-box and the best observed points.
  WeightedSolution optimise(const Point& start);
  /// One round: fit, optimise, verify, refine. False when the calibration stops.
  bool run_round(int round);
  /// The reasons the targets are out of reach at the surrogate optimum (empty: none).
  std::string unreachable(const WeightedSolution& optimum) const;
  /// The trade-off curve where the targets do not pin every parameter (sets the surrogates
  /// global); its points within the combined uncertainty give the parameters' ranges.
  std::optional<TradeOff> trade_off(const Point& reported, const WeightedSolution& analysis,
                                    const std::vector<bool>& identifiable,
                                    std::vector<std::pair<double, double>>& ranges);
  void summarise(CalibrationSummary& summary);
  void log(const std::string& line) const;

  const CalibrationConfig& cfg_;
  Simulator& sim_;
  RunStore& store_;
  CalibrationOptions options_;
  std::vector<int> free_;  // indices of the free parameters
  int n_free_ = 0, n_targets_ = 0, replicates_ = 1;
  std::mt19937_64 rng_;
  Point mid_;  // the centre of the normalised box

  std::vector<Observation> observations_;
  int runs_used_ = 0, runs_reused_ = 0, runs_new_ = 0, runs_failed_ = 0, groups_ = 0;
  double dem_wall_time_s_ = 0;
  std::vector<Surrogate> surrogates_;
  std::vector<double> noise_sd_;  // per target: the run-to-run noise of its surrogate fit
  std::vector<double> sigma_;     // per target: the weights of the fit (set_sigma)
  Point centre_;
  double locality_radius_ = INFINITY;  // of the surrogate fit (normalised units)
  WeightedSolution optimum_;           // of the last round
  std::optional<Verified> best_, last_;
  CalibrationTermination termination_ = CalibrationTermination::kBudgetSpent;
  std::string message_;
  std::vector<CalibrationRound> rounds_;
};

/// Runs the calibration (a Calibrator).
CalibrationSummary calibrate(const CalibrationConfig& config, Simulator& simulator, RunStore& store,
                             const CalibrationOptions& options = {});

}  // namespace beltlab::calibration
