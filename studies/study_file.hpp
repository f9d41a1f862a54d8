#pragma once
// A user-defined parameter study read from a TOML file (`beltlab study FILE.toml`,
// docs/studies.md): a template scene, fixed overrides applied to every point, and swept keys
// whose value lists make a full-factorial grid, optionally replicated with other seeds. The
// result is a StudyDefinition like the built-in ones, run by the same study runner.
//
//   scene = "belt_span"              # a data/scenes name, or a path relative to this file
//   replicates = 1                   # runs (seeds) per grid point
//   outputs = ["sag_max_m"]          # result keys in the table (default: every scalar)
//   [fixed]
//   "span.elements" = 20             # applied to every point
//   [[sweep]]
//   key = "span.pretension"          # the first sweep is the plots' x axis
//   name = "F"                       # label prefix (default: the key's last segment)
//   values = [5e3, 10e3]
#include <filesystem>
#include <string>

#include "study_definition.hpp"

namespace beltlab::studies {

/// True when `name` names a study file rather than a built-in study: it ends in .toml or is an
/// existing file.
bool is_study_file(const std::string& name);

/// Reads and checks a study file; scene names without a path are looked up in data_dir/scenes.
/// Throws InputError naming the file, the field and what is allowed: an unknown key, a wrong
/// type, an empty value list, a key the template's scene schema does not have (the schema that
/// checks --set), duplicate labels. Values out of a key's range are refused by run_study, which
/// builds every point's scene before anything runs.
StudyDefinition load_study_file(const std::filesystem::path& file,
                                const std::filesystem::path& data_dir);

}  // namespace beltlab::studies
