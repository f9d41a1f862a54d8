#include "designer/model_management.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "core/options_validity.hpp"

namespace beltlab::designer {

ModelOutputs truth_as_outputs(const TruthResult& t) {
  ModelOutputs y;
  y.mean = t.value;
  for (std::size_t i = 0; i < t.value.size(); ++i) {
    y.lower95.push_back(t.value[i] - kZ95 * t.standard_error[i]);
    y.upper95.push_back(t.value[i] + kZ95 * t.standard_error[i]);
  }
  return y;
}

namespace {

double max_scaled_constraint(const ManagedProblem& p, const std::vector<double>& x,
                             const ModelOutputs& y) {
  double v = -INFINITY;
  for (const auto& c : p.constraints) v = std::max(v, c.value(x, y) / c.scale);
  return p.constraints.empty() ? 0.0 : v;
}

}  // namespace

// In the order of TrustRegionTermination (kConverged, kMaxRounds, kRadiusTooSmall, kInfeasible).
constexpr const char* kTerminations[] = {"converged", "maximum rounds", "trust region too small",
                                         "infeasible"};

const char* to_string(TrustRegionTermination t) {
  return name_of(t, kTerminations, "infeasible");
}

bool TrustRegionOptions::IsValid(std::string* why) const {
  if (max_rounds < 1 || max_rounds > 100) return invalid(why, "max_rounds must be in [1, 100]");
  if (!(min_radius > 0 && min_radius <= initial_radius && initial_radius <= max_radius &&
        max_radius <= 1))
    return invalid(why, "radii must satisfy 0 < min_radius <= initial_radius <= max_radius <= 1");
  if (!(shrink_factor > 0 && shrink_factor < 1))
    return invalid(why, "shrink_factor must be in (0, 1)");
  if (!(expand_factor >= 1)) return invalid(why, "expand_factor must be >= 1");
  if (!(accept_ratio >= 0 && accept_ratio <= poor_ratio && poor_ratio < good_ratio &&
        good_ratio <= 1))
    return invalid(why, "ratios must satisfy 0 <= accept_ratio <= poor_ratio < good_ratio <= 1");
  if (!(improvement_tolerance > 0)) return invalid(why, "improvement_tolerance must be > 0");
  std::string o;
  if (!optimizer.IsValid(&o)) return invalid(why, "optimizer: " + o);
  return true;
}

std::string TrustRegionSummary::BriefReport() const {
  std::ostringstream os;
  os << "trust region: " << to_string(termination) << " after " << rounds.size() << " rounds, "
     << truth_evaluations << " truth runs, " << refits << " refits; objective (truth) " << objective
     << (feasible ? ", feasible" : ", infeasible");
  return os.str();
}

std::string TrustRegionSummary::FullReport() const {
  std::ostringstream os;
  os << BriefReport() << "\n";
  for (const auto& r : rounds) {
    os << "  round " << r.round << ": centre (";
    for (std::size_t j = 0; j < r.centre.size(); ++j) os << (j ? ", " : "") << r.centre[j];
    os << "), candidate (";
    for (std::size_t j = 0; j < r.candidate.size(); ++j) os << (j ? ", " : "") << r.candidate[j];
    os << "), radius " << r.radius << ", surrogate " << to_string(r.surrogate_optimizer)
       << ", predicted " << r.predicted_centre << " -> " << r.predicted_candidate;
    if (r.truth_evaluated)
      os << ", truth " << r.truth_centre << " -> " << r.truth_candidate << ", ratio " << r.ratio
         << (r.truth_feasible ? "" : ", truth infeasible")
         << (r.truth_inside_interval ? ", inside interval" : ", outside interval")
         << (r.refitted ? ", refitted" : "") << (r.accepted ? ", accepted" : ", rejected");
    if (!r.note.empty()) os << " (" << r.note << ")";
    os << "\n";
  }
  return os.str();
}

TrustRegionSummary manage_model(const ManagedProblem& problem, Surrogate& surrogate,
                                TruthModel& truth, const TrustRegionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("trust region options: " + why);
  if (!problem.objective.value) throw InputError("trust region: the objective has no function");
  const std::size_t n_out = surrogate.output_names().size();

  // The full design vector at the start.
  std::vector<double> centre;
  for (const auto& v : problem.variables)
    centre.push_back(v.fixed ? *v.fixed : v.start ? *v.start : 0.5 * (v.lower + v.upper));

  TrustRegionSummary summary;
  auto run_truth = [&](const std::vector<double>& x) {
    TruthResult t = truth.evaluate(x);
    ++summary.truth_evaluations;
    if (t.value.size() != n_out || t.standard_error.size() != n_out)
      throw InputError("trust region: the truth model returned " + std::to_string(t.value.size()) +
                       " outputs, the surrogate has " + std::to_string(n_out));
    for (std::size_t i = 0; i < n_out; ++i)
      if (!std::isfinite(t.value[i]) || !(t.standard_error[i] >= 0))
        throw InstabilityError("trust region: the truth's output '" + surrogate.output_names()[i] +
                               "' is not finite");
    return t;
  };
  // Does the truth lie within the surrogate's interval (widened by its own 1.96 s.e.)?
  auto outside = [&](const std::vector<double>& x, const TruthResult& t) {
    const ModelOutputs y = surrogate.predict(x);
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n_out; ++i) {
      const double w = kZ95 * t.standard_error[i];
      if (t.value[i] < y.lower95[i] - w || t.value[i] > y.upper95[i] + w)
        names.push_back(surrogate.output_names()[i]);
    }
    return names;
  };

  TruthResult centre_truth = run_truth(centre);
  double centre_f = problem.objective.value(centre, truth_as_outputs(centre_truth));
  bool centre_feasible = max_scaled_constraint(problem, centre, truth_as_outputs(centre_truth)) <=
                         options.optimizer.feasibility_tolerance;
  bool centre_consistent = true;
  bool centre_in_training = false;
  if (!outside(centre, centre_truth).empty()) {
    surrogate.add_training_point(centre, centre_truth);
    surrogate.refit();
    ++summary.refits;
    centre_in_training = true;
    centre_consistent = outside(centre, centre_truth).empty();
  }

  double radius = options.initial_radius;
  summary.termination = TrustRegionTermination::kMaxRounds;
  for (int round = 1; round <= options.max_rounds; ++round) {
    TrustRegionRound rr;
    rr.round = round;
    rr.radius = radius;
    rr.centre = centre;
    // The surrogate problem within the region.
    OptimizationProblem sp;
    for (std::size_t j = 0; j < problem.variables.size(); ++j) {
      DesignVariable v = problem.variables[j];
      if (!v.fixed) {
        const double half = radius * (v.upper - v.lower);
        v.lower = std::max(v.lower, centre[j] - half);
        v.upper = std::min(v.upper, centre[j] + half);
        v.start = centre[j];
      }
      sp.variables.push_back(v);
    }
    auto wrap = [&surrogate](const OutputFunction& f) {
      NamedFunction nf;
      nf.name = f.name;
      nf.unit = f.unit;
      nf.scale = f.scale;
      nf.value = [&surrogate, fn = f.value](const std::vector<double>& x) {
        return fn(x, surrogate.predict(x));
      };
      return nf;
    };
    sp.objective = wrap(problem.objective);
    for (const auto& c : problem.constraints) sp.constraints.push_back(wrap(c));
    const OptimizerSummary os = minimize(sp, options.optimizer);
    rr.surrogate_optimizer = os.termination;
    rr.candidate = os.x;
    rr.predicted_centre = sp.objective.value(centre);
    rr.predicted_candidate = os.objective;
    rr.predicted_improvement = rr.predicted_centre - rr.predicted_candidate;
    rr.truth_centre = centre_f;
    if (!os.feasible) {
      rr.note = "the surrogate has no feasible point in the region";
      summary.rounds.push_back(rr);
      if (radius >= options.max_radius) {
        summary.termination = TrustRegionTermination::kInfeasible;
        break;
      }
      radius = std::min(options.max_radius, radius * options.expand_factor);
      continue;
    }
    if (centre_feasible && centre_consistent &&
        rr.predicted_improvement <= options.improvement_tolerance * problem.objective.scale) {
      if (!centre_in_training) {
        // The surrogate sees no improvement, but its interval at the centre may be what holds
        // the design there (a constraint on the upper bound): the truth run at the centre, kept
        // so far because it lay inside the interval, joins the training set before the loop may
        // stop on it.
        surrogate.add_training_point(centre, centre_truth);
        surrogate.refit();
        ++summary.refits;
        centre_in_training = true;
        centre_consistent = outside(centre, centre_truth).empty();
        rr.refitted = true;
        rr.note = "no predicted improvement: the centre's truth joined the training set";
        summary.rounds.push_back(rr);
        continue;
      }
      rr.note = "no predicted improvement, the centre's truth in the training set";
      summary.rounds.push_back(rr);
      summary.termination = TrustRegionTermination::kConverged;
      break;
    }
    // The truth at the surrogate's optimum.
    const TruthResult t = run_truth(rr.candidate);
    rr.truth_evaluated = true;
    const ModelOutputs ty = truth_as_outputs(t);
    rr.truth_candidate = problem.objective.value(rr.candidate, ty);
    rr.truth_feasible =
        max_scaled_constraint(problem, rr.candidate, ty) <= options.optimizer.feasibility_tolerance;
    rr.actual_improvement = centre_f - rr.truth_candidate;
    if (!centre_feasible && rr.truth_feasible) {
      rr.ratio = 1;  // a feasible truth point is progress from an infeasible centre
    } else if (!rr.truth_feasible) {
      rr.ratio = -INFINITY;
    } else {
      const double pred = std::max(rr.predicted_improvement, 1e-300);
      rr.ratio = rr.actual_improvement / pred;
    }
    rr.outputs_outside = outside(rr.candidate, t);
    rr.truth_inside_interval = rr.outputs_outside.empty();
    // A truth point the surrogate called feasible but is not joins the training set too: the
    // surrogate would propose it again.
    const bool add =
        !rr.truth_inside_interval || !rr.truth_feasible || options.add_every_truth_point;
    if (add) {
      surrogate.add_training_point(rr.candidate, t);
      surrogate.refit();
      rr.refitted = true;
      ++summary.refits;
    }
    rr.accepted = rr.truth_feasible && rr.ratio >= options.accept_ratio;
    // Step length relative to the region: on its edge when close to 1.
    double step = 0;
    for (std::size_t j = 0; j < problem.variables.size(); ++j) {
      const auto& v = problem.variables[j];
      if (v.fixed) continue;
      step = std::max(step, std::abs(rr.candidate[j] - centre[j]) / (radius * (v.upper - v.lower)));
    }
    if (rr.accepted) {
      centre = rr.candidate;
      centre_truth = t;
      centre_f = rr.truth_candidate;
      centre_feasible = true;
      centre_in_training = add;
    }
    // After a refit the surrogate may now hold the truth at the centre.
    centre_consistent = outside(centre, centre_truth).empty();
    if (rr.ratio < options.poor_ratio)
      radius *= options.shrink_factor;
    else if (rr.ratio > options.good_ratio && step > 0.99)
      radius = std::min(options.max_radius, radius * options.expand_factor);
    summary.rounds.push_back(rr);
    if (radius < options.min_radius) {
      summary.termination = TrustRegionTermination::kRadiusTooSmall;
      break;
    }
  }
  summary.x = centre;
  summary.truth = centre_truth;
  summary.objective = centre_f;
  summary.feasible = centre_feasible;
  return summary;
}

}  // namespace beltlab::designer
