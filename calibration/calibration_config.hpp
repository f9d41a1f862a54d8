#pragma once
// The calibration's configuration (docs/calibration.md "The config file"): the parameters with
// their bounds and the [[pairs]] entries they set, the measured targets with the scenes that
// reproduce them, the material file, and the run budget. Read from TOML, validated once
// (CalibrationConfig::IsValid).
#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fullmodel/io/scene_config.hpp"

namespace beltlab::calibration {

/// A [[pairs]] key a parameter sets: the pair of materials (either order) and the key.
struct PairBinding {
  std::string material_a, material_b;
  std::string key;  // friction | rolling_friction
};

struct ParameterSpec {
  std::string name;
  double lower = 0, upper = 0;  // bounds (a friction coefficient, -)
  std::optional<double> fixed;  // held at this value
  std::vector<PairBinding> applies_to;
  std::string doc;
};

struct TargetSpec {
  std::string name;
  std::filesystem::path scene;  // scene template (resolved path)
  std::string result;           // result key of the scene, e.g. angle_of_repose_deg
  double value = 0;             // measured
  double uncertainty = 0;       // measured, 1 sigma, > 0
  std::vector<io::Override> overrides;
};

/// The bulk material of a material file (data/materials/): what every target scene's particle
/// material gets.
struct MaterialSpec {
  bool given = false;
  std::filesystem::path file;
  std::string name;  // the particle material's name in the scene templates
  double density_kg_m3 = 0, youngs_modulus_Pa = 0, poisson_ratio = 0.3, restitution = 0.5;
  std::vector<double> diameters_m, mass_fractions;
  toml::table measured;  // echo of [measured]
};

struct CalibrationConfig {
  std::filesystem::path source;
  std::string title;
  MaterialSpec material;
  std::vector<ParameterSpec> parameters;
  std::vector<TargetSpec> targets;
  int replicates = 1;
  int budget = 40;
  int initial_points = 0;  // 0: automatic (terms of a full quadratic + 2)
  int refine_points = 0;   // 0: automatic (number of free parameters + 1)
  int max_rounds = 20;
  unsigned long long seed = 1;
  int threads = 1;
  toml::table raw;  // the file as read (echoed under inputs)

  std::vector<int> free_parameters() const;
  int runs_per_point() const { return replicates * static_cast<int>(targets.size()); }
  int automatic_initial_points() const;
  int design_points() const;      // initial_points, or the automatic number
  int refinement_points() const;  // refine_points, or the automatic number
  /// False, with the reason naming the key and its allowed range, if a value is out of range
  /// or the budget cannot cover the initial design and one verification.
  bool IsValid(std::string* why) const;
};

/// Reads and validates a calibration config (InputError naming the file and the key). Paths
/// inside are relative to the file.
CalibrationConfig read_calibration_config(const std::filesystem::path& file);
CalibrationConfig parse_calibration_config(const toml::table& table,
                                           const std::filesystem::path& source);

}  // namespace beltlab::calibration
