#pragma once
// What the calibration loop runs: one target (a lab test) at one parameter set, by a DEM model
// (dem_simulator.hpp) or, in tests, an analytic function.
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace beltlab::calibration {

struct RunResult {
  double value = 0;
  double std_error = 0;  // the run's own error estimate if the scene gives one (else 0)
  double wall_time_s = 0;
  std::vector<std::string> warnings;
};

/// One run of a target at a parameter set.
struct RunRequest {
  int target = 0;
  std::vector<double> parameters;  // physical, every parameter of the config
  unsigned long long seed = 0;
};
/// Called as each run of Simulator::run_all finishes: its result, or the exception it raised.
using RunDone =
    std::function<void(size_t index, const RunResult& result, std::exception_ptr error)>;

class Simulator {
 public:
  virtual ~Simulator() = default;
  /// An identity of the run: equal keys mean the same run (reused from the store).
  virtual std::string key(int target, const std::vector<double>& parameters,
                          unsigned long long seed) const = 0;
  virtual RunResult run(int target, const std::vector<double>& parameters,
                        unsigned long long seed) = 0;
  /// Runs a batch, calling done as each run finishes (in any order). The default runs them one
  /// after the other with run(); DemSimulator spreads them over MPI ranks (batch/).
  virtual void run_all(const std::vector<RunRequest>& runs, const RunDone& done);
  /// Whether a parameter can affect a target at all (false: its surrogate ignores it).
  virtual bool affects(int target, int parameter) const { return true; }
};

}  // namespace beltlab::calibration
