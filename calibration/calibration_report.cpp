#include "calibration_report.hpp"
#include "fullmodel/io/toml_arrays.hpp"

namespace beltlab::calibration {

namespace {

toml::array pair_of(const std::pair<double, double>& p) {
  return io::number_array({p.first, p.second});
}

/// {name: value} over the parameters (or targets) of `names`.
template <class Names>
toml::table named(const Names& items, const std::vector<double>& values) {
  toml::table t;
  for (size_t i = 0; i < values.size(); ++i) t.insert(items[i].name, values[i]);
  return t;
}

toml::table parameter_table(const ParameterEstimate& e) {
  toml::table pt;
  pt.insert("value", e.value);
  pt.insert("bounds", io::number_array({e.lower, e.upper}));
  pt.insert("fixed", e.fixed);
  if (!e.fixed) {
    if (e.std_error) pt.insert("std_error", *e.std_error);
    if (e.trade_off_range) pt.insert("trade_off_range", pair_of(*e.trade_off_range));
    if (!e.note.empty()) pt.insert("note", e.note);
    pt.insert("at_bound", e.at_bound);
    if (!e.caveat.empty()) pt.insert("caveat", e.caveat);
  }
  pt.insert("identifiable", e.identifiable);
  return pt;
}

toml::table covariance_table(const CovarianceSummary& c) {
  const auto n = static_cast<Eigen::Index>(c.parameters.size());
  toml::table cov;
  toml::array names, matrix, singular, null_space;
  for (const auto& p : c.parameters) names.push_back(p);
  for (Eigen::Index a = 0; a < n; ++a) {
    toml::array row;
    for (Eigen::Index b = 0; b < n; ++b) row.push_back(c.matrix(a, b));
    matrix.push_back(row);
  }
  for (Eigen::Index k = 0; k < c.jacobian_singular_values.size(); ++k)
    singular.push_back(c.jacobian_singular_values[k]);
  for (Eigen::Index col = 0; col < c.null_space.cols(); ++col) {
    toml::array column;
    for (Eigen::Index k = 0; k < n; ++k) column.push_back(c.null_space(k, col));
    null_space.push_back(column);
  }
  cov.insert("parameters", names);
  cov.insert("matrix", matrix);
  cov.insert("full_rank", c.full_rank);
  cov.insert("rank", c.rank);
  cov.insert("jacobian_singular_values", singular);
  cov.insert("null_space", null_space);
  cov.insert("message", c.message);
  cov.insert("note",
             "covariance of the free parameters (physical units) of the weighted least-squares "
             "problem on the surrogates, sigma_t^2 = measurement uncertainty^2 + surrogate "
             "prediction variance, from ceres::Covariance");
  return cov;
}

toml::table achieved_table(const TargetOutcome& o) {
  toml::table at;
  if (o.verified) {
    at.insert("dem_mean", o.verified->dem_mean);
    at.insert("dem_std_error", o.verified->dem_std_error);
    at.insert("deviation", o.verified->deviation);
    at.insert("met", o.verified->met);
    at.insert("tolerance", o.verified->tolerance);
  }
  if (o.dem_range) at.insert("dem_range", pair_of(*o.dem_range));
  if (!o.note.empty()) at.insert("note", o.note);
  at.insert("replicates", o.replicates);
  at.insert("surrogate", o.surrogate);
  at.insert("surrogate_std_error", o.surrogate_std_error);
  at.insert("dem_noise_sd", o.dem_noise_sd);
  return at;
}

toml::table round_table(const CalibrationRound& r, const CalibrationSummary& s) {
  toml::table rt;
  rt.insert("round", r.round);
  rt.insert("surrogate_locality_radius", r.surrogate_locality_radius);
  toml::table fits;
  for (size_t t = 0; t < r.surrogate_fits.size(); ++t)
    fits.insert(s.targets[t].name, r.surrogate_fits[t]);
  rt.insert("surrogates", fits);
  rt.insert("surrogate_optimum", named(s.parameters, r.surrogate_optimum));
  rt.insert("surrogate_cost", r.surrogate_cost);
  if (!r.outcome.empty()) rt.insert("outcome", r.outcome);
  if (!r.verified_dem_mean.empty()) {
    rt.insert("verified_dem_mean", named(s.targets, r.verified_dem_mean));
    rt.insert("met", r.met);
  }
  return rt;
}

toml::table trade_off_table(const TradeOff& curve, const CalibrationSummary& s) {
  toml::array points;
  for (const auto& p : curve.points) {
    toml::table pt = named(s.parameters, p.parameters);
    pt.insert("surrogate", named(s.targets, p.surrogate));
    pt.insert("surrogate_std_error", named(s.targets, p.surrogate_std_error));
    pt.insert("within_uncertainty", p.within_uncertainty);
    points.push_back(pt);
  }
  toml::table trade;
  trade.insert("parameter", curve.parameter);
  trade.insert("note",
               "the targets do not pin every parameter: along this curve (the other free "
               "parameters solved on the surrogate for each value of '" +
                   curve.parameter +
                   "') the surrogate meets the targets equally well; points with "
                   "within_uncertainty = true meet every target within its combined "
                   "uncertainty. Fix one parameter (a direct measurement) or add a target (a "
                   "second repose test) to pin a single set.");
  trade.insert("points", points);
  return trade;
}

/// The surrogates for the plot script: coefficients over the free parameters normalised to
/// [0, 1].
toml::table surrogates_table(const CalibrationSummary& s) {
  toml::table by_target;
  for (size_t t = 0; t < s.surrogates.size(); ++t) {
    const SurrogateSummary& m = s.surrogates[t];
    toml::table st;
    st.insert("basis", m.basis);
    st.insert("coefficients", io::number_array(m.coefficients));
    toml::array active;
    for (bool a : m.active) active.push_back(a);
    st.insert("active", active);
    st.insert("noise_sd", m.noise_sd);
    st.insert("fit", m.fit);
    by_target.insert(s.targets[t].name, st);
  }
  toml::table doc;
  toml::array names, lower, upper;
  for (const auto& p : s.parameters)
    if (!p.fixed) {
      names.push_back(p.name);
      lower.push_back(p.lower);
      upper.push_back(p.upper);
    }
  doc.insert("parameters", names);
  doc.insert("lower", lower);
  doc.insert("upper", upper);
  doc.insert("terms",
             "x = (value - lower) / (upper - lower); terms 1, x_i, x_i^2 (unless linear), x_i x_j "
             "for i < j (quadratic), over the target's active parameters only");
  doc.insert("targets", by_target);
  return doc;
}

}  // namespace

toml::table calibration_report(const CalibrationSummary& s) {
  toml::table out;
  toml::table identifiable;
  for (const auto& e : s.parameters) {
    out.insert(e.name, parameter_table(e));
    identifiable.insert(e.name, e.identifiable);
  }
  out.insert("covariance", covariance_table(s.covariance));
  toml::table achieved, targets;
  for (const auto& o : s.targets) {
    achieved.insert(o.name, achieved_table(o));
    toml::table tt;
    tt.insert("value", o.value);
    tt.insert("uncertainty", o.uncertainty);
    tt.insert("result", o.result);
    tt.insert("scene", o.scene);
    targets.insert(o.name, tt);
  }
  out.insert("achieved", achieved);
  out.insert("targets", targets);
  out.insert("identifiable", identifiable);
  out.insert("status", termination_name(s.termination));
  out.insert("status_message", s.message);
  if (s.trade_off) out.insert("trade_off", trade_off_table(*s.trade_off, s));
  out.insert("dem_runs", s.dem_runs);
  out.insert("dem_runs_new", s.dem_runs_new);
  out.insert("dem_runs_reused", s.dem_runs_reused);
  out.insert("dem_runs_failed", s.dem_runs_failed);
  out.insert("budget", s.budget);
  out.insert("wall_time_s", s.wall_time_s);
  out.insert("dem_wall_time_s", s.dem_wall_time_s);
  toml::array rounds;
  for (const auto& r : s.rounds) rounds.push_back(round_table(r, s));
  out.insert("rounds", rounds);
  out.insert("surrogates", surrogates_table(s));
  // Every DEM run used, for plots.
  toml::array runs;
  for (const auto& r : s.runs) {
    toml::table rt = named(s.parameters, r.parameters);
    rt.insert("target", s.targets[r.target].name);
    rt.insert("value", r.value);
    runs.push_back(rt);
  }
  out.insert("runs", runs);
  return out;
}

}  // namespace beltlab::calibration
