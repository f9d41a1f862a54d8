#pragma once
// A parameter study of the full model: a template scene and the points that sweep it. The
// built-in studies are the seed papers':
//   seed001: Hettler's trough (data/scenes/trough.toml) at v in {1, 2, 4, 6} m/s and
//            Fpre in {5, 10, 15, 20} kN (seed 001 figs. 3, 9, 10 and the Krause-Hettler
//            comparison), then a slice (data/scenes/slice.toml) over each point's stationary
//            belt (figs. 5-8: Fx against t_norm, its peak, F_Norm);
//   seed000: the pipe (data/scenes/pipe.toml) in cases ZG, VF0, VF40, VF80 at rotation angles
//            0, 30, ..., 330 deg (seed 000's roll forces against rotation angle).
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"

namespace beltlab::studies {

struct StudyPoint {
  std::string label;  // unique, a file-name-safe name: "v2_F10" or "VF40_a090"
  std::vector<std::pair<std::string, double>> coordinates;  // the swept values, SI
  std::string case_name;                                    // a grouping for plots ("VF40")
  std::filesystem::path scene_file;                         // the template
  std::vector<io::Override> overrides;                      // applied to the template
  /// Keys that take another point's results file, {key, point label}: e.g. a slice's
  /// {"slice.belt_file", "v2_F10"}. Such a point runs after the points it reads (a second
  /// batch), with the key set to that point's points/<label>.h5.
  std::vector<std::pair<std::string, std::string>> file_inputs;
};

/// A swept key of a study file (study_file.hpp), in the file's order: the table lists them as
/// "axes" so that plots know which coordinate is the x axis (the first) and which the lines.
struct StudyAxis {
  std::string key;         // the scene key, also the coordinate's name ("span.pretension")
  std::string short_name;  // its label prefix ("F")
  std::string unit;        // SI unit from the scene schema ("N")
};

struct StudyDefinition {
  std::string name, summary;
  std::vector<StudyPoint> points;
  /// Result keys copied into the study table for every point (scalars or arrays); empty: every
  /// scalar result (number or boolean) of each point's record.
  std::vector<std::string> outputs;
  /// The swept keys of a study file; empty for the built-in studies.
  std::vector<StudyAxis> axes;
  /// Values derived from a point's record for the table (e.g. the analytic baseline at the
  /// point), added to its outputs; may be empty.
  std::function<void(const io::RunRecord& record, toml::table& outputs)> derive;
};

struct StudyVariant {
  /// Coarse settings (particle sizes, mesh, shorter phases) that run the whole study in minutes
  /// to hours instead of days; the table and plots say which variant they come from.
  bool quick = false;
};

/// Names of the built-in studies.
std::vector<std::string> study_names();
/// A built-in study; scene files are looked up in data_dir/scenes. InputError for unknown
/// names (listing the known ones).
StudyDefinition study_definition(const std::string& name, const std::filesystem::path& data_dir,
                                 const StudyVariant& variant);

}  // namespace beltlab::studies
