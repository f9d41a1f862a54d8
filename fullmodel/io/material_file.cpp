#include "material_file.hpp"

#include <algorithm>
#include <array>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "scene_config.hpp"

namespace beltlab::io {

namespace {

// The scene keys of a material that a material file gives (the scene's materials.NAME keys).
constexpr std::array<const char*, 3> kMaterialKeys = {"density", "youngs_modulus", "poisson_ratio"};
// Keys of [material] that the scenes do not take from it (calibrations and pours read them from
// the file themselves).
constexpr std::array<const char*, 5> kInformativeKeys = {"doc", "restitution", "diameters",
                                                         "mass_fractions", "source"};
constexpr std::array<const char*, 4> kSections = {"material", "pairs", "measured", "calibration"};

template <size_t N>
bool is_one_of(const std::string& key, const std::array<const char*, N>& keys) {
  return std::any_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; });
}

/// The two material names of a pair table, sorted (a pair is the same in either order).
std::array<std::string, 2> pair_names(const toml::table& pair, const std::string& where) {
  const toml::array* m = pair["materials"].as_array();
  if (!m || m->size() != 2 || !(*m)[0].is_string() || !(*m)[1].is_string())
    throw InputError(where + ": materials must be a list of two material names");
  std::array<std::string, 2> n = {(*m)[0].as_string()->get(), (*m)[1].as_string()->get()};
  std::sort(n.begin(), n.end());
  return n;
}

void merge_file(toml::table& scene, const std::string& given, const std::filesystem::path& file,
                const std::string& source) {
  const std::string what = source + ": material_files entry '" + given + "'";
  if (!std::filesystem::exists(file))
    throw InputError(what + ": file not found (" + file.string() + ")");
  const toml::table m = read_toml_file(file);
  for (auto&& [k, v] : m)
    if (!is_one_of(std::string(k.str()), kSections))
      throw InputError(what + ": unknown section '" + std::string(k.str()) +
                       "'; allowed: " + known_names(kSections));
  const toml::table* material = m["material"].as_table();
  if (!material) throw InputError(what + ": no [material] table");
  const auto name = (*material)["name"].value<std::string>();
  if (!name || name->empty())
    throw InputError(what + ": [material] needs name (the material's name in the scenes)");
  for (auto&& [k, v] : *material) {
    const std::string key(k.str());
    if (key != "name" && !is_one_of(key, kMaterialKeys) && !is_one_of(key, kInformativeKeys))
      throw InputError(what + ": unknown key material." + key + "; allowed: name, " +
                       known_names(kMaterialKeys) + ", " + known_names(kInformativeKeys));
  }

  // The material's scene keys.
  if (!scene.contains("materials")) scene.insert("materials", toml::table{});
  toml::table* materials = scene["materials"].as_table();
  if (!materials) throw InputError(source + ": materials is not a table");
  if (!materials->contains(*name)) materials->insert(*name, toml::table{});
  toml::table* target = (*materials)[*name].as_table();
  if (!target) throw InputError(source + ": materials." + *name + " is not a table");
  if (target->contains("source"))
    throw InputError(what + ": material '" + *name + "' comes from two material files");
  for (const char* key : kMaterialKeys) {
    const toml::node* v = material->get(key);
    if (!v) continue;
    if (target->contains(key))
      throw InputError(what + ": materials." + *name + "." + key +
                       " is given both in the scene and in the material file; give it in one "
                       "place");
    target->insert(key, *v);
  }
  target->insert("source", given);

  // Its pairs.
  const toml::node* file_pairs = m.get("pairs");
  if (!file_pairs) return;
  if (!file_pairs->is_array_of_tables())
    throw InputError(what + ": pairs must be [[pairs]] tables");
  if (!scene.contains("pairs")) scene.insert("pairs", toml::array{});
  toml::array* pairs = scene["pairs"].as_array();
  if (!pairs) throw InputError(source + ": pairs must be [[pairs]] tables");
  for (const auto& p : *file_pairs->as_array()) {
    toml::table pair = *p.as_table();
    const auto names = pair_names(pair, what + " [[pairs]]");
    if (std::find(names.begin(), names.end(), *name) == names.end())
      throw InputError(what + ": pair " + names[0] + "-" + names[1] +
                       " does not involve the file's material '" + *name + "'");
    for (const auto& q : *pairs) {
      if (!q.is_table()) continue;
      if (pair_names(*q.as_table(), source + " [[pairs]]") == names)
        throw InputError(what + ": pair " + names[0] + "-" + names[1] +
                         " is given both in the scene and in the material file (or in two "
                         "files); give it in one place");
    }
    pair.insert_or_assign("source", given);
    pairs->push_back(std::move(pair));
  }
}

}  // namespace

void expand_material_files(toml::table& scene, const std::filesystem::path& scene_dir,
                           const std::string& source) {
  const toml::node* n = scene.get("material_files");
  if (!n) return;
  const toml::array* files = n->as_array();
  if (!files)
    throw InputError(source +
                     ": material_files must be a list of file names, e.g. "
                     "[\"../materials/hettler_grit.toml\"]");
  std::vector<std::string> given;
  for (const auto& f : *files) {
    if (!f.is_string())
      throw InputError(source + ": material_files must be a list of file names (strings)");
    given.push_back(f.as_string()->get());
  }
  scene.erase("material_files");
  for (const auto& g : given) {
    const std::filesystem::path p(g);
    merge_file(scene, g, p.is_absolute() ? p : scene_dir / p, source);
  }
}

toml::table read_scene_file(const std::filesystem::path& file) {
  toml::table t = read_toml_file(file);
  expand_material_files(t, file.parent_path(), file.string());
  return t;
}

}  // namespace beltlab::io
