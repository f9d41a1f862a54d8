#pragma once
// The public API of the full model: load a scene, run it, read its results. calibration/, rom/
// and designer/ use only this header.
//
//   auto scene = beltlab::fullmodel::load_scene("data/scenes/repose.toml", {{"dem.dt", "1e-5"}});
//   beltlab::io::RunRecord r = beltlab::fullmodel::run_scene(*scene, {.threads = 2});
//   double angle = r.real("angle_of_repose_deg");
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fullmodel/io/result_schema.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/scenes/repose_fit.hpp"  // the heap fit of `beltlab fit-repose`
#include "fullmodel/scenes/scene.hpp"

namespace beltlab::fullmodel {

/// Names of all scene builders.
std::vector<std::string> scene_names();
const Scene& scene_builder(const std::string& name);  // throws InputError for unknown names
/// The full schema (shared and scene keys) of a scene.
const io::SceneSchema& scene_schema(const std::string& name);
/// The results a scene declares (name, unit, standard error).
const io::ResultSchema& scene_results(const std::string& name);

/// Where a run saves its state when it stops unstable (the scene key `key`), as an override.
struct FailureStateFile {
  std::string key;                   // dem.failure_state or solver.failure_state
  std::filesystem::path path;        // as the stem gives it (see below)
  io::Override as_override() const;  // key = "path", quoted and escaped as TOML
};
/// The state files of a run named `stem`: stem_dem_state.csv (dem.failure_state) and
/// stem_fem_state.csv (solver.failure_state), for those of the two keys the scene has. Callers
/// that run many scenes into one folder (calibration, the stability suite) give each run a stem
/// of its own, so that no failure's state overwrites another's. A relative stem stays relative
/// (resolved against the working folder when the state is saved): a run's record stores its
/// inputs, and two runs made alike in two folders must compare equal.
std::vector<FailureStateFile> failure_state_files(const std::string& scene,
                                                  const std::filesystem::path& stem);

/// Reads, overrides and validates a scene file.
std::shared_ptr<const io::SceneConfig> load_scene(const std::filesystem::path& file,
                                                  const std::vector<io::Override>& overrides = {});
/// The same from an in-memory table (callers that generate scenes: calibration, designer).
std::shared_ptr<const io::SceneConfig> make_scene(toml::table table,
                                                  const std::vector<io::Override>& overrides = {},
                                                  const std::string& source = "<memory>");

/// A stored run's inputs (io::read_hdf5 returns them as the file holds them) validated against
/// today's schema; InputError naming the file when they do not pass it.
std::shared_ptr<const io::SceneConfig> config_of(const io::RunRecord& record);

/// Runs a scene; throws InputError, InstabilityError.
io::RunRecord run_scene(std::shared_ptr<const io::SceneConfig> scene,
                        const RunOptions& options = {});

/// A run to continue: the scene and options stored in its restart file, with options.resume set
/// (docs/restart.md). Pass both to run_scene; threads may be changed (then not bitwise).
struct Resume {
  std::shared_ptr<const io::SceneConfig> scene;
  RunOptions options;
};
/// Throws InputError naming the file if it is not a readable restart file.
Resume load_restart(const std::filesystem::path& restart_file);

/// The key reference (Markdown) of every scene, as in docs/scene_reference.md.
std::string key_reference_markdown();

}  // namespace beltlab::fullmodel
