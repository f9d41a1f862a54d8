#pragma once
// The design file of `beltlab design` (docs/designer.md "The design file"; an example:
// data/designs/hettler_rig.toml): the base design in the conveyor's design keys
// (conveyor/design_keys.hpp: [belt], [trough], [bulk], the trough scene's own key paths) and the
// designer's own sections: [variables] (bounds, or held at the base design's value), [belt_choice]
// (a continuous belt or entries of a belt catalogue), [resistance], [idler], [objective]
// (the main resistance or the cost form and its prices), [constraints], [din22101] (the
// comparison), [optimizer], [pareto] and [check] (the full-model check and its quick variant).
// It is read through an io::SceneSchema: an unknown key, a wrong type or a value out of its range
// is refused with the key named (InputError, exit 2).
#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "designer/conveyor_designer.hpp"
#include "designer/conveyor_model.hpp"
#include "designer/design_problem.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/scene_schema.hpp"

namespace beltlab::designer {

/// The full-model check's settings.
struct CheckSettings {
  bool enabled = true;
  std::filesystem::path template_file;  // a trough scene (resolved against the design file)
  int threads = 2;
  unsigned long long seed = 1;
  int max_rounds = 3;  // of the trust region (with a training file)
  // The quick check's fidelity (--quick): particle classes, mesh across, phases; the automatic
  // window's extension is off (run.measure_time_max = 0).
  std::vector<double> quick_bulk_diameters_m, quick_bulk_mass_fractions;
  double quick_element_width_m = 0.1;
  double quick_settle_time_s = 0.4, quick_transport_time_s = 0.3, quick_measure_time_s = 0.2;
};

struct DesignFile {
  std::filesystem::path source;
  std::string title;
  DesignSettings settings;
  BeltOption base_belt;           // the file's [belt], with resistance.cover_rubber's cover law
  std::vector<BeltOption> belts;  // to choose from: base_belt alone for a continuous belt
  bool continuous_belt = true;
  std::filesystem::path belt_catalogue, idler_catalogue;
  DesignOptions options;
  CheckSettings check;
  toml::table resolved;  // the file with every default, for the report
};

/// The design file's schema (design keys and the designer's sections).
const io::SceneSchema& design_file_schema();

/// Reads a design file with --set overrides. InputError naming the file and key.
DesignFile read_design_file(const std::filesystem::path& file,
                            const std::vector<io::Override>& overrides);

/// A design file against a reduced model: every free variable a variable of the ROM with its
/// bounds within the training range, every held ROM variable within it, and the base design the
/// ROM's own in every other trough-scene key (a catalogue belt's shell keys aside: the catalogue
/// replaces them). InputError naming the key and the range otherwise ("a ROM of another scene").
void check_against_rom(const DesignFile& file, const ReducedConveyorModel& rom);

/// The trough scene of the full-model check and what it is.
struct CheckScene {
  toml::table scene;
  std::string source;          // the template's path
  std::string fidelity;        // in words
  bool training_plan = false;  // exactly the scene of the ROM's training plan
};
/// With a ROM: the template with the training plan's [fidelity] (rom::read_training_plan_text);
/// without: the template as it is. quick: the file's [check.quick] on top.
CheckScene check_scene(const DesignFile& file, const ReducedConveyorModel* rom, bool quick);

}  // namespace beltlab::designer
