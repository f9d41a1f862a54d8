#pragma once
// The belt a slice runs over: the stationary deflection of a trough run (its window mean) or of a
// trough_empty run (its final, static shape), read from its HDF5 results with the inputs that
// rebuild its rig and mesh (seed 001 section 2.2: the belt shape "calculated before via coupled
// FEM-DEM simulation for the same belt speed and pretension").
#include <memory>
#include <string>

#include "core/vec3.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"

namespace beltlab::fullmodel {

/// The belt of a trough or trough_empty run: its stored inputs and the configuration (control
/// points, then the period) of its stationary deflection.
struct StoredBelt {
  io::RunRecord record;
  std::shared_ptr<const io::SceneConfig> config;  // its inputs, validated
  std::string field;
  Eigen::VectorXd x;
};

/// Reads `file` (named by the key `key` in messages); InputError for a file that is not a
/// periodic trough's or trough_empty's results with that field and its period.
StoredBelt read_belt_file(const std::string& file, const std::string& key);

}  // namespace beltlab::fullmodel
