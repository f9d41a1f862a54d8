#pragma once
// A scene builder: declares its keys, builds only what it needs (particles, belt, rolls) and runs.
// The run options and context every scene runs with, and the definition a scene is registered by.
#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include "checkpointer.hpp"
#include "core/progress.hpp"
#include "fullmodel/io/restart_file.hpp"
#include "fullmodel/io/result_schema.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/vtk_writer.hpp"

namespace beltlab::fullmodel {

/// How to run (not what): threads, seed, output options. Scene physics lives in the scene file.
struct RunOptions {
  int threads = 0;              // 0: OpenMP default (OMP_NUM_THREADS or all cores)
  unsigned long long seed = 1;  // random seed for insertion and any stochastic step
  bool quiet = true;            // no progress line
  std::string vtk_dir;          // empty: no VTK output
  long long vtk_every = 0;      // steps between VTK frames; 0: the scene's output.vtk_every
  bool overwrite = false;       // replace existing VTK output
  // Restart files (docs/restart.md): every checkpoint_every solver steps (0: none), replaced
  // atomically; only scenes whose SceneDefinition::resumable is true accept them.
  long long checkpoint_every = 0;
  std::string checkpoint_file;
  std::map<std::string, std::string> checkpoint_notes;  // the caller's, kept in the file
  std::shared_ptr<const io::RestartFile> resume;        // continue this run (load_restart)
};

class RunContext {
 public:
  explicit RunContext(const RunOptions& options);
  const RunOptions& options() const { return options_; }
  ProgressReporter& progress() { return progress_; }
  std::mt19937_64& rng() { return rng_; }
  io::VtkSeriesWriter* vtk() { return vtk_.get(); }
  Checkpointer& checkpoints() { return checkpoints_; }

 private:
  RunOptions options_;
  ProgressReporter progress_;
  std::mt19937_64 rng_;
  Checkpointer checkpoints_;
  std::unique_ptr<io::VtkSeriesWriter> vtk_;
};

/// wall_time_s: the wall time since `start` plus that of a resumed run's earlier parts
/// (Checkpointer::earlier_wall_time_s, docs/restart.md), s; returns it.
double record_wall_time(io::RunRecord& record, std::chrono::steady_clock::time_point start,
                        double earlier_wall_time_s);

/// What a scene is, as one entry of the scene table (builtin_scenes.hpp): its name, a summary and
/// the three functions that declare its keys and results and run it. The scene files define their
/// entry and its functions (no class per scene).
struct SceneDefinition {
  std::string name;     // the scene file's `scene` value
  std::string summary;  // one paragraph: what it builds and what it reports
  /// True for scenes that write restart files and resume from them: their run is a phase
  /// sequence (DemDriver::run_phases) and binds its step-to-step variables (docs/restart.md).
  bool resumable = false;
  /// Adds the scene's keys (and the shared DEM/FEM keys it uses) to the schema.
  void (*declare_keys)(io::SceneSchema& schema) = nullptr;
  /// Declares the scalar results the scene reports (name, unit, meaning, standard error): what
  /// callers may ask for by name (evaluation/). run_scene checks after every run that each
  /// declared result is there with its unit; a scene may report more (diagnostics).
  void (*declare_results)(io::ResultSchema& results) = nullptr;
  /// Runs the scene. The record's scene, config and stats.seed/threads are filled by the caller.
  void (*run)(const io::SceneConfig& config, RunContext& context, io::RunRecord& record) = nullptr;
};

/// A registered scene builder: the interface callers use (scene_builder), one SceneDefinition.
class Scene final {
 public:
  explicit Scene(SceneDefinition definition) : definition_(std::move(definition)) {}
  const std::string& name() const { return definition_.name; }
  const std::string& summary() const { return definition_.summary; }
  bool resumable() const { return definition_.resumable; }
  void declare_keys(io::SceneSchema& schema) const { definition_.declare_keys(schema); }
  void declare_results(io::ResultSchema& results) const { definition_.declare_results(results); }
  void run(const io::SceneConfig& config, RunContext& context, io::RunRecord& record) const {
    definition_.run(config, context, record);
  }

 private:
  SceneDefinition definition_;
};

}  // namespace beltlab::fullmodel
