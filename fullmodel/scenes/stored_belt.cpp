#include "stored_belt.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "fullmodel/io/run_reader.hpp"
#include "scene_registry.hpp"

namespace beltlab::fullmodel {

StoredBelt read_belt_file(const std::string& file, const std::string& key) {
  const std::string what = key + " = '" + file + "'";
  const std::string how =
      "; make one with `beltlab run data/scenes/trough.toml --out FILE` (the loaded belt's "
      "stationary deflection) or, cheaper, `beltlab run data/scenes/trough_empty.toml --set "
      "belt.speed=V --out FILE` (docs/scenes.md, `slice`)";
  if (!std::filesystem::is_regular_file(file)) throw InputError(what + ": no such file" + how);
  StoredBelt b;
  try {
    b.record = io::read_hdf5(file);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  const std::string& scene = b.record.scene;
  if (scene != "trough" && scene != "trough_empty")
    throw InputError(what + ": results of scene '" + scene +
                     "'; allowed: a trough or trough_empty run" + how);
  if (b.record.inputs.empty())
    throw InputError(what + ": the file holds no inputs/scene_toml (its rig and mesh)" + how);
  try {
    b.config = scenes::config_of(b.record);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  // A trough run's belt moves under the bulk: its stationary shape is the window mean. A
  // trough_empty run is static: its final shape is its stationary one.
  b.field = scene == "trough" ? "stationary/belt/control_points" : "final/belt/control_points";
  const std::string period_key = scene == "trough" ? "stationary_period_m" : "period_m";
  const io::Field* f = b.record.find_field(b.field);
  if (!f || f->cols != 3 || f->data.size() != 3 * f->rows)
    throw InputError(
        what + ": no field /fields/" + b.field + " (rows x 3)" +
        (scene == "trough" ? " (a trough run writes it when run.measure_time > 0)" : "") + how);
  if (!b.config->root().sub("trough").boolean("periodic"))
    throw InputError(what +
                     ": its belt has trough.periodic = false; the slice runs over the "
                     "periodic rig (seed 001), whose images carry the belt past its ends");
  if (!b.record.results.get(period_key))
    throw InputError(what + ": no result " + period_key + " (the periodic belt's period)");
  b.x.resize(static_cast<Eigen::Index>(f->data.size()) + 1);
  for (size_t i = 0; i < f->data.size(); ++i) b.x[static_cast<Eigen::Index>(i)] = f->data[i];
  b.x[b.x.size() - 1] = b.record.real(period_key);
  return b;
}

}  // namespace beltlab::fullmodel
