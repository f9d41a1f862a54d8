#include "designer/design_problem.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "baselines/input_checks.hpp"
#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace beltlab::designer {

namespace {

// The belt's contact length on the middle roll and on a side roll: the middle roll is covered
// over its length (the belt reaches the side rolls, ConveyorDesign::IsValid), a side roll from
// its inner end to the belt's edge.
double middle_contact_length_m(const conveyor::ConveyorDesign& d) {
  return std::min(d.station.roll_length_m, d.belt.width_m);
}
double side_contact_length_m(const conveyor::ConveyorDesign& d) {
  const double reach = 0.5 * (d.belt.width_m - d.station.roll_length_m) - d.station.roll_gap_m;
  return std::clamp(reach, 0.0, d.station.roll_length_m);
}

// DIN 22101's main resistance of the carrying side per metre, F'_H = f g (m'_Ro + m'_G + m'_L)
// (the standard's F_H = f L g [m'_R + (2 m'_G + m'_L) cos delta] with the return side's belt and
// rolls left out, horizontal): the comparison for the carrying-side parts the designer adds up.
double din22101_carrying_side_N_per_m(const DesignSettings& s, const conveyor::ConveyorDesign& d) {
  const conveyor::BaselineInputs b = d.to_baseline_inputs();
  const double g = d.operation.gravity_m_s2;
  const double rolls_mass_per_m =
      s.idler.rolls_per_station * s.roll_rotating_mass_kg / d.station.idler_spacing_m;
  const double belt_mass_per_m = b.belt_weight_N_per_m / g;
  const double bulk_mass_per_m = b.bulk_weight_N_per_m / g;
  return s.din_friction_coefficient * g * (rolls_mass_per_m + belt_mass_per_m + bulk_mass_per_m);
}

}  // namespace

const char* objective_kind_name(ObjectiveKind kind) {
  return kind == ObjectiveKind::kCost ? "cost" : "main_resistance";
}

const std::vector<VariableName>& design_variable_names() {
  static const std::vector<VariableName> names = {
      {"idler_spacing", "trough.idler_spacing", false},
      {"pretension", "trough.pretension", false},
      {"belt_Ex", "belt.Ex", true},
      {"belt_Dy", "belt.Dy", true},
      {"belt_Gxy", "belt.Gxy", true},
  };
  return names;
}

BeltOption belt_option_of(const BeltEntry& e, double design_width_m, double kelvin_voigt_time_s) {
  if (std::abs(e.width_m - design_width_m) > 5e-4)
    throw InputError("belt '" + e.name + "' is " + number_text(e.width_m) +
                     " m wide; the design's belt.width is " + number_text(design_width_m) + " m");
  BeltOption o;
  o.name = e.name;
  o.from_catalogue = true;
  o.bottom_cover = e.bottom_cover;
  o.safety_factor = e.safety_factor_steady;
  conveyor::Belt& b = o.belt;
  b.width_m = e.width_m;
  b.thickness_m = e.scene.at("belt.thickness");
  b.density_kg_m3 = e.scene.at("belt.density");
  b.Ex_Pa = e.scene.at("belt.Ex");
  b.Ey_Pa = e.scene.at("belt.Ey");
  b.Gxy_Pa = e.scene.at("belt.Gxy");
  b.vxy = e.scene.at("belt.vxy");
  b.Dx_N_m = e.scene.at("belt.Dx");
  b.Dy_N_m = e.scene.at("belt.Dy");
  b.Dxy_N_m = e.scene.at("belt.Dxy");
  b.kelvin_voigt_time_s = kelvin_voigt_time_s;
  b.top_cover_m = e.top_cover_thickness_m;
  b.bottom_cover_m = e.bottom_cover_thickness_m;
  b.rated_tension_N_per_m = e.rated_strength_N_per_m;
  return o;
}

void DesignSettings::validate() const {
  using baselines::require_in_range;
  if (std::string why; !base.IsValid(&why)) throw InputError("the base design: " + why);
  if (!(base.operation.belt_speed_m_s > 0))
    throw InputError("belt.speed = " + number_text(base.operation.belt_speed_m_s) +
                     " m/s: the designer needs a running belt, allowed > 0");
  require_in_range("constraints.sag_ratio_max", sag_ratio_limit, 0.0, 0.1, "-", true);
  require_in_range("din22101.friction_coefficient", din_friction_coefficient, 0.0, 0.1, "-", true);
  require_in_range("din22101.roll_rotating_mass", roll_rotating_mass_kg, 0.0, 1000.0, "kg");
  if (idler.rolls_per_station != 3)
    throw InputError("idler class '" + idler.name + "' has " +
                     std::to_string(idler.rolls_per_station) +
                     " rolls per station; the trough is a three-roll station");
  if (std::abs(idler.roll_diameter_m - base.station.roll_diameter_m) > 1e-6)
    throw InputError("idler class '" + idler.name + "' has rolls of " +
                     number_text(idler.roll_diameter_m) +
                     " m; the design's trough.roll.diameter is " +
                     number_text(base.station.roll_diameter_m) + " m");
  for (const auto& v : variables) {
    if (v.fixed) continue;
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower < v.upper))
      throw InputError("variables." + v.name + ": min = " + number_text(v.lower) + " " + v.unit +
                       " must be below max = " + number_text(v.upper) + " " + v.unit);
  }
}

DesignProblem::DesignProblem(DesignSettings settings, BeltOption belt, bool model_has_own_sag)
    : settings_(std::move(settings)), belt_(std::move(belt)) {
  settings_.validate();
  settings_.cost.station_price = settings_.idler.station_price;
  settings_.cost.belt_speed_m_s = settings_.base.operation.belt_speed_m_s;
  settings_.cost.validate();
  belt_.bottom_cover.validate();
  if (!(belt_.safety_factor >= 1))
    throw InputError("belt '" + belt_.name + "': safety factor " +
                     number_text(belt_.safety_factor) + ", allowed >= 1");

  const conveyor::ConveyorDesign base = design_at({});
  for (std::size_t j = 0; j < settings_.variables.size(); ++j) {
    const DesignVariableSpec& s = settings_.variables[j];
    DesignVariable v;
    v.name = s.name;
    v.unit = s.unit;
    if (s.fixed) {
      // A held variable keeps bounds only as the scale of its finite-difference step (its
      // sensitivity d f*/d x_j): +-10 % of its value.
      v.fixed = *s.fixed;
      v.lower = 0.9 * *s.fixed;
      v.upper = 1.1 * *s.fixed;
    } else {
      v.lower = s.lower;
      v.upper = s.upper;
      const double at_base = conveyor::design_value(base, s.key);
      if (at_base >= s.lower && at_base <= s.upper) v.start = at_base;
    }
    variables_.push_back(v);
  }

  const double speed = settings_.base.operation.belt_speed_m_s;
  const double rating = settings_.idler.roll_load_rating_N(speed);
  const double limit = settings_.sag_ratio_limit;
  constraints_.push_back({"sag ratio, DIN 22101 (q lT / 8 F)", "-", limit, limit,
                          [](const DesignPoint& p) { return p.din_sag_ratio; }});
  if (model_has_own_sag)
    constraints_.push_back({"sag ratio, full model's centre line (upper 95 %)", "-", limit, limit,
                            [](const DesignPoint& p) { return p.model_sag_ratio_upper95; }});
  constraints_.push_back({"middle roll load (upper 95 %) <= roll rating", "N", rating, rating,
                          [](const DesignPoint& p) { return p.outputs.upper95[kMiddleRollLoad]; }});
  constraints_.push_back({"side roll load (upper 95 %) <= roll rating", "N", rating, rating,
                          [](const DesignPoint& p) { return p.outputs.upper95[kSideRollLoad]; }});
  if (const double set = settings_.idler.cema_load_rating_per_set_N; set > 0)
    constraints_.push_back(
        {"station load (upper 95 %) <= CEMA set rating", "N", set, set, [](const DesignPoint& p) {
           return p.outputs.upper95[kMiddleRollLoad] + 2 * p.outputs.upper95[kSideRollLoad];
         }});
  const double allowed =
      belt_.belt.rated_tension_N_per_m * belt_.belt.width_m / belt_.safety_factor;
  constraints_.push_back({"belt tension (pretension) <= k_N B / S", "N", allowed, allowed,
                          [](const DesignPoint& p) { return p.design.operation.pretension_N; }});

  // The objective's scale: DIN 22101's resistance of the base design (its cost in the cost form).
  const double din = din22101_carrying_side_N_per_m(settings_, base);
  objective_scale_ =
      settings_.objective == ObjectiveKind::kCost
          ? cost_per_metre(din, base.station.idler_spacing_m, settings_.cost).total_per_m_year()
          : din;
  if (!(objective_scale_ > 0)) objective_scale_ = 1;
}

std::string DesignProblem::objective_name() const {
  return settings_.objective == ObjectiveKind::kCost
             ? "cost per metre and year (idler capital + energy)"
             : "main resistance per metre";
}

std::string DesignProblem::objective_unit() const {
  return settings_.objective == ObjectiveKind::kCost ? "currency/(m year)" : "N/m";
}

conveyor::ConveyorDesign DesignProblem::design_at(const std::vector<double>& x) const {
  conveyor::ConveyorDesign d = settings_.base;
  d.belt = belt_.belt;
  for (std::size_t j = 0; j < settings_.variables.size(); ++j) {
    const auto& s = settings_.variables[j];
    const double v = j < x.size() ? x[j] : s.fixed ? *s.fixed : conveyor::design_value(d, s.key);
    conveyor::set_design_value(d, s.key, v);
  }
  return d;
}

std::vector<double> DesignProblem::point_of(const conveyor::ConveyorDesign& design) const {
  std::vector<double> x;
  for (const auto& s : settings_.variables) x.push_back(conveyor::design_value(design, s.key));
  return x;
}

DesignPoint DesignProblem::evaluate(const conveyor::ConveyorDesign& d,
                                    const ModelOutputs& y) const {
  if (y.mean.size() != kConveyorOutputs || y.upper95.size() != kConveyorOutputs)
    throw InputError("design problem: a model gave " + std::to_string(y.mean.size()) +
                     " outputs, " + std::to_string(kConveyorOutputs) + " expected");
  DesignPoint p;
  p.design = d;
  p.outputs = y;
  const double lT = d.station.idler_spacing_m;
  const double v = d.operation.belt_speed_m_s;

  IndentationInput in;
  in.roll_diameter_m = d.station.roll_diameter_m;
  in.belt_speed_m_s = v;
  in.cover_thickness_m = d.belt.bottom_cover_m;
  in.temperature_K = settings_.cover_temperature_K;
  in.normal_load_N = y.mean[kMiddleRollLoad];
  in.load_width_m = middle_contact_length_m(d);
  p.middle_indentation = indentation_rolling_resistance(in, belt_.bottom_cover);
  in.normal_load_N = y.mean[kSideRollLoad];
  in.load_width_m = side_contact_length_m(d);
  p.side_indentation = indentation_rolling_resistance(in, belt_.bottom_cover);
  const auto& rot = settings_.idler.rotating;
  p.middle_rotating = idler_rotating_resistance(rot, y.mean[kMiddleRollLoad], v);
  p.side_rotating = idler_rotating_resistance(rot, y.mean[kSideRollLoad], v);

  p.parts = main_resistance_per_metre(
      y.mean[kBulkFlexure] / lT, y.mean[kBeltFlexure] / lT,
      p.middle_indentation.resistance_N + 2 * p.side_indentation.resistance_N,
      p.middle_rotating.resistance_N + 2 * p.side_rotating.resistance_N, lT);
  p.din22101_N_per_m = din22101_carrying_side_N_per_m(settings_, d);
  p.cost = cost_per_metre(p.parts.total_N_per_m(), lT, settings_.cost);
  p.objective = settings_.objective == ObjectiveKind::kCost ? p.cost.total_per_m_year()
                                                            : p.parts.total_N_per_m();
  p.stations_per_100m = 100 / lT;
  p.din_sag_ratio = conveyor::din_sag(d.to_baseline_inputs()).sag_ratio;
  p.model_sag_ratio = y.mean[kSagMax] / lT;
  p.model_sag_ratio_upper95 = y.upper95[kSagMax] / lT;
  p.roll_load_rating_N = settings_.idler.roll_load_rating_N(v);
  for (const auto& c : constraints_) p.constraint_values.push_back(c.value(p));
  return p;
}

OptimizationProblem DesignProblem::optimization_problem(const ConveyorModel& model) const {
  struct Cache {
    std::vector<double> x;
    DesignPoint point;
    bool valid = false;
  };
  auto cache = std::make_shared<Cache>();
  auto at = [this, &model, cache](const std::vector<double>& x) -> const DesignPoint& {
    if (!cache->valid || cache->x != x) {
      const conveyor::ConveyorDesign d = design_at(x);
      cache->point = evaluate(d, model.predict(d));
      cache->x = x;
      cache->valid = true;
    }
    return cache->point;
  };
  OptimizationProblem p;
  p.variables = variables_;
  p.objective.name = objective_name();
  p.objective.unit = objective_unit();
  p.objective.scale = objective_scale_;
  p.objective.value = [at](const std::vector<double>& x) { return at(x).objective; };
  for (std::size_t i = 0; i < constraints_.size(); ++i) {
    NamedFunction c;
    c.name = constraints_[i].name;
    c.unit = constraints_[i].unit;
    c.scale = constraints_[i].scale;
    c.value = [at, i, limit = constraints_[i].limit](const std::vector<double>& x) {
      return at(x).constraint_values[i] - limit;
    };
    p.constraints.push_back(std::move(c));
  }
  return p;
}

ManagedProblem DesignProblem::managed_problem() const {
  struct Cache {
    std::vector<double> x, mean, upper;
    DesignPoint point;
    bool valid = false;
  };
  auto cache = std::make_shared<Cache>();
  auto at = [this, cache](const std::vector<double>& x,
                          const ModelOutputs& y) -> const DesignPoint& {
    if (!cache->valid || cache->x != x || cache->mean != y.mean || cache->upper != y.upper95) {
      cache->point = evaluate(design_at(x), y);
      cache->x = x;
      cache->mean = y.mean;
      cache->upper = y.upper95;
      cache->valid = true;
    }
    return cache->point;
  };
  ManagedProblem p;
  p.variables = variables_;
  p.objective = {
      objective_name(), objective_unit(),
      [at](const std::vector<double>& x, const ModelOutputs& y) { return at(x, y).objective; },
      objective_scale_};
  for (std::size_t i = 0; i < constraints_.size(); ++i)
    p.constraints.push_back({constraints_[i].name, constraints_[i].unit,
                             [at, i, limit = constraints_[i].limit](const std::vector<double>& x,
                                                                    const ModelOutputs& y) {
                               return at(x, y).constraint_values[i] - limit;
                             },
                             constraints_[i].scale});
  return p;
}

}  // namespace beltlab::designer
