#include "scene_registry.hpp"

#include "packing_scene.hpp"

namespace beltlab::fullmodel::scenes {

std::vector<std::unique_ptr<Scene>> builtin_scenes() {
  std::vector<std::unique_ptr<Scene>> s;
  s.push_back(std::make_unique<PackingScene>());
  return s;
}

}  // namespace beltlab::fullmodel::scenes
