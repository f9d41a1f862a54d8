#include "reduced_model.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <variant>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "core/normal_quantile.hpp"
#include "core/number_text.hpp"
#include "fullmodel/io/hdf5_datasets.hpp"
#include "fullmodel/io/isolated_reader.hpp"
#include "fullmodel/io/output_files.hpp"
#include "rom/gaussian_process_hdf5.hpp"
#include "rom/vector_exponential.hpp"

namespace beltlab::rom {

namespace fs = std::filesystem;
using namespace H5;

ReducedModelOptions::ReducedModelOptions() {
  gp.kernel = Kernel::kMatern52;
  gp.mean_basis = MeanBasis::kLinear;  // the power-law correction of the baseline
  gp.likelihood = Likelihood::kRestricted;
}

bool ReducedModelOptions::IsValid(std::string* why) const {
  if (folds < 2) {
    if (why) *why = "folds = " + std::to_string(folds) + ": allowed >= 2";
    return false;
  }
  if (gp.mean_basis == MeanBasis::kExplicit) {
    if (why) *why = "the GP's mean basis must be a built-in one (the correction is in u)";
    return false;
  }
  return gp.IsValid(why);
}

Eigen::VectorXd ReducedModel::unit_point(const std::vector<double>& x) const {
  if (x.size() != variables_.size())
    throw InputError("a design point of " + std::to_string(x.size()) + " values; the model has " +
                     std::to_string(variables_.size()) + " variables");
  Eigen::VectorXd u(static_cast<Eigen::Index>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) u[i] = unit_coordinate(i, x[i]);
  return u;
}

double ReducedModel::unit_coordinate(size_t i, double x) const {
  if (!std::isfinite(x)) throw InputError(variables_[i] + ": not a finite value");
  if (!log_[i]) return (x - min_[i]) / (max_[i] - min_[i]);
  if (!(x > 0)) throw InputError(variables_[i] + " = " + number_text(x) + ": allowed > 0");
  return (std::log(x) - log_min_[i]) / log_span_[i];
}

void ReducedModel::resolve_design() {
  log_min_.assign(min_.size(), 0.0);
  log_span_.assign(min_.size(), 0.0);
  for (size_t i = 0; i < min_.size(); ++i)
    if (log_[i]) {
      log_min_[i] = std::log(min_[i]);
      log_span_[i] = std::log(max_[i]) - log_min_[i];
    }
  base_design_ = conveyor::ConveyorDesign{};
  for (size_t i = 0; i < design_keys_.size(); ++i) {
    if (design_keys_[i] == kGravityKey)
      base_design_.operation.gravity_m_s2 = design_values_[i];
    else
      conveyor::set_design_value(base_design_, design_keys_[i], design_values_[i]);
  }
  variable_keys_.clear();
  for (const auto& v : variables_) variable_keys_.push_back(&conveyor::design_key(v));
  base_design_valid_ = base_design_.IsValid(nullptr);
}

conveyor::ConveyorDesign ReducedModel::design_at(const std::vector<double>& x) const {
  if (x.size() != variables_.size())
    throw InputError("a design point of " + std::to_string(x.size()) + " values; the model has " +
                     std::to_string(variables_.size()) + " variables");
  conveyor::ConveyorDesign d = base_design_;
  for (size_t i = 0; i < x.size(); ++i) variable_keys_[i]->value(d) = x[i];
  return d;
}

std::vector<double> ReducedModel::base_point() const {
  std::vector<double> x;
  for (size_t i = 0; i < variables_.size(); ++i) {
    double v = min_[i];
    for (size_t k = 0; k < design_keys_.size(); ++k)
      if (design_keys_[k] == variables_[i]) v = design_values_[k];
    x.push_back(v);
  }
  return x;
}

std::vector<std::string> ReducedModel::outside_training_range(const std::vector<double>& x) const {
  std::vector<std::string> out;
  for (size_t i = 0; i < x.size() && i < variables_.size(); ++i)
    if (x[i] < min_[i] || x[i] > max_[i])
      out.push_back(variables_[i] + " = " + number_text(x[i]) + " " + units_[i] +
                    " is outside the training range [" + number_text(min_[i]) + ", " +
                    number_text(max_[i]) + "]");
  return out;
}

size_t ReducedModel::output_index(const std::string& name) const {
  for (size_t j = 0; j < outputs_.size(); ++j)
    if (outputs_[j].output.name == name) return j;
  throw InputError("the reduced model has no output '" + name + "'; its outputs: " +
                   known_names(outputs_, [](const OutputModel& o) -> const std::string& {
                     return o.output.name;
                   }));
}

std::vector<double> ReducedModel::point_of(const conveyor::ConveyorDesign& design) const {
  conveyor::ConveyorDesign values = design;  // the members are reached by mutable reference
  std::vector<double> x;
  for (const conveyor::DesignKey* key : variable_keys_) x.push_back(key->value(values));
  return x;
}

std::vector<OutputPrediction> ReducedModel::predict(const std::vector<double>& x) const {
  return predict_design(design_at(x));
}

std::vector<OutputPrediction> ReducedModel::predict_design(
    const conveyor::ConveyorDesign& design) const {
  const Eigen::VectorXd u = unit_point(point_of(design));
  const std::vector<double> b = baseline_values(design);
  std::vector<OutputPrediction> out(outputs_.size());
  for (size_t j = 0; j < outputs_.size(); ++j) {
    const Prediction p = outputs_[j].gp.predict(u);
    OutputPrediction& o = out[j];
    o.baseline = b[static_cast<int>(outputs_[j].output.baseline)];
    o.log_sd = std::sqrt(p.observation_variance) * outputs_[j].validation.interval_scale;
    double log_value = p.mean;
    if (!fidelity_.empty()) {
      const OutputFidelityCorrection& c = fidelity_.outputs[j];
      log_value += c.log_factor;
      o.log_sd = std::sqrt(o.log_sd * o.log_sd + c.added_log_variance());
    }
    o.value = o.baseline * std::exp(log_value);
    // value * exp(-+1.96 sd): one exponential for both bounds.
    const double e = std::exp(kZ95 * o.log_sd);
    o.lower_95 = o.value / e;
    o.upper_95 = o.value * e;
  }
  return out;
}

ReducedModel::Batch ReducedModel::predict_batch(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  Batch out;
  predict_batch(x, &out);
  return out;
}

void ReducedModel::predict_batch(const Eigen::Ref<const Eigen::MatrixXd>& x, Batch* out) const {
  const Eigen::Index m = x.rows(), d = static_cast<Eigen::Index>(variables_.size());
  const Eigen::Index n_out = static_cast<Eigen::Index>(outputs_.size());
  if (x.cols() != d)
    throw InputError("design points of " + std::to_string(x.cols()) + " columns; the model has " +
                     std::to_string(d) + " variables");
  out->value.resize(m, n_out);
  out->lower_95.resize(m, n_out);
  out->upper_95.resize(m, n_out);
  // Block by block, so that the unit points, the baselines and the GPs' kernel matrices of a
  // block stay in cache and nothing is allocated per design.
  constexpr Eigen::Index kRows = GaussianProcess::kBlockRows;
  Eigen::MatrixXd u(kRows, d), base(kRows, n_out);
  Eigen::ArrayXd mean(kRows), variance(kRows), spread(kRows);
  GaussianProcess::BlockWorkspace w;
  BaselineValues bv;
  for (Eigen::Index b0 = 0; b0 < m; b0 += kRows) {
    const Eigen::Index rows = std::min(kRows, m - b0);
    for (Eigen::Index i = 0; i < rows; ++i) {
      conveyor::ConveyorDesign design = base_design_;
      for (Eigen::Index k = 0; k < d; ++k) {
        u(i, k) = unit_coordinate(static_cast<size_t>(k), x(b0 + i, k));
        variable_keys_[k]->value(design) = x(b0 + i, k);
      }
      if (base_design_valid_)
        baseline_values(design, variable_keys_, bv);
      else
        baseline_values(design, bv);
      for (Eigen::Index j = 0; j < n_out; ++j)
        base(i, j) = bv[static_cast<int>(outputs_[j].output.baseline)];
    }
    for (Eigen::Index j = 0; j < n_out; ++j) {
      const OutputModel& o = outputs_[j];
      o.gp.predict_block(u.topRows(rows), w, mean.head(rows).matrix(),
                         variance.head(rows).matrix());
      const double nugget = o.gp.state().hyperparameters.nugget_variance;
      auto value = out->value.col(j).segment(b0, rows).array();
      // As in predict_design: the bounds are value * exp(-+1.96 sd), sd of log(value); the
      // exponentials the division-free ones of the kernel (vector_exponential.hpp).
      auto e = spread.head(rows);
      auto log_value = mean.head(rows);
      if (fidelity_.empty()) {
        e = kZ95 * ((variance.head(rows) + nugget).sqrt() * o.validation.interval_scale);
      } else {
        const OutputFidelityCorrection& c = fidelity_.outputs[j];
        log_value += c.log_factor;
        const double scale2 = o.validation.interval_scale * o.validation.interval_scale;
        e = kZ95 * ((variance.head(rows) + nugget) * scale2 + c.added_log_variance()).sqrt();
      }
      exp_in_place(log_value.data(), rows);
      exp_in_place(e.data(), rows);
      value = base.col(j).head(rows).array() * log_value;
      out->upper_95.col(j).segment(b0, rows).array() = value * e;
      out->lower_95.col(j).segment(b0, rows).array() = value / e;
    }
  }
}

void ReducedModel::set_fidelity_correction(FidelityCorrection correction) {
  if (!correction.empty() && correction.outputs.size() != outputs_.size())
    throw InputError("a fidelity correction of " + std::to_string(correction.outputs.size()) +
                     " outputs for a reduced model of " + std::to_string(outputs_.size()));
  fidelity_ = std::move(correction);
}

std::string ReducedModel::fidelity_description() const {
  return fidelity_.empty()
             ? "the training plan's (" + plan_name_ + ")"
             : "plan " + fidelity_.plan_name + "'s (corrected from " + plan_name_ + ")";
}

ReducedModel ReducedModel::frame_of(const TrainingRuns& runs) {
  ReducedModel m;
  m.plan_name_ = runs.plan_name;
  m.plan_fingerprint_ = runs.plan_fingerprint;
  m.plan_text_ = runs.plan_text;
  m.variables_ = runs.variables;
  m.units_ = runs.variable_units;
  m.min_ = runs.variable_min;
  m.max_ = runs.variable_max;
  m.log_ = runs.variable_log;
  m.design_keys_ = runs.design_keys;
  m.design_values_ = runs.design_values;
  m.resolve_design();
  return m;
}

ReducedModel ReducedModel::fit(const TrainingRuns& runs, const ReducedModelOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("fit options: " + why);
  ReducedModel m = frame_of(runs);
  const size_t d = m.variables_.size();

  // The runs a fit may use: finished, balanced (unless asked otherwise).
  std::vector<const TrainingRun*> train, heldout;
  int train_kind_seen = 0, adaptive_seen = 0;
  for (const auto& r : runs.runs) {
    // The first training_runs_limit runs of the plan's design count, used or not: the limit is
    // a prefix of the space-filling sequence; the same for the adaptive runs.
    if (r.kind == "train" && options.training_runs_limit > 0 &&
        train_kind_seen++ >= options.training_runs_limit)
      continue;
    if (r.kind == "adaptive" && options.adaptive_runs_limit >= 0 &&
        adaptive_seen++ >= options.adaptive_runs_limit)
      continue;
    if (r.failed || (!r.balanced && !options.include_unbalanced)) continue;
    (r.kind == "heldout" ? heldout : train).push_back(&r);
  }
  if (train.size() < d + 3)
    throw InputError("the training file holds " + std::to_string(train.size()) +
                     " usable training runs (finished, balances within tolerance); a model of " +
                     std::to_string(d) + " variables needs at least " + std::to_string(d + 3));
  // Baselines once per run.
  const auto baselines_of = [&](const std::vector<const TrainingRun*>& set) {
    std::vector<std::vector<double>> b;
    for (const TrainingRun* r : set) b.push_back(baseline_values(m.design_at(r->x)));
    return b;
  };
  const auto b_train = baselines_of(train), b_held = baselines_of(heldout);

  for (const ModelledOutput& out : modelled_outputs()) {
    size_t col = 0;
    try {
      col = runs.output_column(out.name);
    } catch (const InputError&) {
      continue;  // a training file of a scene that does not give it
    }
    const int bi = static_cast<int>(out.baseline);
    // The runs with a positive value of this output (log space needs it).
    const auto usable = [&](const std::vector<const TrainingRun*>& set,
                            const std::vector<std::vector<double>>& base) {
      std::vector<int> rows;
      for (size_t i = 0; i < set.size(); ++i) {
        const double v = set[i]->value[col];
        if (std::isfinite(v) && v > 0 && base[i][bi] > 0) rows.push_back(static_cast<int>(i));
      }
      return rows;
    };
    const std::vector<int> rows = usable(train, b_train), held_rows = usable(heldout, b_held);
    if (rows.size() < d + 3) continue;  // too few runs give it (e.g. v = 0 everywhere)
    const auto data_of = [&](const std::vector<const TrainingRun*>& set,
                             const std::vector<std::vector<double>>& base,
                             const std::vector<int>& use) {
      TrainingData t;
      t.x.resize(static_cast<Eigen::Index>(use.size()), static_cast<Eigen::Index>(d));
      t.y.resize(static_cast<Eigen::Index>(use.size()));
      t.noise_variance.resize(static_cast<Eigen::Index>(use.size()));
      for (size_t k = 0; k < use.size(); ++k) {
        const TrainingRun& r = *set[use[k]];
        t.x.row(static_cast<Eigen::Index>(k)) = m.unit_point(r.x).transpose();
        const double v = r.value[col], se = r.std_error[col];
        t.y[static_cast<Eigen::Index>(k)] = std::log(v / base[use[k]][bi]);
        // Delta method: var(log v) = (se / v)^2; a run without an error adds none (the nugget
        // then carries its noise).
        t.noise_variance[static_cast<Eigen::Index>(k)] =
            std::isfinite(se) ? (se / v) * (se / v) : 0;
      }
      t.scaling = UnitCubeScaling::identity(static_cast<int>(d));
      return t;
    };
    const TrainingData data = data_of(train, b_train, rows);
    GaussianProcessOptions gpo = options.gp;
    gpo.seed = options.seed;
    FitSummary fs_summary;
    OutputModel om{out, GaussianProcess::fit(data, gpo, &fs_summary), {}};
    OutputValidation& v = om.validation;
    v.training_runs = static_cast<int>(rows.size());
    v.fit_report = fs_summary.BriefReport();
    if (!options.validate) {
      m.outputs_.push_back(std::move(om));
      continue;
    }

    // k-fold: each run predicted by a GP that did not see it (hyperparameters refitted).
    CrossValidationOptions cvo;
    cvo.folds = std::min<int>(options.folds, static_cast<int>(rows.size()));
    cvo.seed = options.seed;
    cvo.gp = gpo;
    const CrossValidationResult cv = cross_validate(data, cvo);
    std::vector<double> obs, pred, base_pred;
    for (size_t k = 0; k < rows.size(); ++k) {
      const double b = b_train[rows[k]][bi];
      obs.push_back(train[rows[k]]->value[col]);
      pred.push_back(b * std::exp(cv.predictions.mean[static_cast<Eigen::Index>(k)]));
      base_pred.push_back(b);
    }
    std::tie(v.cv_rms_relative_error, v.cv_max_relative_error) = relative_errors(pred, obs);
    v.baseline_cv_rms_relative_error = relative_errors(base_pred, obs).first;
    // Coverage of the observed value (its own noise is in the predictive variance).
    v.rms_standardised_residual = cv.predictions.metrics.rms_standardised_residual;
    v.coverage_95_unscaled = cv.predictions.metrics.coverage_95;
    v.interval_scale = std::max(1.0, v.rms_standardised_residual);
    const double scale2 = v.interval_scale * v.interval_scale;
    // The predictive variance of the observed value: the run's own noise is not scaled.
    const auto scaled_variance = [&](const OutOfSamplePredictions& p, const TrainingData& t) {
      return Eigen::VectorXd(scale2 * (p.predictive_variance - t.noise_variance) +
                             t.noise_variance);
    };
    const ValidationMetrics cvm =
        validation_metrics(data.y, cv.predictions.mean, scaled_variance(cv.predictions, data));
    v.coverage_n = cvm.points;
    v.coverage_95 = cvm.coverage_95;
    v.coverage_95_low = cvm.coverage_95_low;
    v.coverage_95_high = cvm.coverage_95_high;

    if (!held_rows.empty()) {
      const TrainingData test = data_of(heldout, b_held, held_rows);
      const OutOfSamplePredictions hp = validate_held_out(om.gp, test);
      std::vector<double> hobs, hpred, hbase;
      for (size_t k = 0; k < held_rows.size(); ++k) {
        const double b = b_held[held_rows[k]][bi];
        hobs.push_back(heldout[held_rows[k]]->value[col]);
        hpred.push_back(b * std::exp(hp.mean[static_cast<Eigen::Index>(k)]));
        hbase.push_back(b);
      }
      v.heldout_runs = static_cast<int>(held_rows.size());
      std::tie(v.heldout_rms_relative_error, v.heldout_max_relative_error) =
          relative_errors(hpred, hobs);
      v.baseline_heldout_rms_relative_error = relative_errors(hbase, hobs).first;
      const Eigen::VectorXd held_variance = scaled_variance(hp, test);
      v.heldout_coverage_95 = validation_metrics(test.y, hp.mean, held_variance).coverage_95;
      for (size_t k = 0; k < held_rows.size(); ++k) {
        const Eigen::Index i = static_cast<Eigen::Index>(k);
        const double b = hbase[k], half = kZ95 * std::sqrt(held_variance[i]);
        v.heldout.push_back({heldout[held_rows[k]]->index, hobs[k], hpred[k],
                             b * std::exp(hp.mean[i] - half), b * std::exp(hp.mean[i] + half)});
      }
    }
    m.outputs_.push_back(std::move(om));
  }
  if (m.outputs_.empty())
    throw InputError("no output of the training file could be fitted (too few runs give one)");
  return m;
}

// ---------------------------------------------------------------- the model file

namespace {

// A member of a record stored as one double of a row (counts are ints in memory): one list of
// columns per record serves its writing and its reading, so the two cannot drift apart.
template <class T>
using NumberColumn = std::variant<int T::*, double T::*>;

template <class T, std::size_t N>
void append_row(const T& record, const std::array<NumberColumn<T>, N>& columns,
                std::vector<double>& row) {
  for (const auto& c : columns)
    std::visit([&](auto member) { row.push_back(static_cast<double>(record.*member)); }, c);
}

template <class T, std::size_t N>
T record_of_row(const double* row, const std::array<NumberColumn<T>, N>& columns) {
  T record;
  for (std::size_t i = 0; i < N; ++i)
    std::visit(
        [&](auto member) {
          using Value = std::remove_reference_t<decltype(record.*member)>;
          record.*member = static_cast<Value>(row[i]);
        },
        columns[i]);
  return record;
}

// outputs/NAME/validation, in the file's order.
const std::array<NumberColumn<OutputValidation>, 16> kValidationColumns{
    &OutputValidation::training_runs,
    &OutputValidation::heldout_runs,
    &OutputValidation::cv_rms_relative_error,
    &OutputValidation::cv_max_relative_error,
    &OutputValidation::heldout_rms_relative_error,
    &OutputValidation::heldout_max_relative_error,
    &OutputValidation::baseline_heldout_rms_relative_error,
    &OutputValidation::baseline_cv_rms_relative_error,
    &OutputValidation::coverage_n,
    &OutputValidation::coverage_95,
    &OutputValidation::coverage_95_low,
    &OutputValidation::coverage_95_high,
    &OutputValidation::heldout_coverage_95,
    &OutputValidation::rms_standardised_residual,
    &OutputValidation::interval_scale,
    &OutputValidation::coverage_95_unscaled};

// Per output in the file's fidelity_correction/outputs: runs, log factor, log sd, held-out runs,
// held-out RMS and max relative error, the uncorrected RMS, held-out coverage.
const std::array<NumberColumn<OutputFidelityCorrection>, 8> kFidelityColumns{
    &OutputFidelityCorrection::runs,
    &OutputFidelityCorrection::log_factor,
    &OutputFidelityCorrection::log_sd,
    &OutputFidelityCorrection::heldout_runs,
    &OutputFidelityCorrection::heldout_rms_relative_error,
    &OutputFidelityCorrection::heldout_max_relative_error,
    &OutputFidelityCorrection::heldout_rms_relative_error_uncorrected,
    &OutputFidelityCorrection::heldout_coverage_95};

void write_model(H5File& f, const ReducedModel& m, const std::vector<std::string>& design_keys,
                 const std::vector<double>& design_values, const std::string& plan_text,
                 const std::vector<double>& mn, const std::vector<double>& mx,
                 const std::vector<int>& lg) {
  Group root = f.openGroup("/");
  io::write_string_attribute(root, "format", kReducedModelFormat);
  io::write_string_attribute(root, "plan", m.plan_name());
  io::write_string_attribute(root, "plan_fingerprint", m.plan_fingerprint());
  io::write_string_dataset(root, "plan_toml", plan_text);
  io::write_strings(root, "variables", m.variables());
  io::write_strings(root, "variable_units", m.variable_units());
  io::write_numbers(root, "variable_min", mn, 1, PredType::NATIVE_DOUBLE, "");
  io::write_numbers(root, "variable_max", mx, 1, PredType::NATIVE_DOUBLE, "");
  io::write_numbers(root, "variable_log", lg, 1, PredType::NATIVE_INT, "-");
  io::write_strings(root, "design_keys", design_keys);
  io::write_numbers(root, "design_values", design_values, 1, PredType::NATIVE_DOUBLE, "key units");
  Group outs = root.createGroup("outputs");
  std::vector<std::string> names;
  for (const auto& o : m.outputs()) names.push_back(o.output.name);
  io::write_strings(root, "output_names", names);
  for (const auto& o : m.outputs()) {
    Group g = outs.createGroup(o.output.name);
    io::write_string_attribute(g, "unit", o.output.unit);
    io::write_string_attribute(g, "baseline", baseline_name(o.output.baseline));
    std::vector<double> metrics;
    append_row(o.validation, kValidationColumns, metrics);
    io::write_numbers(g, "validation", metrics, 1, PredType::NATIVE_DOUBLE, "-");
    io::write_string_dataset(g, "fit_report", o.validation.fit_report);
    Group gp = g.createGroup("gp");
    write_gaussian_process(gp, o.gp);
  }
  const FidelityCorrection& c = m.fidelity_correction();
  if (c.empty()) return;
  // The correction to a higher fidelity: its plan, and per output (output_names' order) the
  // runs, c, s and the held-out figures (kFidelityColumns).
  Group fc = root.createGroup("fidelity_correction");
  io::write_string_attribute(fc, "plan", c.plan_name);
  io::write_string_attribute(fc, "plan_fingerprint", c.plan_fingerprint);
  io::write_string_dataset(fc, "plan_toml", c.plan_text);
  std::vector<double> table;
  for (const auto& o : c.outputs) append_row(o, kFidelityColumns, table);
  io::write_numbers(fc, "outputs", table, kFidelityColumns.size(), PredType::NATIVE_DOUBLE, "-");
}

// The fidelity_correction group of a model file (write_model's layout).
FidelityCorrection read_fidelity_correction(Group fc, const std::string& what,
                                            const std::vector<OutputModel>& outputs) {
  FidelityCorrection c;
  c.plan_name = io::read_string_attribute(fc, "plan");
  c.plan_fingerprint = io::read_string_attribute(fc, "plan_fingerprint");
  const auto text = io::read_strings(fc.openDataSet("plan_toml"), "plan_toml");
  if (text.size() != 1)
    throw InputError(what + ": fidelity_correction/plan_toml is not one string");
  c.plan_text = text[0];
  const auto t = io::read_numbers<double>(fc, "outputs", PredType::NATIVE_DOUBLE);
  const size_t columns = kFidelityColumns.size();
  if (t.size() != columns * outputs.size())
    throw InputError(what + ": fidelity_correction/outputs does not hold " +
                     std::to_string(columns) + " values per output");
  for (size_t j = 0; j < outputs.size(); ++j) {
    const OutputFidelityCorrection o = record_of_row(t.data() + j * columns, kFidelityColumns);
    if (!(o.runs >= 3) || !std::isfinite(o.log_factor) || !(o.log_sd >= 0))
      throw InputError(what + ": fidelity_correction of '" + outputs[j].output.name +
                       "': runs >= 3, a finite factor and a standard deviation >= 0 needed");
    c.outputs.push_back(o);
  }
  return c;
}

}  // namespace

void ReducedModel::write(const fs::path& file) const {
  io::write_text_atomically(file, io::hdf5_image("a reduced model", [&](H5File& f) {
                              write_model(f, *this, design_keys_, design_values_, plan_text_, min_,
                                          max_, log_);
                            }));
}

ReducedModel ReducedModel::read(const fs::path& file) {
  const std::string what = "reduced model '" + file.string() + "'";
  if (!fs::is_regular_file(file)) throw InputError(what + ": no such file");
  const auto read_in = [&](H5File& f) {
    Group root = f.openGroup("/");
    if (!root.attrExists("format"))
      throw InputError(what + " is not a beltlab reduced model (no format attribute)");
    if (const std::string format = io::read_string_attribute(root, "format");
        format != kReducedModelFormat)
      throw InputError(what + " has format '" + format + "'; this beltlab reads " +
                       kReducedModelFormat);
    ReducedModel m;
    m.plan_name_ = io::read_string_attribute(root, "plan");
    m.plan_fingerprint_ = io::read_string_attribute(root, "plan_fingerprint");
    const auto plan = io::read_strings(root.openDataSet("plan_toml"), "plan_toml");
    if (plan.size() != 1) throw InputError(what + ": plan_toml is not one string");
    m.plan_text_ = plan[0];
    m.variables_ = io::read_strings(root, "variables");
    m.units_ = io::read_strings(root, "variable_units");
    m.min_ = io::read_numbers<double>(root, "variable_min", PredType::NATIVE_DOUBLE);
    m.max_ = io::read_numbers<double>(root, "variable_max", PredType::NATIVE_DOUBLE);
    m.log_ = io::read_numbers<int>(root, "variable_log", PredType::NATIVE_INT);
    m.design_keys_ = io::read_strings(root, "design_keys");
    m.design_values_ = io::read_numbers<double>(root, "design_values", PredType::NATIVE_DOUBLE);
    const size_t d = m.variables_.size();
    if (d == 0 || m.units_.size() != d || m.min_.size() != d || m.max_.size() != d ||
        m.log_.size() != d)
      throw InputError(what + ": the variables' datasets are empty or differ in length");
    for (size_t i = 0; i < d; ++i)
      if (!(m.min_[i] < m.max_[i]) || (m.log_[i] && !(m.min_[i] > 0)))
        throw InputError(what + ": variable '" + m.variables_[i] + "' has an invalid range");
    if (m.design_values_.size() != m.design_keys_.size())
      throw InputError(what + ": design_keys and design_values differ in length");
    m.resolve_design();  // InputError for a key this beltlab does not know
    const auto names = io::read_strings(root, "output_names");
    Group outs = root.openGroup("outputs");
    for (const auto& name : names) {
      ModelledOutput mo;
      bool known = false;
      for (const auto& o : modelled_outputs())
        if (o.name == name) mo = o, known = true;
      if (!known) throw InputError(what + ": output '" + name + "' is not a modelled output");
      Group g = outs.openGroup(name);
      if (io::read_string_attribute(g, "baseline") != baseline_name(mo.baseline))
        throw InputError(what + ": output '" + name + "' has another baseline than this beltlab's");
      const auto metrics = io::read_numbers<double>(g, "validation", PredType::NATIVE_DOUBLE);
      if (metrics.size() != kValidationColumns.size())
        throw InputError(what + ": outputs/" + name + "/validation does not hold " +
                         std::to_string(kValidationColumns.size()) + " values");
      OutputValidation v = record_of_row(metrics.data(), kValidationColumns);
      if (!(std::isfinite(v.interval_scale) && v.interval_scale >= 1))
        throw InputError(what + ": outputs/" + name + "/validation's interval scale " +
                         number_text(v.interval_scale) + " is not a number >= 1");
      const auto report = io::read_strings(g.openDataSet("fit_report"), "fit_report");
      v.fit_report = report.empty() ? "" : report[0];
      GaussianProcess gp = read_gaussian_process(g.openGroup("gp"), what + ": outputs/" + name);
      if (gp.dimension() != static_cast<int>(d))
        throw InputError(what + ": outputs/" + name + "'s GP has " +
                         std::to_string(gp.dimension()) + " inputs, the model " +
                         std::to_string(d) + " variables");
      m.outputs_.push_back({mo, std::move(gp), v});
    }
    if (m.outputs_.empty()) throw InputError(what + ": no outputs");
    if (root.nameExists("fidelity_correction"))
      m.fidelity_ =
          read_fidelity_correction(root.openGroup("fidelity_correction"), what, m.outputs_);
    return m;
  };
  // A damaged file may crash libhdf5 (isolated_reader.hpp): it is checked in a child first.
  io::run_isolated(what, io::kIsolatedReadTimeLimit_s, [&] {
    io::read_hdf5_named(
        what, "cannot be read as a beltlab reduced model",
        [&] { return H5File(file.string(), H5F_ACC_RDONLY); }, read_in);
    return std::string();
  });
  return io::read_hdf5_named(
      what, "cannot be read as a beltlab reduced model",
      [&] { return H5File(file.string(), H5F_ACC_RDONLY); }, read_in);
}

}  // namespace beltlab::rom
