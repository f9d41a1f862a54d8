#pragma once
// The table of built-in scenes (builtin_scenes.hpp) and their schemas. A new scene adds its entry
// to the table in scene_registry.cpp. fullmodel's public API (fullmodel.hpp) forwards to these;
// scenes that read another run's results (slice) validate its inputs here.
#include <toml++/toml.h>

#include <memory>
#include <string>
#include <vector>

#include "fullmodel/io/result_schema.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_schema.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel::scenes {

/// The registered builders, in the table's order.
const std::vector<Scene>& registered_scenes();
std::vector<std::string> scene_names();
const Scene& scene_builder(const std::string& name);  // InputError for unknown names
/// The full schema (shared and scene keys) of a scene.
const io::SceneSchema& scene_schema(const std::string& name);
/// The results a scene declares (SceneDefinition::declare_results).
const io::ResultSchema& scene_results(const std::string& name);
/// Validates a scene table against its scene's schema (the table's `scene` key).
std::shared_ptr<const io::SceneConfig> make_config(toml::table table, const std::string& source);
/// A stored run's inputs validated against today's schema: InputError naming the source when they
/// do not pass it (a key renamed or removed since the run).
std::shared_ptr<const io::SceneConfig> config_of(const io::RunRecord& record);

}  // namespace beltlab::fullmodel::scenes
