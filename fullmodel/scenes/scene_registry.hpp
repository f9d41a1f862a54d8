#pragma once
// The table of built-in scene builders. A new scene adds one line to builtin_scenes().
#include <memory>
#include <vector>

#include "scene.hpp"

namespace beltlab::fullmodel::scenes {

std::vector<std::unique_ptr<Scene>> builtin_scenes();

}  // namespace beltlab::fullmodel::scenes
