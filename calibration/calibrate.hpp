#pragma once
// `beltlab calibrate`: DEM micro-parameters (mu_s, mu_r, mu_w, ...) from measured bulk tests
// (angle of repose, wall friction angle, ...). Method (docs/calibration.md):
//   Latin-hypercube design over the parameter bounds -> one noise-aware surrogate per target
//   (surrogate.hpp) -> Ceres bounded weighted least squares on the surrogates (weighted_fit.hpp)
//   -> DEM verification of the optimum -> a design refined around it (local weights, smaller
//   box) until every target is met within its uncertainty or the DEM run budget is spent.
// Every DEM run is stored (RunStore) as it finishes; a restarted calibration reuses stored runs.
#include <toml++/toml.h>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batch/job.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "run_store.hpp"

namespace beltlab::calibration {

struct PairBinding {
  std::string a, b;  // the two materials of a [[pairs]] entry (either order)
  std::string key;   // friction | rolling_friction
};

struct ParameterSpec {
  std::string name;
  double lower = 0, upper = 0;
  std::optional<double> fixed;
  std::vector<PairBinding> applies_to;
  std::string doc;
};

struct TargetSpec {
  std::string name;
  std::filesystem::path scene;  // scene template (resolved path)
  std::string result;           // result key of the scene, e.g. angle_of_repose_deg
  double value = 0;             // measured
  double uncertainty = 0;       // measured, 1 sigma, > 0
  std::vector<io::Override> overrides;
};

struct MaterialSpec {
  bool given = false;
  std::filesystem::path file;
  std::string name;  // the particle material's name in the scene templates
  double density = 0, youngs_modulus = 0, poisson_ratio = 0.3, restitution = 0.5;
  std::vector<double> diameters, mass_fractions;
  toml::table measured;  // echo of [measured]
};

struct CalibrationConfig {
  std::filesystem::path source;
  std::string title;
  MaterialSpec material;
  std::vector<ParameterSpec> parameters;
  std::vector<TargetSpec> targets;
  int replicates = 1;
  int budget = 40;
  int initial_points = 0;  // 0: automatic (terms of a full quadratic + 2)
  int refine_points = 0;   // 0: automatic (number of free parameters + 1)
  int max_rounds = 20;
  unsigned long long seed = 1;
  int threads = 1;
  toml::table raw;  // the file as read (echoed under inputs)

  std::vector<int> free_parameters() const;
  int runs_per_point() const { return replicates * static_cast<int>(targets.size()); }
  int automatic_initial_points() const;
};

/// Reads and validates a calibration config. Paths inside are relative to the file.
CalibrationConfig read_calibration_config(const std::filesystem::path& file);
CalibrationConfig parse_calibration_config(const toml::table& table,
                                           const std::filesystem::path& source);

struct RunResult {
  double value = 0;
  double std_error = 0;  // the run's own error estimate if the scene gives one (else 0)
  double wall_time_s = 0;
  std::vector<std::string> warnings;
};

/// One run of a target at a parameter set.
struct RunRequest {
  int target = 0;
  std::vector<double> params;
  unsigned long long seed = 0;
};
/// Called as each run of Simulator::run_all finishes: its result, or the exception it raised.
using RunDone =
    std::function<void(size_t index, const RunResult& result, std::exception_ptr error)>;

/// Runs one target at one parameter set. The DEM one builds scenes through fullmodel's public
/// API; tests plug in analytic ones.
class Simulator {
 public:
  virtual ~Simulator() = default;
  /// An identity of the run: equal keys mean the same run (reused from the store).
  virtual std::string key(int target, const std::vector<double>& params,
                          unsigned long long seed) const = 0;
  virtual RunResult run(int target, const std::vector<double>& params, unsigned long long seed) = 0;
  /// Runs a batch, calling done as each run finishes (in any order). The default runs them one
  /// after the other with run(); DemSimulator spreads them over MPI ranks (batch/).
  virtual void run_all(const std::vector<RunRequest>& runs, const RunDone& done);
  /// Whether a parameter can affect a target at all (false: its surrogate ignores it).
  virtual bool affects(int target, int parameter) const { return true; }
};

class DemSimulator : public Simulator {
 public:
  /// runs_dir: where each run's full HDF5 record goes (empty: not written).
  DemSimulator(const CalibrationConfig& config, std::filesystem::path runs_dir, int threads,
               bool quiet);
  std::string key(int target, const std::vector<double>& params,
                  unsigned long long seed) const override;
  RunResult run(int target, const std::vector<double>& params, unsigned long long seed) override;
  /// A batch::run_batch of the runs: under mpirun spread over the ranks; every record file is
  /// written here (rank 0).
  void run_all(const std::vector<RunRequest>& runs, const RunDone& done) override;
  /// True when one of the parameter's pairs is in the target's scene.
  bool affects(int target, int parameter) const override;
  /// The scene of a target at params, as TOML text (what key() hashes).
  std::string scene_text(int target, const std::vector<double>& params) const;
  toml::table scene_table(int target, const std::vector<double>& params) const;

 private:
  batch::Job job(int target, const std::vector<double>& params, unsigned long long seed) const;
  /// The run's result from its record, which is written to runs_dir.
  RunResult accept(int target, const std::vector<double>& params, unsigned long long seed,
                   const io::RunRecord& record) const;
  const CalibrationConfig& cfg_;
  std::vector<toml::table> templates_;
  std::filesystem::path runs_dir_;
  int threads_;
  bool quiet_;
};

struct CalibrationOptions {
  bool quiet = true;
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
};

/// Runs the calibration; returns the report (the JSON's content).
toml::table calibrate(const CalibrationConfig& config, Simulator& simulator, RunStore& store,
                      const CalibrationOptions& options = {});

/// The `beltlab calibrate` command: config file -> JSON report (+ runs HDF5). Returns the exit
/// status: 0 targets met, 5 not met (budget spent or not reachable; the report says which).
struct CalibrateCommand {
  std::filesystem::path config, json, runs;  // runs empty: <json stem>_runs.h5
  int threads = 0;                           // 0: the config's
  std::optional<unsigned long long> seed;
  std::optional<int> budget;
  bool overwrite = false, fresh = false, quiet = false;
  std::string command_line;
};
int run_calibrate_command(const CalibrateCommand& command);

}  // namespace beltlab::calibration
