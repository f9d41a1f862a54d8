#include "designer/conveyor_designer.hpp"

#include <algorithm>
#include <chrono>

#include "core/error.hpp"

namespace beltlab::designer {

bool DesignOptions::IsValid(std::string* why) const {
  if (pareto_points < 0 || pareto_points == 1 || pareto_points > 100) {
    if (why) *why = "pareto.points = " + std::to_string(pareto_points) + ": allowed 0 or 2 ... 100";
    return false;
  }
  std::string o;
  if (!optimizer.IsValid(&o)) {
    if (why) *why = "optimizer: " + o;
    return false;
  }
  return true;
}

std::vector<std::string> free_keys(const DesignSettings& settings) {
  std::vector<std::string> keys;
  for (const auto& v : settings.variables)
    if (!v.fixed) keys.push_back(v.key);
  return keys;
}

DesignSummary optimise_design(const DesignSettings& settings, const BeltOption& base_belt,
                              const std::vector<BeltOption>& belts, const ConveyorModel& model,
                              const DesignOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError(why);
  if (belts.empty()) throw InputError("the designer has no belt to choose from");
  const auto t0 = std::chrono::steady_clock::now();
  DesignSummary s;
  s.model = model.description();
  s.model_has_own_sag = model.has_own_sag();
  const std::vector<std::string> free = free_keys(settings);

  {
    const DesignProblem base(settings, base_belt, model.has_own_sag());
    const conveyor::ConveyorDesign d = base.design_at({});
    s.base = base.evaluate(d, model.predict(d));
    s.base_outside_validity = model.outside_validity(d, {});
  }

  for (const BeltOption& belt : belts) {
    BeltOptimum b;
    b.belt = belt;
    const DesignProblem problem(settings, belt, model.has_own_sag());
    b.excluded_because = model.outside_validity(problem.design_at({}), free);
    if (!b.excluded_because.empty()) {
      b.considered = false;
      s.belts.push_back(std::move(b));
      continue;
    }
    b.summary = minimize(problem.optimization_problem(model), options.optimizer);
    s.evaluations += b.summary.evaluations;
    const conveyor::ConveyorDesign d = problem.design_at(b.summary.x);
    b.point = problem.evaluate(d, model.predict(d));
    b.outside_validity = model.outside_validity(d, {});
    s.belts.push_back(std::move(b));
    const BeltOptimum& added = s.belts.back();
    if (added.summary.feasible &&
        (s.best < 0 || added.summary.objective < s.optimum().summary.objective))
      s.best = static_cast<int>(s.belts.size() - 1);
  }

  // The Pareto front of the best belt: least main resistance against stations per 100 m.
  if (options.pareto_points == 0) {
    s.pareto_note = "no Pareto front asked for (pareto.points = 0)";
  } else if (!s.feasible()) {
    s.pareto_note = "no feasible design: no Pareto front";
  } else {
    const DesignVariableSpec* lT = nullptr;
    for (const auto& v : settings.variables)
      if (v.key == design_variable_names().front().key && !v.fixed) lT = &v;
    if (!lT) {
      s.pareto_note = "the idler spacing is fixed: no Pareto front over stations per 100 m";
    } else {
      // The least main resistance at each number of stations (lT held at 100 / n): the
      // epsilon-constraint method with the constraint 100 / lT = n; its points that no other
      // point beats in both objectives are the Pareto front (pareto_optimal).
      for (int k = 0; k < options.pareto_points; ++k) {
        const double lo = 100 / lT->upper, hi = 100 / lT->lower;
        const double n = lo + (hi - lo) * k / (options.pareto_points - 1);
        DesignSettings at = settings;
        at.objective = ObjectiveKind::kMainResistance;
        for (auto& v : at.variables)
          if (v.key == lT->key) v.fixed = std::clamp(100 / n, lT->lower, lT->upper);
        const DesignProblem problem(at, s.optimum().belt, model.has_own_sag());
        const OptimizerSummary o = minimize(problem.optimization_problem(model), options.optimizer);
        ParetoRow r;
        r.epsilon = n;
        r.feasible = o.feasible;
        r.termination = to_string(o.termination);
        r.x = o.x;
        const conveyor::ConveyorDesign d = problem.design_at(o.x);
        const DesignPoint p = problem.evaluate(d, model.predict(d));
        r.stations_per_100m = p.stations_per_100m;
        r.main_resistance_N_per_m = p.parts.total_N_per_m();
        r.parts = p.parts;
        s.evaluations += o.evaluations;
        s.pareto.push_back(std::move(r));
      }
      for (auto& r : s.pareto) {
        r.pareto_optimal = r.feasible;
        for (const auto& q : s.pareto)
          if (&q != &r && q.feasible && q.stations_per_100m <= r.stations_per_100m &&
              q.main_resistance_N_per_m < r.main_resistance_N_per_m)
            r.pareto_optimal = false;
      }
    }
  }
  s.design_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace beltlab::designer
