#pragma once
// Bulk-material files (data/materials/): one source of a particle material and its contact pairs
// for every scene that uses it. A material file holds
//   [material]   name, density, youngs_modulus, poisson_ratio (and, for calibrations and
//                scenes that pour it, restitution, diameters, mass_fractions)
//   [[pairs]]    contact pairs of that material (materials, restitution, friction,
//                rolling_friction, ...), as in a scene file
//   [measured]   what the lab measured (informative)
//   [calibration] how the pair parameters were found (beltlab calibrate --material-out)
// A scene names the files it takes in a top-level list, `material_files = ["../materials/X.toml"]`
// (paths relative to the scene file). Reading the scene merges each file's material into
// `materials.NAME` (density, Young's modulus, Poisson's ratio) and appends its pairs, each marked
// with `source`; a key given both in the scene and in a file, or a pair given twice, is an
// error naming both places, so a value never comes silently from one or the other.
#include <toml++/toml.h>

#include <filesystem>
#include <string>

namespace beltlab::io {

/// Replaces `material_files` of a scene table by the materials and pairs of those files
/// (relative paths against `scene_dir`). No key: the table is unchanged. InputError naming the
/// scene (`source`), the file and the key for a missing or malformed file, a key given twice, or a
/// pair given twice.
void expand_material_files(toml::table& scene, const std::filesystem::path& scene_dir,
                           const std::string& source);

/// A scene file's table with its material files merged (read_toml_file + expand_material_files).
toml::table read_scene_file(const std::filesystem::path& file);

}  // namespace beltlab::io
