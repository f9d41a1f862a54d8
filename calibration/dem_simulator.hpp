#pragma once
// The calibration's DEM model: each target's scene template (the material file's grains and the
// target's `set` entries applied once) as an evaluation::KeyEvaluator whose parameters are the
// calibration's parameters bound to the template's [[pairs]] keys (exact doubles); its runs one
// at a time or as a batch over MPI ranks, each run's record written to a folder.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "calibration_config.hpp"
#include "evaluation/evaluator.hpp"
#include "simulator.hpp"

namespace beltlab::calibration {

class DemSimulator : public Simulator {
 public:
  /// runs_dir: where each run's full HDF5 record goes, and the state a failed run saves (empty:
  /// not written; the state then goes where the scene's keys say). InputError if a
  /// parameter binds no [[pairs]] entry of any target scene, or a target's scene is invalid
  /// (with the parameters at their lower bounds) or declares no result of the target's name.
  DemSimulator(const CalibrationConfig& config, std::filesystem::path runs_dir, int threads,
               bool quiet);
  std::string key(int target, const std::vector<double>& parameters,
                  unsigned long long seed) const override;
  RunResult run(int target, const std::vector<double>& parameters,
                unsigned long long seed) override;
  /// An evaluation::evaluate_batch of the runs: under mpirun spread over the ranks; every record
  /// file is written here (rank 0).
  void run_all(const std::vector<RunRequest>& runs, const RunDone& done) override;
  /// True when one of the parameter's pairs is in the target's scene.
  bool affects(int target, int parameter) const override;
  /// The scene table of a target at the config's parameter values.
  toml::table scene_table(int target, const std::vector<double>& parameters) const;
  /// That scene as resolved TOML text without the provenance of its materials and pairs (their
  /// `source`): what key() hashes.
  std::string scene_text(int target, const std::vector<double>& parameters) const;

 private:
  /// A target's evaluator and which config parameters it takes (those whose pairs its scene
  /// has), in config order.
  struct TargetModel {
    std::unique_ptr<evaluation::KeyEvaluator> evaluator;
    std::vector<int> parameters;
  };
  std::vector<double> evaluator_values(int target, const std::vector<double>& parameters) const;
  /// runs_dir/run_<key>: the stem of a run's record (.h5) and of the state files a failed run
  /// saves (_dem_state.csv, _fem_state.csv); empty without a runs_dir.
  std::filesystem::path run_stem(int target, const std::vector<double>& parameters,
                                 unsigned long long seed) const;
  /// The run's result from its evaluation; its record is written to stem.h5 (stem: run_stem,
  /// computed once per run; empty without a runs_dir).
  RunResult accept(int target, const evaluation::Evaluation& evaluation,
                   const std::filesystem::path& stem) const;

  const CalibrationConfig& cfg_;
  std::vector<TargetModel> targets_;
  std::filesystem::path runs_dir_;
};

}  // namespace beltlab::calibration
