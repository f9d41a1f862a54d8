#include "rom_reports.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "multi_fidelity.hpp"
#include "output_baselines.hpp"

namespace beltlab::rom {

namespace {

using Clock = std::chrono::steady_clock;

/// RMS and largest relative error of predictions against observations (observations > 0).
struct RelativeErrors {
  double rms = 0, max = 0;
  int n = 0;
  void add(double predicted, double observed) {
    const double e = std::abs(predicted - observed) / observed;
    rms += e * e;
    max = std::max(max, e);
    ++n;
  }
  toml::table table() const {
    return toml::table{{"rms_relative_error", n > 0 ? std::sqrt(rms / n) : 0.0},
                       {"max_relative_error", max},
                       {"n", n}};
  }
};

bool usable(const TrainingRun& r) {
  return !r.failed && r.balanced;
}

/// The reference's usable held-out runs.
std::vector<const TrainingRun*> heldout_of(const TrainingRuns& runs) {
  std::vector<const TrainingRun*> out;
  for (const auto& r : runs.runs)
    if (r.kind == "heldout" && usable(r)) out.push_back(&r);
  return out;
}

const TrainingRun* at_point(const TrainingRuns& runs, const std::vector<double>& x) {
  for (const auto& r : runs.runs)
    if (r.kind == "heldout" && usable(r) && r.x == x) return &r;
  return nullptr;
}

double mean_wall_time(const TrainingRuns& runs, const char* kind) {
  double s = 0;
  int n = 0;
  for (const auto& r : runs.runs)
    if (r.kind == kind && !r.failed) s += r.wall_time_s, ++n;
  return n > 0 ? s / n : 0.0;
}

/// Seconds per call of f, over enough calls to last about 0.2 s.
template <class F>
double seconds_per_call(const F& f) {
  long long calls = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < 0.2) {
    for (int i = 0; i < 100; ++i) f();
    calls += 100;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return elapsed / static_cast<double>(calls);
}

/// The output's held-out errors of a fitted model as a table.
toml::table heldout_errors(const ReducedModel& m) {
  toml::table t;
  for (const auto& om : m.outputs())
    t.insert(om.output.name,
             toml::table{{"heldout_rms_relative_error", om.validation.heldout_rms_relative_error},
                         {"heldout_max_relative_error", om.validation.heldout_max_relative_error},
                         {"cv_rms_relative_error", om.validation.cv_rms_relative_error},
                         {"training_runs", om.validation.training_runs}});
  return t;
}

}  // namespace

toml::table error_vs_time(const FidelityLevel& reference, const std::vector<FidelityLevel>& levels,
                          const ReducedModel& model) {
  const auto designs = heldout_of(reference.runs);
  if (designs.empty())
    throw InputError("the reference '" + reference.name + "' holds no usable held-out runs");
  if (reference.runs.variables != model.variables())
    throw InputError("the reference's variables are not the reduced model's");
  std::vector<std::string> names;
  for (const auto& om : model.outputs()) names.push_back(om.output.name);
  const auto truth = [&](const TrainingRun& r, const std::string& name) {
    return r.value[reference.runs.output_column(name)];
  };
  toml::array rows;
  // The analytic baselines and the reduced model at the reference's designs.
  {
    std::vector<RelativeErrors> base(names.size()), rom(names.size());
    for (const TrainingRun* r : designs) {
      const auto b = baseline_values(model.design_at(r->x));
      const auto p = model.predict(r->x);
      for (size_t j = 0; j < names.size(); ++j) {
        const double t = truth(*r, names[j]);
        if (!(std::isfinite(t) && t > 0)) continue;
        base[j].add(b[static_cast<int>(model.outputs()[j].output.baseline)], t);
        rom[j].add(p[j].value, t);
      }
    }
    const std::vector<double> x0 = designs.front()->x;
    const double t_base = seconds_per_call([&] { (void)baseline_values(model.design_at(x0)); });
    const double t_rom = seconds_per_call([&] { (void)model.predict(x0); });
    for (auto [name, errors, t] : {std::tuple{"analytic baselines", &base, t_base},
                                   std::tuple{"reduced model", &rom, t_rom}}) {
      toml::table outs;
      for (size_t j = 0; j < names.size(); ++j) outs.insert(names[j], (*errors)[j].table());
      rows.push_back(toml::table{
          {"level", name}, {"wall_time_per_evaluation_s", t}, {"outputs", std::move(outs)}});
    }
  }
  // The full model's levels: their held-out runs at the same designs.
  for (const auto& level : levels) {
    std::vector<RelativeErrors> e(names.size());
    for (const TrainingRun* r : designs) {
      const TrainingRun* at = at_point(level.runs, r->x);
      if (!at) continue;
      for (size_t j = 0; j < names.size(); ++j) {
        size_t col = 0;
        try {
          col = level.runs.output_column(names[j]);
        } catch (const InputError&) {
          continue;
        }
        const double t = truth(*r, names[j]), v = at->value[col];
        if (std::isfinite(t) && t > 0 && std::isfinite(v)) e[j].add(v, t);
      }
    }
    toml::table outs;
    for (size_t j = 0; j < names.size(); ++j) outs.insert(names[j], e[j].table());
    rows.push_back(
        toml::table{{"level", level.name},
                    {"wall_time_per_evaluation_s", mean_wall_time(level.runs, "heldout")},
                    {"outputs", std::move(outs)}});
  }
  // The reference itself: its time, and its own window noise as its error floor.
  {
    toml::table outs;
    for (size_t j = 0; j < names.size(); ++j) {
      const size_t col = reference.runs.output_column(names[j]);
      double s = 0;
      int n = 0;
      for (const TrainingRun* r : designs) {
        const double v = r->value[col], se = r->std_error[col];
        if (std::isfinite(v) && v > 0 && std::isfinite(se)) s += (se / v) * (se / v), ++n;
      }
      outs.insert(names[j], toml::table{{"rms_relative_std_error", n > 0 ? std::sqrt(s / n) : 0.0},
                                        {"n", n}});
    }
    rows.push_back(
        toml::table{{"level", reference.name + " (reference)"},
                    {"wall_time_per_evaluation_s", mean_wall_time(reference.runs, "heldout")},
                    {"outputs", std::move(outs)}});
  }
  return toml::table{{"reference", reference.name},
                     {"designs", static_cast<int64_t>(designs.size())},
                     {"levels", std::move(rows)}};
}

toml::table learning_curve(const TrainingRuns& runs, const std::vector<int>& sizes,
                           int adaptive_base, int adaptive_step,
                           const ReducedModelOptions& options) {
  toml::array space_filling, adaptive;
  for (int k : sizes) {
    ReducedModelOptions o = options;
    o.training_runs_limit = k;
    o.adaptive_runs_limit = 0;
    try {
      const ReducedModel m = ReducedModel::fit(runs, o);
      space_filling.push_back(toml::table{{"runs", k}, {"outputs", heldout_errors(m)}});
    } catch (const InputError&) {
      // Too few usable runs at this size: no point on the curve.
    }
  }
  int adaptive_runs = 0;
  for (const auto& r : runs.runs) adaptive_runs += r.kind == "adaptive" ? 1 : 0;
  if (adaptive_base > 0 && adaptive_runs > 0)
    for (int j = 0; j <= adaptive_runs; j += std::max(1, adaptive_step)) {
      ReducedModelOptions o = options;
      o.training_runs_limit = adaptive_base;
      o.adaptive_runs_limit = j;
      const ReducedModel m = ReducedModel::fit(runs, o);
      adaptive.push_back(toml::table{
          {"runs", adaptive_base + j}, {"adaptive_runs", j}, {"outputs", heldout_errors(m)}});
    }
  return toml::table{{"space_filling", std::move(space_filling)},
                     {"adaptive", std::move(adaptive)},
                     {"adaptive_base", adaptive_base}};
}

toml::table multi_fidelity(const TrainingRuns& fine, const TrainingRuns& coarse,
                           const std::vector<int>& budgets, const ReducedModelOptions& options) {
  if (fine.variables != coarse.variables || fine.variable_min != coarse.variable_min ||
      fine.variable_max != coarse.variable_max)
    throw InputError("the fine and coarse training files are over other variables or ranges");
  const double c_fine = mean_wall_time(fine, "train"), c_coarse = mean_wall_time(coarse, "train");
  if (!(c_fine > 0 && c_coarse > 0))
    throw InputError("the training files hold no finished training runs (no run time)");
  const ReducedModel frame = ReducedModel::frame_of(fine);
  const size_t d = frame.variables().size();
  // The usable runs of a kind, in index order, and the first n training ones.
  const auto runs_of = [](const TrainingRuns& t, const char* kind, int limit) {
    std::vector<const TrainingRun*> out;
    int seen = 0;
    for (const auto& r : t.runs) {
      if (r.kind != kind) continue;
      if (limit >= 0 && seen++ >= limit) break;
      if (usable(r)) out.push_back(&r);
    }
    return out;
  };
  // Log(value / baseline) training data of one output from a set of runs.
  const auto data_of = [&](const TrainingRuns& t, const std::vector<const TrainingRun*>& set,
                           const ModelledOutput& out, std::vector<double>* baselines,
                           std::vector<double>* observed) {
    const size_t col = t.output_column(out.name);
    std::vector<Eigen::VectorXd> xs;
    std::vector<double> ys, ns;
    for (const TrainingRun* r : set) {
      const double v = r->value[col], se = r->std_error[col];
      const double b = baseline_values(frame.design_at(r->x))[static_cast<int>(out.baseline)];
      if (!(std::isfinite(v) && v > 0 && b > 0)) continue;
      xs.push_back(frame.unit_point(r->x));
      ys.push_back(std::log(v / b));
      ns.push_back(std::isfinite(se) ? (se / v) * (se / v) : 0.0);
      if (baselines) baselines->push_back(b);
      if (observed) observed->push_back(v);
    }
    TrainingData data;
    data.x.resize(static_cast<Eigen::Index>(xs.size()), static_cast<Eigen::Index>(d));
    data.y.resize(static_cast<Eigen::Index>(ys.size()));
    data.noise_variance.resize(static_cast<Eigen::Index>(ns.size()));
    for (size_t i = 0; i < xs.size(); ++i) {
      data.x.row(static_cast<Eigen::Index>(i)) = xs[i].transpose();
      data.y[static_cast<Eigen::Index>(i)] = ys[i];
      data.noise_variance[static_cast<Eigen::Index>(i)] = ns[i];
    }
    data.scaling = UnitCubeScaling::identity(static_cast<int>(d));
    return data;
  };
  const auto test_runs = runs_of(fine, "heldout", -1);
  toml::array rows;
  for (int budget : budgets) {
    ReducedModelOptions o = options;
    o.training_runs_limit = budget;
    o.adaptive_runs_limit = 0;
    toml::table fine_only, co;
    try {
      fine_only = heldout_errors(ReducedModel::fit(fine, o));
    } catch (const InputError&) {
      continue;  // too few fine runs for this budget
    }
    const int k_fine = budget / 2;
    const int k_coarse =
        static_cast<int>(std::floor((budget - k_fine) * c_fine / c_coarse)) + k_fine;
    const auto fine_set = runs_of(fine, "train", k_fine);
    const auto coarse_set = runs_of(coarse, "train", k_coarse);
    for (const ModelledOutput& out : modelled_outputs()) {
      try {
        const TrainingData cd = data_of(coarse, coarse_set, out, nullptr, nullptr);
        const TrainingData fd = data_of(fine, fine_set, out, nullptr, nullptr);
        if (cd.y.size() < static_cast<Eigen::Index>(d + 3) ||
            fd.y.size() < static_cast<Eigen::Index>(3))
          continue;
        CoKrigingOptions co_options;
        co_options.coarse = options.gp;
        co_options.difference = options.gp;
        co_options.difference.mean_basis = MeanBasis::kConstant;
        const CoKriging model = CoKriging::fit(cd, fd, co_options);
        std::vector<double> b, obs;
        const TrainingData td = data_of(fine, test_runs, out, &b, &obs);
        RelativeErrors e;
        for (Eigen::Index i = 0; i < td.x.rows(); ++i)
          e.add(b[static_cast<size_t>(i)] * std::exp(model.predict(td.x.row(i).transpose()).mean),
                obs[static_cast<size_t>(i)]);
        toml::table t = e.table();
        t.insert("scale_factor", model.scale_factor(Eigen::VectorXd::Constant(d, 0.5)));
        co.insert(out.name, std::move(t));
      } catch (const InputError&) {
      }
    }
    rows.push_back(
        toml::table{{"budget_fine_runs", budget},
                    {"budget_s", budget * c_fine},
                    {"fine_only", std::move(fine_only)},
                    {"multi_fidelity_fine_runs", static_cast<int64_t>(fine_set.size())},
                    {"multi_fidelity_coarse_runs", static_cast<int64_t>(coarse_set.size())},
                    {"multi_fidelity", std::move(co)}});
  }
  return toml::table{
      {"fine_run_s", c_fine}, {"coarse_run_s", c_coarse}, {"budgets", std::move(rows)}};
}

}  // namespace beltlab::rom
