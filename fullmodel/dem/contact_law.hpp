#pragma once
// The contact law is composed of four slots, as LAMMPS GRANULAR composes its pair styles:
// normal (elastic force), damping (normal and tangential dashpots), tangential (friction) and
// rolling (rolling resistance). Each slot is filled by name from a registry table; the scene file
// chooses them (dem.contact.normal = "hertz", ...).
#include <string>
#include <vector>

namespace beltlab::dem {

enum class NormalModel { Hertz = 0, Hooke = 1 };
enum class DampingModel { Restitution, Viscoelastic, None };
enum class TangentialModel { History, None };
enum class RollingModel { None, Epsd, Epsd2, Cdt };

template <class Enum>
struct ModelEntry {
  const char* name;
  Enum model;
  const char* description;
};

const std::vector<ModelEntry<NormalModel>>& normal_models();
const std::vector<ModelEntry<DampingModel>>& damping_models();
const std::vector<ModelEntry<TangentialModel>>& tangential_models();
const std::vector<ModelEntry<RollingModel>>& rolling_models();

/// Names of a registry's entries (for the scene schema's allowed values).
template <class Enum>
std::vector<std::string> model_names(const std::vector<ModelEntry<Enum>>& table) {
  std::vector<std::string> out;
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

struct ContactLawSpec {
  NormalModel normal = NormalModel::Hertz;
  DampingModel damping = DampingModel::Restitution;
  TangentialModel tangential = TangentialModel::History;
  RollingModel rolling = RollingModel::None;
  /// Builds from slot names; throws InputError naming the slot and the allowed names.
  static ContactLawSpec from_names(const std::string& normal, const std::string& damping,
                                   const std::string& tangential, const std::string& rolling);
  std::string describe() const;  // "hertz / restitution / history / epsd2"
};

}  // namespace beltlab::dem
