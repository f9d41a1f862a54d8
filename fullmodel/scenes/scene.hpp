#pragma once
// A scene builder: declares its keys, builds only what it needs (particles, belt, rolls) and runs.
#include <memory>
#include <random>
#include <string>

#include "fullmodel/core/progress.hpp"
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
};

class RunContext {
 public:
  explicit RunContext(const RunOptions& options);
  const RunOptions& options() const { return options_; }
  ProgressReporter& progress() { return progress_; }
  std::mt19937_64& rng() { return rng_; }
  io::VtkSeriesWriter* vtk() { return vtk_.get(); }

 private:
  RunOptions options_;
  ProgressReporter progress_;
  std::mt19937_64 rng_;
  std::unique_ptr<io::VtkSeriesWriter> vtk_;
};

class Scene {
 public:
  virtual ~Scene() = default;
  virtual std::string name() const = 0;
  virtual std::string summary() const = 0;
  /// Adds the scene's keys (and the shared DEM/FEM keys it uses) to the schema.
  virtual void declare_keys(io::SceneSchema& schema) const = 0;
  /// Runs the scene. The record's scene, config and stats.seed/threads are filled by the caller.
  virtual void run(const io::SceneConfig& config, RunContext& context,
                   io::RunRecord& record) const = 0;
};

}  // namespace beltlab::fullmodel
