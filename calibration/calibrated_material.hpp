#pragma once
// The calibrated bulk material (`beltlab calibrate CONFIG --material-out FILE.toml`): a material
// file (fullmodel/io/material_file.hpp) that scenes take with `material_files = [...]`. It holds
// the config's particle material ([material], from its material file), the [[pairs]] the
// calibration's parameters set, with their values at the reported point and the material's
// restitution, the lab's [measured] values, and a [calibration] table of provenance and
// uncertainty: the config and command, the code version, how the calibration ended, each
// parameter's standard error or trade-off range, and each target's value reached by the DEM.
#include <toml++/toml.h>

#include <string>

#include "calibration_config.hpp"
#include "calibration_summary.hpp"

namespace beltlab::calibration {

/// InputError where a calibrated material cannot be written for this config: it names no
/// material file (there is no particle material to write) or a parameter sets a pair that does
/// not involve the material. Checked before the first DEM run, and by calibrated_material.
void check_calibrated_material(const CalibrationConfig& config);

/// The material file's table (check_calibrated_material first).
toml::table calibrated_material(const CalibrationConfig& config, const CalibrationSummary& summary,
                                const std::string& command_line, const std::string& code_version,
                                const std::string& created_utc);

/// The file's text: a header saying what made it, then the table.
std::string calibrated_material_text(const toml::table& material);

}  // namespace beltlab::calibration
