#include "scene_registry.hpp"

#include <map>

#include "core/error.hpp"
#include "core/known_names.hpp"

#include "builtin_scenes.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

// The table of scenes, in the order `beltlab scenes` and `beltlab keys` list them.
std::vector<Scene> builtin_scenes() {
  return {// DEM scenes
          Scene(impact_scene()), Scene(packing_scene()), Scene(repose_scene()),
          Scene(wall_friction_scene()), Scene(shear_cell_scene()),
          // Belt (FEM) scenes
          Scene(belt_span_scene()), Scene(trough_empty_scene()), Scene(pipe_empty_scene()),
          // Coupled scenes
          Scene(trough_scene()), Scene(pipe_scene()),
          // Coupled-study DEM scenes: DEM over a belt shape stored by a coupled run (no FEM)
          Scene(slice_scene())};
}

struct Registry {
  std::vector<Scene> scenes;
  std::map<std::string, std::unique_ptr<io::SceneSchema>> schemas;
  std::map<std::string, std::unique_ptr<io::ResultSchema>> results;
};

const Registry& registry() {
  static const Registry r = [] {
    Registry reg;
    reg.scenes = builtin_scenes();
    std::vector<std::string> names;
    for (const auto& s : reg.scenes) names.push_back(s.name());
    for (const auto& s : reg.scenes) {
      auto schema = std::make_unique<io::SceneSchema>();
      schema->add(io::string_key("scene", std::nullopt, names, "scene builder"));
      schema->add(io::string_key("title", std::string(""), {}, "free text describing the run"));
      s.declare_keys(*schema);
      reg.schemas[s.name()] = std::move(schema);
      auto results = std::make_unique<io::ResultSchema>();
      s.declare_results(*results);
      reg.results[s.name()] = std::move(results);
    }
    return reg;
  }();
  return r;
}

}  // namespace

const std::vector<Scene>& registered_scenes() {
  return registry().scenes;
}

std::vector<std::string> scene_names() {
  std::vector<std::string> out;
  for (const auto& s : registry().scenes) out.push_back(s.name());
  return out;
}

const Scene& scene_builder(const std::string& name) {
  for (const auto& s : registry().scenes)
    if (s.name() == name) return s;
  throw InputError("unknown scene '" + name + "'; known scenes: " + known_names(scene_names()));
}

const io::SceneSchema& scene_schema(const std::string& name) {
  scene_builder(name);
  return *registry().schemas.at(name);
}

const io::ResultSchema& scene_results(const std::string& name) {
  scene_builder(name);
  return *registry().results.at(name);
}

std::shared_ptr<const io::SceneConfig> make_config(toml::table table, const std::string& source) {
  const std::string name = io::scene_name_of(table, source);
  return std::make_shared<const io::SceneConfig>(std::move(table), scene_schema(name), source);
}

std::shared_ptr<const io::SceneConfig> config_of(const io::RunRecord& record) {
  if (record.config) return record.config;
  if (record.inputs.empty())
    throw InputError("'" + record.inputs.source + "' holds no inputs/scene_toml (its scene)");
  try {
    return make_config(record.inputs.table, record.inputs.source);
  } catch (const InputError& e) {
    throw InputError("the inputs stored in '" + record.inputs.source +
                     "' do not pass this beltlab's schema (a key renamed or removed since the "
                     "run?): " +
                     e.what());
  }
}

}  // namespace beltlab::fullmodel::scenes
