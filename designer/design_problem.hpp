#pragma once
// The design problem of a troughed belt conveyor (docs/designer.md "The design problem"): choose
// the idler spacing lT, the pretension F and the belt (a catalogue entry, or its stiffnesses
// within the reduced model's range) so that the main resistance per metre, or the cost form, is
// least, subject to
//   - the sag ratio at most a limit (DIN 22101: 0.01 in steady running; CEMA allows 0.02), for
//     both sags: the standard's relative sag from the tension, (m'_B + m'_L) g lT / (8 F), and,
//     when the model has its own, the full model's centre-line sag, sag_max / lT;
//   - every roll's load at most the idler class's rating (ISO 281 life of its bearings at the roll
//     speed), and the station's load at most CEMA's set rating where the class has one;
//   - the belt tension at the stations (the pretension) at most the rated tension over the
//     steady-running safety factor, k_N B / S (DIN 22101).
// Where the model gives an interval, a constraint holds with the output's upper 95 % bound; the
// objective takes the mean.
//
// Main resistance per metre (main_resistance.hpp): the flexure parts of the model per idler
// spacing over lT, the indentation rolling resistance of the bottom cover on the station's three
// rolls (each with its own load: the middle roll's and the two side rolls'; the load spread over
// the belt's contact length on the roll) over lT, and their rotating resistance over lT.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "conveyor/conveyor_design.hpp"
#include "designer/catalogue.hpp"
#include "designer/conveyor_model.hpp"
#include "designer/main_resistance.hpp"
#include "designer/model_management.hpp"
#include "designer/optimizer.hpp"

namespace beltlab::designer {

/// One belt the designer may put on the conveyor.
struct BeltOption {
  std::string name;     // the catalogue entry ("EP 630/3"), or "design file belt"
  conveyor::Belt belt;  // its shell (own thickness) and design-only data (covers, rating)
  CoverRubber bottom_cover;
  double safety_factor = 0;  // steady running (DIN 22101 S_0)
  bool from_catalogue = false;
};

/// A catalogue entry as a belt of the conveyor: its [belts.scene] shell keys, covers and rating;
/// the Kelvin-Voigt damping is the design's (`kelvin_voigt_time_s`), which a catalogue does not
/// give. InputError when the entry's width is not the design's.
BeltOption belt_option_of(const BeltEntry& entry, double design_width_m,
                          double kelvin_voigt_time_s);

enum class ObjectiveKind { kMainResistance, kCost };
const char* objective_kind_name(ObjectiveKind kind);

/// A design variable: the design key it sets, its bounds, or the value it is held at.
struct DesignVariableSpec {
  std::string
      name;         // the design file's name: idler_spacing, pretension, belt_Ex, belt_Dy, belt_Gxy
  std::string key;  // the design key it sets: trough.idler_spacing, ...
  std::string unit;
  double lower = 0, upper = 0;  // free variables only
  std::optional<double> fixed;  // set: held at this value
};

/// The design file's names of the variables, their design keys, units, and whether a variable
/// is the belt's (only with a continuous belt).
struct VariableName {
  const char* name;
  const char* key;
  bool belt;
};
const std::vector<VariableName>& design_variable_names();

struct DesignSettings {
  conveyor::ConveyorDesign base;              // the design file's design
  std::vector<DesignVariableSpec> variables;  // in design_variable_names() order
  IdlerClass idler;
  ObjectiveKind objective = ObjectiveKind::kMainResistance;
  CostInputs cost;  // its belt speed is the design's
  double sag_ratio_limit = 0.01;
  std::optional<double> cover_temperature_K;  // unset: the rubber's reference temperature
  double din_friction_coefficient = kDin22101FrictionCoefficient;
  double roll_rotating_mass_kg = 0;  // one roll's rotating mass, for DIN 22101's m'_R
  /// Throws InputError naming the setting and its range.
  void validate() const;
};

/// One design under one model's outputs: the parts of its resistance, its cost, its constraints.
struct DesignPoint {
  conveyor::ConveyorDesign design;
  ModelOutputs outputs;
  MainResistanceParts parts;                               // from the mean outputs
  IndentationResult middle_indentation, side_indentation;  // one roll each
  IdlerRotatingResult middle_rotating, side_rotating;
  double din22101_N_per_m = 0;  // DIN 22101's F_H of the carrying side per metre, for comparison
  CostPerMetre cost;
  double objective = 0;
  double stations_per_100m = 0;
  double din_sag_ratio = 0;
  double model_sag_ratio = 0, model_sag_ratio_upper95 = 0;
  double roll_load_rating_N = 0;
  std::vector<double> constraint_values;  // per DesignProblem::constraints(), value (not g)
};

/// A constraint value <= limit; the optimiser sees (value - limit) / scale.
struct DesignConstraint {
  std::string name;
  std::string unit;
  double limit = 0;
  double scale = 1;
  std::function<double(const DesignPoint&)> value;
};

class DesignProblem {
 public:
  /// model_has_own_sag: add the model's sag constraint beside DIN 22101's. InputError for
  /// settings that do not make a problem (validate(), a belt the idler class cannot carry).
  DesignProblem(DesignSettings settings, BeltOption belt, bool model_has_own_sag);

  const DesignSettings& settings() const { return settings_; }
  const BeltOption& belt() const { return belt_; }
  /// The optimiser's variables (fixed ones included), in settings().variables order.
  const std::vector<DesignVariable>& variables() const { return variables_; }
  const std::vector<DesignConstraint>& constraints() const { return constraints_; }
  std::string objective_name() const;
  std::string objective_unit() const;
  /// A typical magnitude of the objective (DIN 22101's main resistance per metre of the base
  /// design, or its cost), the optimiser's scale.
  double objective_scale() const { return objective_scale_; }

  /// The design of a variable vector: the base design with this belt and the variables set.
  conveyor::ConveyorDesign design_at(const std::vector<double>& x) const;
  /// The variable vector of a design (its values of the variables' keys).
  std::vector<double> point_of(const conveyor::ConveyorDesign& design) const;
  /// Everything about a design under the model's outputs y.
  DesignPoint evaluate(const conveyor::ConveyorDesign& design, const ModelOutputs& y) const;

  /// min objective s.t. constraints over the variables, on the model (the last point is cached:
  /// the optimiser asks for objective and constraints at the same point in turn).
  OptimizationProblem optimization_problem(const ConveyorModel& model) const;
  /// The same problem on a model's outputs, for the trust-region model management.
  ManagedProblem managed_problem() const;

 private:
  DesignSettings settings_;
  BeltOption belt_;
  std::vector<DesignVariable> variables_;
  std::vector<DesignConstraint> constraints_;
  double objective_scale_ = 1;
};

}  // namespace beltlab::designer
