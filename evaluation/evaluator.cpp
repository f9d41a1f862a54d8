#include "evaluator.hpp"

#include <cmath>

#include "batch/batch.hpp"
#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/fullmodel.hpp"

namespace beltlab::evaluation {

namespace {

void check_length(const std::vector<double>& values, size_t n, const std::string& source) {
  if (values.size() != n)
    throw InputError(source + ": " + std::to_string(values.size()) + " parameter values given, " +
                     std::to_string(n) + " expected");
  for (double v : values)
    if (!std::isfinite(v)) throw InputError(source + ": a parameter value is not finite");
}

/// Sets a dotted key whose segments may index arrays of tables (pairs.0.friction), to an exact
/// double (not a text form of it).
void set_existing(toml::table& table, const std::string& path, double value,
                  const std::string& source) {
  const auto segments = io::split_path(path);
  toml::node* n = &table;
  for (size_t i = 0; i + 1 < segments.size(); ++i) {
    toml::node* next = nullptr;
    if (auto* t = n->as_table())
      next = t->get(segments[i]);
    else if (auto* a = n->as_array()) {
      // An index into an array of tables: it must name an element the template has.
      const bool index = segments[i].find_first_not_of("0123456789") == std::string::npos;
      const size_t idx = index ? std::stoul(segments[i]) : a->size();
      if (idx >= a->size())
        throw InputError(source + ": parameter key '" + path + "': '" + segments[i] +
                         "' is not an element of its array (" + std::to_string(a->size()) +
                         " elements)");
      next = a->get(idx);
    }
    if (!next) {
      // A table the template leaves to its defaults is created (the key then replaces one).
      auto* t = n->as_table();
      if (!t) throw InputError(source + ": parameter key '" + path + "': no '" + segments[i] + "'");
      t->insert(segments[i], toml::table{});
      next = t->get(segments[i]);
    }
    n = next;
  }
  auto* t = n->as_table();
  if (!t) throw InputError(source + ": parameter key '" + path + "' does not name a table entry");
  t->insert_or_assign(segments.back(), value);
}

}  // namespace

const OutputValue& Evaluation::output(const std::string& name) const {
  const auto it = outputs.find(name);
  if (it == outputs.end())
    throw InputError("output '" + name +
                     "' was not asked for, or this run did not give it (an optional result); the "
                     "outputs: " +
                     known_names(std::views::keys(outputs)));
  return it->second;
}

bool EvaluatorOptions::IsValid(std::string* why) const {
  if (threads < 1) {
    if (why) *why = "threads = " + std::to_string(threads) + ": allowed >= 1";
    return false;
  }
  return true;
}

Evaluator::Evaluator(std::string scene, std::string source, std::vector<std::string> outputs,
                     EvaluatorOptions options)
    : scene_(std::move(scene)),
      source_(std::move(source)),
      outputs_(std::move(outputs)),
      options_(options) {
  if (std::string why; !options_.IsValid(&why)) throw InputError(source_ + ": " + why);
  const io::ResultSchema& declared = fullmodel::scene_results(scene_);
  for (const auto& name : outputs_) {
    const io::ResultSpec* spec = declared.find(name);
    if (!spec)
      throw InputError(source_ + ": scene '" + scene_ + "' declares no result '" + name +
                       "'; its results: " + known_names(declared.results(), &io::ResultSpec::key));
    specs_.push_back(*spec);
  }
}

Evaluation Evaluator::read_outputs(const io::RunRecord& record) const {
  Evaluation e;
  for (const auto& spec : specs_) {
    if (!record.results.get(spec.key)) {
      if (spec.optional) continue;  // not every run gives it: absent from the evaluation
      throw InputError(source_ + ": the run gave no result '" + spec.key + "'");
    }
    OutputValue v;
    v.value = record.real(spec.key);
    v.unit = spec.unit;
    if (!spec.std_error_key.empty() && record.results.get(spec.std_error_key))
      v.std_error = record.real(spec.std_error_key);
    if (!std::isfinite(v.value))
      throw InstabilityError(source_ + ": the run gave a non-finite " + spec.key);
    e.outputs[spec.key] = v;
  }
  e.wall_time_s = record.stats.wall_time_s;
  e.warnings = record.warnings;
  e.seed = record.stats.seed;
  return e;
}

batch::Job Evaluator::job(const std::vector<double>& parameters, unsigned long long seed,
                          const std::filesystem::path& failure_state_stem) const {
  batch::Job job;
  job.scene = scene_table(parameters);
  if (!failure_state_stem.empty()) {
    std::vector<io::Override> states;
    for (const auto& f : fullmodel::failure_state_files(scene_, failure_state_stem))
      states.push_back(f.as_override());
    io::apply_overrides(job.scene, states);
  }
  job.source = source_;
  job.options.threads = options_.threads;
  job.options.seed = seed;
  job.options.quiet = options_.quiet;
  return job;
}

Evaluation Evaluator::finish(io::RunRecord&& record, const std::vector<double>& parameters) const {
  Evaluation e = read_outputs(record);
  e.parameters = parameters;
  if (options_.keep_records) e.record = std::move(record);
  return e;
}

Evaluation Evaluator::evaluate(const std::vector<double>& parameters, unsigned long long seed,
                               const std::filesystem::path& failure_state_stem) const {
  return finish(batch::run_job(job(parameters, seed, failure_state_stem)), parameters);
}

void Evaluator::evaluate_all(const std::vector<Request>& requests,
                             const EvaluationDone& done) const {
  std::vector<BatchRequest> all;
  for (const auto& r : requests) all.push_back({this, r.parameters, r.seed, r.failure_state_stem});
  evaluate_batch(all, done);
}

void evaluate_batch(const std::vector<BatchRequest>& requests, const EvaluationDone& done) {
  std::vector<batch::Job> jobs;
  for (const auto& r : requests)
    jobs.push_back(r.evaluator->job(r.parameters, r.seed, r.failure_state_stem));
  batch::run_batch(jobs, [&](batch::Outcome&& o) {
    const BatchRequest& r = requests[o.index];
    Evaluation e;
    std::exception_ptr error = o.error;
    if (!error) {
      try {
        e = r.evaluator->finish(std::move(o.record), r.parameters);
      } catch (...) {
        error = std::current_exception();
      }
    }
    done(o.index, std::move(e), error);
  });
}

KeyEvaluator::KeyEvaluator(toml::table scene_template, std::string source,
                           std::vector<KeyParameter> parameters, std::vector<std::string> outputs,
                           EvaluatorOptions options)
    : Evaluator(io::scene_name_of(scene_template, source), source, std::move(outputs), options),
      template_(std::move(scene_template)),
      parameters_(std::move(parameters)) {
  // Every key must be a real key of the scene: checked once on the template.
  const io::SceneSchema& schema = fullmodel::scene_schema(io::scene_name_of(template_, source));
  for (const auto& p : parameters_) {
    if (p.keys.empty())
      throw InputError(this->source() + ": parameter '" + p.name + "' sets no scene key");
    for (const auto& k : p.keys) {
      // Array indices (pairs.0.friction) become the schema's pattern (pairs[].friction).
      std::string pattern;
      const auto segments = io::split_path(k);
      for (size_t i = 0; i < segments.size(); ++i) {
        const bool index = !segments[i].empty() &&
                           segments[i].find_first_not_of("0123456789") == std::string::npos;
        if (index)
          pattern += "[]";
        else
          pattern += (pattern.empty() ? "" : ".") + segments[i];
      }
      const io::KeySpec* spec = schema.find(pattern);
      if (!spec || spec->type != io::KeyType::Real)
        throw InputError(this->source() + ": parameter '" + p.name + "' key '" + k +
                         "' is not a real-valued key of scene '" +
                         io::scene_name_of(template_, source) + "'");
    }
  }
  scene_table(std::vector<double>(parameters_.size(), 0.0));  // the keys can be set
}

std::vector<std::string> KeyEvaluator::parameter_names() const {
  std::vector<std::string> names;
  for (const auto& p : parameters_) names.push_back(p.name);
  return names;
}

toml::table KeyEvaluator::scene_table(const std::vector<double>& parameters) const {
  check_length(parameters, parameters_.size(), source());
  toml::table t = template_;
  for (size_t i = 0; i < parameters_.size(); ++i)
    for (const auto& k : parameters_[i].keys) set_existing(t, k, parameters[i], source());
  return t;
}

DesignEvaluator::DesignEvaluator(conveyor::ConveyorDesign base, toml::table trough_template,
                                 std::string source, std::vector<std::string> design_keys,
                                 std::vector<std::string> outputs, EvaluatorOptions options)
    : Evaluator(io::scene_name_of(trough_template, source), source, std::move(outputs), options),
      base_(base),
      template_(std::move(trough_template)),
      keys_(std::move(design_keys)) {
  for (const auto& k : keys_)
    if (!(conveyor::design_key(k).scenes & conveyor::kTroughScene))
      throw InputError(this->source() + ": design key '" + k +
                       "' is not an input of the trough scene (a design-only key)");
  if (std::string why; !base_.IsValid(&why))
    throw InputError(this->source() + ": the base design: " + why);
}

conveyor::ConveyorDesign DesignEvaluator::design(const std::vector<double>& parameters) const {
  check_length(parameters, keys_.size(), source());
  conveyor::ConveyorDesign d = base_;
  for (size_t i = 0; i < keys_.size(); ++i) conveyor::set_design_value(d, keys_[i], parameters[i]);
  if (std::string why; !d.IsValid(&why)) throw InputError(source() + ": " + why);
  return d;
}

toml::table DesignEvaluator::scene_table(const std::vector<double>& parameters) const {
  return conveyor::to_trough_scene(design(parameters), template_);
}

}  // namespace beltlab::evaluation
