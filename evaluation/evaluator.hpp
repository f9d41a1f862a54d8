#pragma once
// The one evaluator of the full model: named, typed parameters in (exact doubles set into the
// scene table, no text round trip), named outputs with units and standard errors out, one run at
// a time or a batch spread over MPI ranks (batch/). Calibration (DEM micro-parameters against
// lab tests), the ROM's training runs and the designer's full-model check all call the full model
// through it.
//
//   evaluation::KeyEvaluator e(io::read_toml_file("data/scenes/repose.toml"), "repose.toml",
//                              {{"mu_s", {"pairs.0.friction"}}}, {"angle_of_repose_deg"}, {});
//   evaluation::Evaluation r = e.evaluate({0.45}, /*seed=*/3);
//   double angle = r.output("angle_of_repose_deg").value;
//
// The outputs a caller asks for are checked against the scene's declared results
// (fullmodel::scene_results) when the evaluator is made, not after a run.
#include <toml++/toml.h>

#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "batch/job.hpp"
#include "conveyor/conveyor_design.hpp"
#include "fullmodel/io/result_schema.hpp"
#include "fullmodel/io/run_record.hpp"

namespace beltlab::evaluation {

/// One output of a run: its value, its standard error (NaN where the scene gives none) and unit.
struct OutputValue {
  double value = 0;
  double std_error = NAN;
  std::string unit;
};

/// What one evaluation gave.
struct Evaluation {
  std::vector<double> parameters;  // as asked for
  unsigned long long seed = 0;
  std::map<std::string, OutputValue> outputs;  // every requested output the run gave (a
                                               // declared optional one may be absent)
  double wall_time_s = 0;
  std::vector<std::string> warnings;
  io::RunRecord record;  // the whole run (for a runs file); empty unless kept

  bool has(const std::string& name) const { return outputs.count(name) > 0; }
  /// The output `name` (InputError naming the outputs there are, if it is not there).
  const OutputValue& output(const std::string& name) const;
};

struct EvaluatorOptions {
  int threads = 1;           // OpenMP threads per run
  bool quiet = true;         // no progress line
  bool keep_records = true;  // Evaluation::record filled
  bool IsValid(std::string* why) const;
};

/// One evaluation to make: its parameter values and seed.
struct Request {
  std::vector<double> parameters;
  unsigned long long seed = 1;
  std::filesystem::path failure_state_stem;  // empty: the scene's own failure_state keys
};

/// Called as each evaluation of a batch finishes (in job order serially, in finishing order
/// under MPI): its index in the batch, the evaluation, or the exception it raised.
using EvaluationDone =
    std::function<void(size_t index, Evaluation&& evaluation, std::exception_ptr error)>;

/// The full model as a function of named parameters. Subclasses say how parameter values make a
/// scene table; the runs, the outputs and the batches are common.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// The parameters' names, in the order of a parameter vector.
  virtual std::vector<std::string> parameter_names() const = 0;
  /// The scene table of a parameter vector (InputError for a wrong length or invalid values).
  virtual toml::table scene_table(const std::vector<double>& parameters) const = 0;
  /// A name for messages and results files (the template's path).
  const std::string& source() const { return source_; }
  const std::vector<std::string>& outputs() const { return outputs_; }
  const EvaluatorOptions& options() const { return options_; }

  /// One run, in this process. failure_state_stem: where the run saves its state if it stops
  /// unstable (fullmodel::failure_state_files; empty: the scene's own keys).
  Evaluation evaluate(const std::vector<double>& parameters, unsigned long long seed,
                      const std::filesystem::path& failure_state_stem = {}) const;
  /// A batch: serially, or over the MPI ranks when beltlab runs under mpirun (batch/).
  void evaluate_all(const std::vector<Request>& requests, const EvaluationDone& done) const;
  /// The outputs of a record this evaluator's scene wrote (InputError if one is missing).
  Evaluation read_outputs(const io::RunRecord& record) const;
  /// The batch job of one evaluation (its scene table, source, threads, seed; its failure state
  /// files named after failure_state_stem where that is not empty).
  batch::Job job(const std::vector<double>& parameters, unsigned long long seed,
                 const std::filesystem::path& failure_state_stem = {}) const;
  /// The evaluation of a finished job's record: its outputs, the parameters, the record if kept.
  Evaluation finish(io::RunRecord&& record, const std::vector<double>& parameters) const;

 protected:
  /// scene: the template's scene name; outputs: results it must declare.
  Evaluator(std::string scene, std::string source, std::vector<std::string> outputs,
            EvaluatorOptions options);

 private:
  std::string scene_, source_;
  std::vector<std::string> outputs_;
  std::vector<io::ResultSpec> specs_;  // of outputs_
  EvaluatorOptions options_;
};

/// One evaluation of a batch that spans several evaluators (the calibration's targets, each a
/// scene of its own): the evaluator, its parameter values and the seed.
struct BatchRequest {
  const Evaluator* evaluator = nullptr;
  std::vector<double> parameters;
  unsigned long long seed = 1;
  std::filesystem::path failure_state_stem;  // empty: the scene's own failure_state keys
};
/// A batch over several evaluators: serially, or over the MPI ranks when beltlab runs under
/// mpirun (batch/); done as each evaluation finishes, with its index in `requests`.
void evaluate_batch(const std::vector<BatchRequest>& requests, const EvaluationDone& done);

/// A parameter bound to scene keys: every key is set to the parameter's value (a calibration's
/// mu_s may apply to several [[pairs]] entries: "pairs.0.friction", "pairs.2.friction").
struct KeyParameter {
  std::string name;
  std::vector<std::string> keys;  // dotted paths; array elements by index (pairs.0.friction)
};

/// Parameters set straight into a template scene table.
class KeyEvaluator : public Evaluator {
 public:
  KeyEvaluator(toml::table scene_template, std::string source, std::vector<KeyParameter> parameters,
               std::vector<std::string> outputs, EvaluatorOptions options);
  std::vector<std::string> parameter_names() const override;
  toml::table scene_table(const std::vector<double>& parameters) const override;
  const toml::table& scene_template() const { return template_; }

 private:
  toml::table template_;
  std::vector<KeyParameter> parameters_;
};

/// Parameters that are design keys (conveyor/design_keys.hpp) of a base design, run in a trough
/// scene template (its fidelity: particle sizes, mesh, steps, phases): the training runs and the
/// designer's full-model check.
class DesignEvaluator : public Evaluator {
 public:
  DesignEvaluator(conveyor::ConveyorDesign base, toml::table trough_template, std::string source,
                  std::vector<std::string> design_keys, std::vector<std::string> outputs,
                  EvaluatorOptions options);
  std::vector<std::string> parameter_names() const override { return keys_; }
  toml::table scene_table(const std::vector<double>& parameters) const override;
  /// The design of a parameter vector (InputError for an invalid one).
  conveyor::ConveyorDesign design(const std::vector<double>& parameters) const;

 private:
  conveyor::ConveyorDesign base_;
  toml::table template_;
  std::vector<std::string> keys_;
};

}  // namespace beltlab::evaluation
