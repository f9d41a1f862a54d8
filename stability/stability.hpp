#pragma once
// The numerical stability suite (docs/stability.md): a list of cases, each a
// shipped scene file of data/scenes/ with --set-style overrides and what is expected of it:
// either it runs (every output finite, energy bounded, chosen results within stated ranges) or
// it stops with a named diagnosis and a saved state. `beltlab check stability` runs the list,
// tests/stability the quick subset.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace beltlab::stability {

/// A result that must lie in [lo, hi]. `quantity` is a result key (dotted; array elements by
/// index: contacts.0.normal_restitution) or "series:NAME.COLUMN:last" / ":max" / ":min".
struct Check {
  std::string quantity;
  double lo, hi;
  std::string why;  // the physical reason for the range
};

struct Case {
  std::string name;
  std::string scene_file;              // in data/scenes/
  std::vector<std::string> overrides;  // key=value, as --set
  std::string what;                    // what the case stresses
  bool expect_stop = false;
  std::string diagnosis;  // expect_stop: the named diagnosis the message must start with
  std::vector<Check> checks;
  // DEM scenes: the largest rise of the total energy (kinetic + rotational + potential +
  // elastic, the "dem" series) above its first sample, relative to the energy scale (largest
  // |component| of the first sample); < 0: not checked (FEM statics, coupled: a result check).
  double energy_rise_limit = -1;
  bool quick = false;  // in the quick subset (tests, --quick)
};

/// The full list, in the order of docs/stability.md.
const std::vector<Case>& cases();
/// One case by name; InputError naming the known cases if there is none.
const Case& find_case(const std::string& name);

/// The diagnoses a stop can carry (the first words of its message).
inline const std::vector<std::string>& diagnosis_names() {
  static const std::vector<std::string> names = {"time step too large for the stiffness",
                                                 "Newton failure",
                                                 "lost particles",
                                                 "overlap blow-up",
                                                 "non-finite state",
                                                 "non-finite output",
                                                 "input error"};
  return names;
}

struct SuiteOptions {
  std::filesystem::path scenes_dir;  // data/scenes
  std::filesystem::path state_dir;   // where stopped cases save their state (created)
  int threads = 0;                   // OpenMP threads per run (0: default)
};

struct CaseResult {
  std::string name;
  bool passed = false;      // the outcome is the expected one and every check holds
  std::string outcome;      // "runs" or "stops"
  std::string diagnosis;    // stops: the named diagnosis found
  std::string message;      // stops: the full message
  std::string saved_state;  // stops: the state file(s) named in the message, checked to exist
  std::vector<std::pair<std::string, double>> figures;  // key figures (checked quantities, dt)
  std::vector<std::string> text_figures;                // e.g. dt_criterion = hertz
  std::vector<std::string> failures;                    // deviations from the expectation
  double wall_s = 0;
};

/// Runs one case (scene overrides + dem.failure_state / solver.failure_state into state_dir).
CaseResult run_case(const Case& c, const SuiteOptions& options);
/// The named diagnosis of a stop's message ("" if it names none of diagnosis_names()).
std::string diagnosis_of(const std::string& message);

}  // namespace beltlab::stability
