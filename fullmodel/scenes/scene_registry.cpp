#include "scene_registry.hpp"

#include "belt_span_scene.hpp"
#include "impact_scene.hpp"
#include "packing_scene.hpp"
#include "pipe_empty_scene.hpp"
#include "pipe_scene.hpp"
#include "repose_scene.hpp"
#include "shear_cell_scene.hpp"
#include "slice_scene.hpp"
#include "trough_empty_scene.hpp"
#include "trough_scene.hpp"
#include "wall_friction_scene.hpp"

namespace beltlab::fullmodel::scenes {

std::vector<std::unique_ptr<Scene>> builtin_scenes() {
  std::vector<std::unique_ptr<Scene>> s;
  // DEM scenes
  s.push_back(std::make_unique<ImpactScene>());
  s.push_back(std::make_unique<PackingScene>());
  s.push_back(std::make_unique<ReposeScene>());
  s.push_back(std::make_unique<WallFrictionScene>());
  s.push_back(std::make_unique<ShearCellScene>());
  // Belt (FEM) scenes
  s.push_back(std::make_unique<BeltSpanScene>());
  s.push_back(std::make_unique<TroughEmptyScene>());
  s.push_back(std::make_unique<PipeEmptyScene>());
  // Coupled scenes
  s.push_back(std::make_unique<TroughScene>());
  s.push_back(std::make_unique<PipeScene>());
  // Coupled-study DEM scenes: DEM over a belt shape stored by a coupled run (no FEM)
  s.push_back(std::make_unique<SliceScene>());
  return s;
}

}  // namespace beltlab::fullmodel::scenes
