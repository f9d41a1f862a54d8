#include "fullmodel.hpp"

#include <omp.h>

#include <chrono>
#include <map>
#include <mutex>
#include <sstream>

#include "core/error.hpp"
#include "core/thread_scope.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/output_guard.hpp"
#include "fullmodel/scenes/scene_registry.hpp"

namespace beltlab::fullmodel {

namespace {

// Restart files are refused up front, naming the scene, where they cannot work: no silent
// fallback to a run that would not resume.
void check_checkpoint_options(const Scene& builder, const RunOptions& o) {
  if ((o.checkpoint_every > 0 || o.resume) && !builder.resumable())
    throw InputError("scene '" + builder.name() +
                     "' cannot write restart files or resume (--checkpoint-every, --resume): its "
                     "run is not a phase sequence (docs/restart.md lists the scenes that can)");
  if (o.checkpoint_every < 0) throw InputError("--checkpoint-every must be >= 1");
  if (o.checkpoint_every == 0 && !o.checkpoint_file.empty())
    throw InputError("--checkpoint needs --checkpoint-every N (solver steps between files)");
  if (o.checkpoint_every > 0 && o.checkpoint_file.empty())
    throw InputError("--checkpoint-every needs --checkpoint FILE (the restart file)");
  if (o.checkpoint_every > 0 && !o.vtk_dir.empty())
    throw InputError(
        "--vtk cannot be combined with --checkpoint-every: the .pvd frame lists are not in the "
        "restart file, so a resumed run would lose the earlier frames");
  if (o.resume && o.resume->scene_name != builder.name())
    throw InputError("restart file of scene '" + o.resume->scene_name + "' given for scene '" +
                     builder.name() + "'");
}

}  // namespace

Resume load_restart(const std::filesystem::path& restart_file) {
  auto r = std::make_shared<const io::RestartFile>(io::read_restart_file(restart_file));
  toml::table table;
  try {
    table = toml::parse(r->scene_toml);
  } catch (const toml::parse_error& e) {
    throw InputError("restart file '" + restart_file.string() +
                     "': its scene does not parse: " + std::string(e.description()));
  }
  Resume out;
  out.scene = make_scene(std::move(table), {}, r->scene_source);
  out.options.seed = r->seed;
  out.options.threads = r->threads;
  out.options.checkpoint_every = r->checkpoint_every;
  out.options.checkpoint_file = r->checkpoint_file;
  out.options.checkpoint_notes = r->notes;
  out.options.resume = std::move(r);
  return out;
}

std::vector<std::string> scene_names() {
  return scenes::scene_names();
}

const Scene& scene_builder(const std::string& name) {
  return scenes::scene_builder(name);
}

const io::SceneSchema& scene_schema(const std::string& name) {
  return scenes::scene_schema(name);
}

const io::ResultSchema& scene_results(const std::string& name) {
  return scenes::scene_results(name);
}

io::Override FailureStateFile::as_override() const {
  std::ostringstream literal;  // a TOML string, quoted and escaped by toml++
  literal << toml::value<std::string>(path.string());
  return {key, literal.str()};
}

std::vector<FailureStateFile> failure_state_files(const std::string& scene,
                                                  const std::filesystem::path& stem) {
  const auto& schema = scene_schema(scene);
  const std::pair<const char*, const char*> states[] = {{"dem.failure_state", "_dem_state.csv"},
                                                        {"solver.failure_state", "_fem_state.csv"}};
  std::vector<FailureStateFile> out;
  for (const auto& [key, suffix] : states)
    if (schema.find(key)) out.push_back({key, stem.string() + suffix});
  return out;
}

std::shared_ptr<const io::SceneConfig> make_scene(toml::table table,
                                                  const std::vector<io::Override>& overrides,
                                                  const std::string& source) {
  // A table built in code or read without read_scene_file: its material files against the
  // folder of its source.
  io::expand_material_files(table, std::filesystem::path(source).parent_path(), source);
  io::apply_overrides(table, overrides);
  return scenes::make_config(std::move(table), source);
}

std::shared_ptr<const io::SceneConfig> config_of(const io::RunRecord& record) {
  return scenes::config_of(record);
}

std::shared_ptr<const io::SceneConfig> load_scene(const std::filesystem::path& file,
                                                  const std::vector<io::Override>& overrides) {
  return make_scene(io::read_scene_file(file), overrides, file.string());
}

io::RunRecord run_scene(std::shared_ptr<const io::SceneConfig> scene, const RunOptions& options) {
  if (options.threads < 0) throw InputError("--threads must be >= 1");
  const ThreadScope threads(options.threads);  // the caller's thread count is restored
  const std::string name = scene->root().string("scene");
  const Scene& builder = scene_builder(name);
  check_checkpoint_options(builder, options);
  io::RunRecord record;
  record.scene = name;
  record.config = scene;
  record.inputs = io::RunInputs::of(*scene);
  record.stats.seed = options.seed;
  record.stats.threads = omp_get_max_threads();
  RunContext context(options);
  context.progress().begin(name);
  const auto t0 = std::chrono::steady_clock::now();
  builder.run(*scene, context, record);
  context.progress().finish();
  record.stats.wall_time_s =
      context.checkpoints().earlier_wall_time_s() +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (record.stats.wall_time_s > 0 && record.stats.particles > 0)
    record.stats.particle_steps_per_s =
        static_cast<double>(record.stats.particles) * record.stats.steps / record.stats.wall_time_s;
  io::check_outputs_finite(record);  // never NaN or Inf in any output
  io::check_declared_results(scenes::scene_results(name), record);
  return record;
}

std::string key_reference_markdown() {
  std::string s =
      "# Scene file reference\n\nGenerated by `beltlab keys`; every key a scene file may hold, "
      "with its SI unit, default and allowed range. Keys are dotted paths into the TOML file "
      "(`dem.dt` is `dt` in table `[dem]`); `*` stands for any table name, `[]` for an array of "
      "tables (`[[impact.particles]]`). Any key can be overridden on the command line with "
      "`--set key=value`; an element of an array of tables is named by its index from 0, "
      "`--set impact.particles.0.radius=0.01` or `--set impact.particles[0].radius=0.01`.\n\n";
  for (const auto& sc : scenes::registered_scenes()) {
    s += "## Scene `" + sc.name() + "`\n\n" + sc.summary() + "\n\n";
    s += scenes::scene_schema(sc.name()).to_markdown("Keys of `" + sc.name() + "`") + "\n";
  }
  return s;
}

}  // namespace beltlab::fullmodel
