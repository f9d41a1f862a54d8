#include "calibrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "core/enum_names.hpp"
#include "core/error.hpp"

namespace beltlab::calibration {

using sampling::latin_hypercube;

namespace {

double distance(const sampling::Point& a, const sampling::Point& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

}  // namespace

// In the order of CalibrationTermination (kConverged, kBudgetSpent, kNotReachable).
constexpr const char* kTerminations[] = {"converged", "budget_spent", "not_reachable"};

const char* termination_name(CalibrationTermination termination) {
  return name_of(termination, kTerminations, "unknown");
}

Calibrator::Calibrator(const CalibrationConfig& config, Simulator& simulator, RunStore& store,
                       CalibrationOptions options)
    : cfg_(config),
      sim_(simulator),
      store_(store),
      options_(std::move(options)),
      free_(config.free_parameters()),
      n_free_(static_cast<int>(free_.size())),
      n_targets_(static_cast<int>(config.targets.size())),
      replicates_(config.replicates),
      rng_(config.seed),
      mid_(n_free_, 0.5),
      surrogates_(n_targets_),
      noise_sd_(n_targets_, 0.0),
      sigma_(n_targets_),
      centre_(mid_) {
  if (std::string why; !cfg_.IsValid(&why)) throw InputError(cfg_.source.string() + ": " + why);
}

void Calibrator::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

std::vector<double> Calibrator::physical(const Point& x) const {
  std::vector<double> v(cfg_.parameters.size());
  for (size_t i = 0; i < cfg_.parameters.size(); ++i)
    v[i] = cfg_.parameters[i].fixed ? *cfg_.parameters[i].fixed : cfg_.parameters[i].lower;
  for (int k = 0; k < n_free_; ++k) {
    const auto& ps = cfg_.parameters[free_[k]];
    v[free_[k]] = ps.lower + x[k] * (ps.upper - ps.lower);
  }
  return v;
}

double Calibrator::span(int k) const {
  const auto& ps = cfg_.parameters[free_[k]];
  return ps.upper - ps.lower;
}

std::vector<std::vector<double>> Calibrator::run_points(const std::vector<Point>& points,
                                                        const std::string& phase, int round) {
  // Runs are stored and logged as they finish, in any order; everything else (counts,
  // observations, the store's order) follows the points in order, as when the runs are made
  // one after the other.
  struct Planned {
    int target, point, group;
    unsigned long long seed;
    std::string key;
    long long sequence;
    bool fresh;  // run by this batch (else reused from the store)
  };
  std::vector<Planned> plan;
  std::vector<std::vector<double>> parameters;  // per point, physical
  std::vector<RunRequest> requests;
  std::vector<size_t> planned_of;  // request -> its entry in plan
  std::set<std::string> requested;
  for (const auto& x : points) {
    if (runs_used_ + cfg_.runs_per_point() > cfg_.budget) break;
    parameters.push_back(physical(x));
    const int point = static_cast<int>(parameters.size()) - 1, group = groups_++;
    for (int r = 0; r < replicates_; ++r) {
      const unsigned long long seed = cfg_.seed * 1000 + r;
      for (int t = 0; t < n_targets_; ++t) {
        std::string key = sim_.key(t, parameters[point], seed);
        const bool fresh = !store_.find(key) && requested.insert(key).second;
        if (fresh) {
          planned_of.push_back(plan.size());
          requests.push_back({t, parameters[point], seed});
        }
        plan.push_back({t, point, group, seed, std::move(key), runs_used_++, fresh});
      }
    }
  }
  sim_.run_all(requests, [&](size_t j, const RunResult& result, std::exception_ptr error) {
    const Planned& planned = plan[planned_of[j]];
    const auto& values = parameters[planned.point];
    StoredRun stored;
    stored.target = cfg_.targets[planned.target].name;
    stored.key = planned.key;
    stored.phase = phase;
    stored.seed = planned.seed;
    stored.round = round;
    stored.params = values;
    stored.sequence = planned.sequence;
    std::ostringstream os;
    os << "DEM run " << planned.sequence + 1 << "/" << cfg_.budget << " (" << phase
       << "): " << stored.target << " = ";
    try {
      if (error) std::rethrow_exception(error);
      stored.value = result.value;
      stored.std_error = result.std_error;
      stored.wall_time_s = result.wall_time_s;
      os << result.value;
    } catch (const InstabilityError& e) {
      // An unstable run is stored as failed (NaN, not rerun on restart) and left out of the
      // fits; it still counts against the budget.
      stored.value = NAN;
      stored.std_error = NAN;
      stored.phase = phase + " (failed)";
      os << "FAILED (" << e.what() << ")";
    }
    store_.add(stored);
    os << " at";
    for (size_t i = 0; i < values.size(); ++i)
      os << " " << cfg_.parameters[i].name << "=" << values[i];
    os << " (" << stored.wall_time_s << " s)";
    log(os.str());
  });
  std::vector<std::vector<double>> means(parameters.size(), std::vector<double>(n_targets_, 0.0));
  for (const auto& planned : plan) {
    const StoredRun* s = store_.find(planned.key);
    dem_wall_time_s_ += s->wall_time_s;
    ++(planned.fresh ? runs_new_ : runs_reused_);
    auto& mean = means[planned.point];
    if (std::isnan(s->value)) {
      ++runs_failed_;
      mean[planned.target] = NAN;
      continue;
    }
    observations_.push_back({planned.target, points[planned.point], s->value, planned.group});
    mean[planned.target] += s->value / replicates_;
  }
  return means;
}

void Calibrator::fit_surrogates(const Point& centre, double radius) {
  for (int t = 0; t < n_targets_; ++t) {
    std::vector<std::vector<double>> x;
    std::vector<double> y, weight;
    std::vector<int> group;
    for (const auto& o : observations_)
      if (o.target == t) {
        x.push_back(o.x);
        y.push_back(o.value);
        const double d = distance(o.x, centre);
        weight.push_back(std::isfinite(radius)
                             ? std::max(1e-3, std::exp(-0.5 * d * d / (radius * radius)))
                             : 1.0);
        group.push_back(o.group);
      }
    const auto report = surrogates_[t].fit(n_free_, x, y, weight, group);
    if (!report.ok)
      throw InputError("targets." + cfg_.targets[t].name +
                       ": surrogate fit failed: " + report.message);
    noise_sd_[t] = report.noise_sd;
  }
}

void Calibrator::set_sigma(const Point& x) {
  for (int t = 0; t < n_targets_; ++t) {
    const double s = surrogates_[t].predict_sd(x);
    sigma_[t] = std::sqrt(cfg_.targets[t].uncertainty * cfg_.targets[t].uncertainty + s * s);
  }
}

WeightedProblem Calibrator::weighted_problem() const {
  WeightedProblem wp;
  for (int t = 0; t < n_targets_; ++t) {
    wp.models.push_back(&surrogates_[t]);
    wp.target.push_back(cfg_.targets[t].value);
  }
  wp.sigma = sigma_;
  wp.lower = Point(n_free_, 0.0);
  wp.upper = Point(n_free_, 1.0);
  return wp;
}

WeightedSolution Calibrator::optimise(const Point& start) {
  std::vector<Point> starts{start, mid_};
  // Also start from the three observed points closest to the targets.
  std::map<int, std::pair<Point, double>> chi;
  for (const auto& o : observations_) {
    auto& e = chi[o.group];
    e.first = o.x;
    const double d = (o.value - cfg_.targets[o.target].value) / cfg_.targets[o.target].uncertainty;
    e.second += d * d;
  }
  std::vector<std::pair<double, Point>> ranked;
  for (auto& [g, e] : chi) ranked.push_back({e.second, e.first});
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t k = 0; k < std::min<size_t>(3, ranked.size()); ++k)
    starts.push_back(ranked[k].second);
  set_sigma(start);
  const WeightedSolution first = solve_weighted(weighted_problem(), starts);
  set_sigma(first.x);  // once more with the surrogate error at the optimum
  starts.insert(starts.begin(), first.x);
  return solve_weighted(weighted_problem(), starts);
}

std::string Calibrator::unreachable(const WeightedSolution& optimum) const {
  // Not reachable: the optimum sits on a bound, a target stays more than 3 sigma off, and no
  // DEM run over the design came within 2 noise deviations of it.
  bool any_bound = false;
  for (int k = 0; k < n_free_; ++k) any_bound = any_bound || optimum.at_bound[k];
  std::string message;
  for (int t = 0; t < n_targets_; ++t) {
    const double residual = std::abs(optimum.residuals[t]);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& o : observations_)
      if (o.target == t) lo = std::min(lo, o.value), hi = std::max(hi, o.value);
    const auto& target = cfg_.targets[t];
    const double y = target.value, margin = 2 * noise_sd_[t] + target.uncertainty;
    if (residual > 3 && any_bound && (y > hi + margin || y < lo - margin)) {
      std::ostringstream os;
      os << "target " << target.name << " = " << y << " +- " << target.uncertainty
         << " is not reachable within the parameter bounds: "
         << "the DEM runs over the whole design gave " << lo << " ... " << hi
         << ", and the surrogate's closest value (at a bound) is "
         << surrogates_[t].predict(optimum.x) << "; widen the bounds or check the target";
      message += (message.empty() ? "" : "; ") + os.str();
    }
  }
  return message;
}

bool Calibrator::run_round(int round) {
  fit_surrogates(centre_, locality_radius_);
  optimum_ = optimise(centre_);
  CalibrationRound report;
  report.round = round;
  report.surrogate_locality_radius = std::isfinite(locality_radius_) ? locality_radius_ : -1.0;
  for (int t = 0; t < n_targets_; ++t)
    report.surrogate_fits.push_back(surrogates_[t].report().message);
  report.surrogate_optimum = physical(optimum_.x);
  report.surrogate_cost = optimum_.cost;
  if (const std::string why = unreachable(optimum_); !why.empty()) {
    termination_ = CalibrationTermination::kNotReachable;
    message_ += (message_.empty() ? "" : "; ") + why;
    report.outcome = "not reachable";
    rounds_.push_back(report);
    log(message_);
    return false;
  }
  const auto verified = run_points({optimum_.x}, "verify", round);
  if (verified.empty()) {
    report.outcome = "budget spent before verification";
    rounds_.push_back(report);
    return false;
  }
  const std::vector<double>& mean = verified[0];
  bool failed = false;
  for (int t = 0; t < n_targets_; ++t) failed = failed || std::isnan(mean[t]);
  if (failed) {
    report.outcome = "verification run failed (unstable DEM run); refining around it";
    rounds_.push_back(report);
    log("round " + std::to_string(round) + ": verification run failed");
  } else {
    bool met = true;
    double chi2 = 0;
    for (int t = 0; t < n_targets_; ++t) {
      const auto& target = cfg_.targets[t];
      const double tolerance = std::sqrt(target.uncertainty * target.uncertainty +
                                         noise_sd_[t] * noise_sd_[t] / replicates_);
      const double d = mean[t] - target.value;
      met = met && std::abs(d) <= tolerance;
      chi2 += d * d / (tolerance * tolerance);
    }
    report.verified_dem_mean = mean;
    report.met = met;
    rounds_.push_back(report);
    std::ostringstream os;
    os << "round " << round << ": verified, chi2 " << chi2 << (met ? " (targets met)" : "");
    log(os.str());
    last_ = Verified{optimum_.x, mean, chi2, met};
    if (!best_ || chi2 < best_->chi2) best_ = last_;
    if (met) {
      termination_ = CalibrationTermination::kConverged;
      return false;
    }
  }
  // Refine: more points in a shrinking box around the verified optimum, and a surrogate
  // weighted towards it.
  centre_ = optimum_.x;
  locality_radius_ =
      std::isfinite(locality_radius_) ? std::max(0.08, 0.6 * locality_radius_) : 0.35;
  Point lo(n_free_), hi(n_free_);
  for (int k = 0; k < n_free_; ++k) {
    lo[k] = std::max(0.0, centre_[k] - locality_radius_);
    hi[k] = std::min(1.0, centre_[k] + locality_radius_);
  }
  const auto refine = latin_hypercube(cfg_.refinement_points(), lo, hi, rng_);
  return run_points(refine, "refine", round).size() >= refine.size();
}

std::optional<TradeOff> Calibrator::trade_off(const Point& reported,
                                              const WeightedSolution& analysis,
                                              const std::vector<bool>& identifiable,
                                              std::vector<std::pair<double, double>>& ranges) {
  // When a direction is unconstrained, sweep the first free parameter that moves along it and
  // solve the others on the surrogate.
  if (analysis.full_rank || n_free_ < 2) return std::nullopt;
  int sweep = -1;
  for (int k = 0; k < n_free_ && sweep < 0; ++k)
    if (!identifiable[free_[k]]) sweep = k;
  if (sweep < 0) return std::nullopt;
  // The curve spans the box: global surrogates (every run, equal weights), and the surrogate
  // error evaluated at each point of the curve.
  fit_surrogates(reported, INFINITY);
  Point x = reported;
  const int steps = 21;
  std::vector<std::pair<double, WeightedSolution>> found;
  for (int direction : {-1, 1}) {
    x = reported;
    for (int j = 0; j < steps; ++j) {
      const double v = direction < 0
                           ? reported[sweep] * (1.0 - double(j) / (steps - 1))
                           : reported[sweep] + (1.0 - reported[sweep]) * double(j) / (steps - 1);
      if (direction > 0 && j == 0) continue;
      x[sweep] = v;
      Point start = mid_;
      start[sweep] = v;
      WeightedSolution s;
      for (int pass = 0; pass < 2; ++pass) {
        set_sigma(pass == 0 ? x : s.x);
        WeightedProblem held = weighted_problem();
        held.held.assign(n_free_, false);
        held.held[sweep] = true;
        s = solve_weighted(held, {x, start});
      }
      x = s.x;
      found.push_back({v, s});
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  TradeOff curve;
  curve.parameter = cfg_.parameters[free_[sweep]].name;
  for (const auto& [v, s] : found) {
    TradeOffPoint point;
    point.within_uncertainty = true;
    for (double r : s.residuals)
      point.within_uncertainty = point.within_uncertainty && std::abs(r) <= 1.0;
    point.parameters = physical(s.x);
    for (int t = 0; t < n_targets_; ++t) {
      point.surrogate.push_back(surrogates_[t].predict(s.x));
      point.surrogate_std_error.push_back(surrogates_[t].predict_sd(s.x));
    }
    if (point.within_uncertainty)
      for (size_t i = 0; i < point.parameters.size(); ++i) {
        ranges[i].first = std::min(ranges[i].first, point.parameters[i]);
        ranges[i].second = std::max(ranges[i].second, point.parameters[i]);
      }
    curve.points.push_back(std::move(point));
  }
  return curve;
}

void Calibrator::summarise(CalibrationSummary& out) {
  const Point reported =
      best_ ? (termination_ == CalibrationTermination::kConverged ? last_->x : best_->x)
            : optimum_.x;
  // Final surrogates with every run, local around the reported point; covariance there.
  if (!observations_.empty()) fit_surrogates(reported, locality_radius_);
  set_sigma(reported);
  const WeightedSolution analysis = analyse_weighted(weighted_problem(), reported);
  const auto values = physical(reported);

  std::vector<bool> identifiable(cfg_.parameters.size(), false);
  for (int k = 0; k < n_free_; ++k) {
    bool ok = analysis.covariance(k, k) >= 0 && std::sqrt(analysis.covariance(k, k)) < 0.25;
    for (int c = 0; c < analysis.null_space.cols(); ++c)
      ok = ok && std::abs(analysis.null_space(k, c)) < 0.1;
    identifiable[free_[k]] = ok;
  }
  std::vector<std::pair<double, double>> ranges(cfg_.parameters.size(), {INFINITY, -INFINITY});
  out.trade_off = trade_off(reported, analysis, identifiable, ranges);
  const bool converged = termination_ == CalibrationTermination::kConverged;

  for (size_t i = 0; i < cfg_.parameters.size(); ++i) {
    const auto& ps = cfg_.parameters[i];
    ParameterEstimate e;
    e.name = ps.name;
    e.value = values[i];
    e.lower = ps.lower;
    e.upper = ps.upper;
    e.fixed = static_cast<bool>(ps.fixed);
    e.identifiable = identifiable[i];
    const auto it = std::find(free_.begin(), free_.end(), static_cast<int>(i));
    if (it != free_.end()) {
      const int k = static_cast<int>(it - free_.begin());
      const double sd = std::sqrt(std::max(0.0, analysis.covariance(k, k))) * span(k);
      if (identifiable[i]) {
        e.std_error = sd;
      } else {
        if (analysis.full_rank) e.std_error = sd;
        if (out.trade_off && std::isfinite(ranges[i].first)) e.trade_off_range = ranges[i];
        e.note = analysis.full_rank
                     ? "weakly determined: its standard error exceeds a quarter of its bounds"
                     : "not determined by the targets: the value is one point of the trade-off "
                       "curve (see trade_off), not a unique answer";
      }
      e.at_bound = analysis.at_bound[k];
      // The covariance is that of the weighted fit at the reported point. Where a target is
      // not met there, the point is not a solution and the spread around it says nothing of
      // where the solution is: on the Hettler set-up's synthetic truth (docs/calibration.md) a
      // point 3.6-11 standard errors from the truth was reported so.
      if (!converged)
        e.caveat =
            "not every target is met at this point: the standard error is the weighted fit's "
            "spread around it, not a confidence interval for the solution";
    }
    out.parameters.push_back(std::move(e));
  }

  CovarianceSummary& cov = out.covariance;
  for (int k = 0; k < n_free_; ++k) cov.parameters.push_back(cfg_.parameters[free_[k]].name);
  cov.matrix.resize(n_free_, n_free_);
  for (int a = 0; a < n_free_; ++a)
    for (int b = 0; b < n_free_; ++b)
      cov.matrix(a, b) = analysis.covariance(a, b) * span(a) * span(b);
  cov.full_rank = analysis.full_rank;
  cov.rank = analysis.rank;
  cov.jacobian_singular_values = analysis.singular_values;
  cov.null_space = analysis.null_space;
  cov.message = analysis.covariance_message;

  const Verified* verified = nullptr;
  if (converged && last_)
    verified = &*last_;
  else if (best_)
    verified = &*best_;
  for (int t = 0; t < n_targets_; ++t) {
    const auto& ts = cfg_.targets[t];
    TargetOutcome o;
    o.name = ts.name;
    o.result = ts.result;
    o.scene = ts.scene.string();
    o.value = ts.value;
    o.uncertainty = ts.uncertainty;
    if (verified) {
      Verification v;
      v.dem_mean = verified->mean[t];
      v.dem_std_error = noise_sd_[t] / std::sqrt(double(replicates_));
      v.deviation = verified->mean[t] - ts.value;
      v.tolerance =
          std::sqrt(ts.uncertainty * ts.uncertainty + noise_sd_[t] * noise_sd_[t] / replicates_);
      v.met = std::abs(verified->mean[t] - ts.value) <= v.tolerance;
      o.verified = v;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& obs : observations_)
      if (obs.target == t) lo = std::min(lo, obs.value), hi = std::max(hi, obs.value);
    if (std::isfinite(lo)) {
      o.dem_range = std::make_pair(lo, hi);
      if (ts.value < lo - ts.uncertainty || ts.value > hi + ts.uncertainty) {
        std::ostringstream os;
        os << "target " << ts.name << " = " << ts.value << " lies outside every DEM run of this "
           << "calibration (" << lo << " ... " << hi << "): probably not reachable within the "
           << "parameter bounds with this test set-up";
        o.note = os.str();
        if (!converged) message_ += (message_.empty() ? "" : "; ") + os.str();
      }
    }
    o.replicates = replicates_;
    o.surrogate = surrogates_[t].predict(reported);
    o.surrogate_std_error = surrogates_[t].predict_sd(reported);
    o.dem_noise_sd = noise_sd_[t];
    out.targets.push_back(std::move(o));

    SurrogateSummary s;
    s.basis = basis_name(surrogates_[t].basis());
    s.coefficients = surrogates_[t].coefficients();
    for (int k = 0; k < n_free_; ++k)
      s.active.push_back(surrogates_[t].active().empty() || surrogates_[t].active()[k]);
    s.noise_sd = noise_sd_[t];
    s.fit = surrogates_[t].report().message;
    out.surrogates.push_back(std::move(s));
  }

  out.termination = termination_;
  if (converged)
    out.message = "every target met within its uncertainty (DEM verification)";
  else if (termination_ == CalibrationTermination::kBudgetSpent)
    out.message =
        "the DEM run budget was spent before every target was met; the best verified point is "
        "reported" +
        (message_.empty() ? std::string() : "; " + message_);
  else
    out.message = message_;
  out.rounds = rounds_;
  for (const auto& o : observations_) out.runs.push_back({o.target, physical(o.x), o.value});
  out.dem_runs = runs_used_;
  out.dem_runs_new = runs_new_;
  out.dem_runs_reused = runs_reused_;
  out.dem_runs_failed = runs_failed_;
  out.budget = cfg_.budget;
  out.dem_wall_time_s = dem_wall_time_s_;
}

CalibrationSummary Calibrator::run() {
  const auto start = std::chrono::steady_clock::now();
  run_points(latin_hypercube(cfg_.design_points(), Point(n_free_, 0.0), Point(n_free_, 1.0), rng_),
             "design", 0);
  for (int t = 0; t < n_targets_; ++t) {
    std::vector<bool> active(n_free_);
    for (int k = 0; k < n_free_; ++k) active[k] = sim_.affects(t, free_[k]);
    surrogates_[t].set_active(active);
  }
  for (int round = 1; round <= cfg_.max_rounds; ++round)
    if (!run_round(round)) break;
  CalibrationSummary summary;
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summarise(summary);
  return summary;
}

CalibrationSummary calibrate(const CalibrationConfig& config, Simulator& simulator, RunStore& store,
                             const CalibrationOptions& options) {
  return Calibrator(config, simulator, store, options).run();
}

}  // namespace beltlab::calibration
