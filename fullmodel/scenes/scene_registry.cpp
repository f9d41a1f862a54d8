#include "scene_registry.hpp"

#include "impact_scene.hpp"
#include "packing_scene.hpp"
#include "repose_scene.hpp"
#include "wall_friction_scene.hpp"

namespace beltlab::fullmodel::scenes {

std::vector<std::unique_ptr<Scene>> builtin_scenes() {
  std::vector<std::unique_ptr<Scene>> s;
  s.push_back(std::make_unique<ImpactScene>());
  s.push_back(std::make_unique<PackingScene>());
  s.push_back(std::make_unique<ReposeScene>());
  s.push_back(std::make_unique<WallFrictionScene>());
  return s;
}

}  // namespace beltlab::fullmodel::scenes
