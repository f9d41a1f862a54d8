#include "training_runs.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/io/hdf5_datasets.hpp"
#include "fullmodel/io/isolated_reader.hpp"
#include "fullmodel/io/output_files.hpp"

namespace beltlab::rom {

namespace fs = std::filesystem;
using namespace H5;
using io::read_numbers;
using io::read_strings;
using io::write_numbers;
using io::write_strings;

const TrainingRun* TrainingRuns::find(long long index) const {
  for (const auto& r : runs)
    if (r.index == index) return &r;
  return nullptr;
}

void TrainingRuns::put(TrainingRun run) {
  const auto at = std::lower_bound(runs.begin(), runs.end(), run.index,
                                   [](const TrainingRun& r, long long i) { return r.index < i; });
  if (at != runs.end() && at->index == run.index)
    *at = std::move(run);
  else
    runs.insert(at, std::move(run));
}

size_t TrainingRuns::output_column(const std::string& name) const {
  for (size_t j = 0; j < outputs.size(); ++j)
    if (outputs[j] == name) return j;
  throw InputError("the training runs hold no output '" + name +
                   "'; they hold: " + known_names(outputs));
}

namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += (s.empty() ? "" : "\n") + l;
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  size_t start = 0;
  for (size_t at = s.find('\n'); at != std::string::npos; at = s.find('\n', start)) {
    out.push_back(s.substr(start, at - start));
    start = at + 1;
  }
  out.push_back(s.substr(start));
  return out;
}

void write_file(H5File& f, const TrainingRuns& t) {
  Group root = f.openGroup("/");
  io::write_string_attribute(root, "format", kTrainingFormat);
  io::write_string_attribute(root, "plan", t.plan_name);
  io::write_string_attribute(root, "plan_fingerprint", t.plan_fingerprint);
  io::write_string_attribute(root, "code_version", t.code_version);
  io::write_string_dataset(root, "plan_toml", t.plan_text);
  write_strings(root, "variables", t.variables);
  write_strings(root, "variable_units", t.variable_units);
  write_numbers(root, "variable_min", t.variable_min, 1, PredType::NATIVE_DOUBLE, "");
  write_numbers(root, "variable_max", t.variable_max, 1, PredType::NATIVE_DOUBLE, "");
  write_numbers(root, "variable_log", t.variable_log, 1, PredType::NATIVE_INT, "-");
  write_strings(root, "outputs", t.outputs);
  write_strings(root, "output_units", t.output_units);
  write_strings(root, "design_keys", t.design_keys);
  write_numbers(root, "design_values", t.design_values, 1, PredType::NATIVE_DOUBLE, "key units");
  const size_t d = t.variables.size(), m = t.outputs.size();
  std::vector<long long> index;
  std::vector<std::string> kind, error, warnings;
  std::vector<unsigned long long> seed;
  std::vector<double> x, value, se, wall;
  std::vector<int> balanced, failed;
  for (const auto& r : t.runs) {
    index.push_back(r.index);
    kind.push_back(r.kind);
    seed.push_back(r.seed);
    x.insert(x.end(), r.x.begin(), r.x.end());
    value.insert(value.end(), r.value.begin(), r.value.end());
    se.insert(se.end(), r.std_error.begin(), r.std_error.end());
    wall.push_back(r.wall_time_s);
    balanced.push_back(r.balanced ? 1 : 0);
    failed.push_back(r.failed ? 1 : 0);
    error.push_back(r.error);
    warnings.push_back(joined(r.warnings));
  }
  Group runs = root.createGroup("runs");
  write_numbers(runs, "index", index, 1, PredType::NATIVE_LLONG, "-");
  write_strings(runs, "kind", kind);
  write_numbers(runs, "seed", seed, 1, PredType::NATIVE_ULLONG, "-");
  write_numbers(runs, "x", x, d, PredType::NATIVE_DOUBLE, "variable units");
  // NaN marks an output a run did not give (the flexure resistance at v = 0, an error the
  // window was too short for): a training file is data, not a run's output.
  write_numbers(runs, "value", value, m, PredType::NATIVE_DOUBLE, "output units");
  write_numbers(runs, "std_error", se, m, PredType::NATIVE_DOUBLE, "output units");
  write_numbers(runs, "wall_time_s", wall, 1, PredType::NATIVE_DOUBLE, "s");
  write_numbers(runs, "balanced", balanced, 1, PredType::NATIVE_INT, "-");
  write_numbers(runs, "failed", failed, 1, PredType::NATIVE_INT, "-");
  write_strings(runs, "error", error);
  write_strings(runs, "warnings", warnings);
}

TrainingRuns read_file(H5File& f, const std::string& what) {
  Group root = f.openGroup("/");
  if (!root.attrExists("format"))
    throw InputError(what + " is not a beltlab training file (no format attribute)");
  if (const std::string format = io::read_string_attribute(root, "format");
      format != kTrainingFormat)
    throw InputError(what + " has format '" + format + "'; this beltlab reads " + kTrainingFormat);
  TrainingRuns t;
  t.plan_name = io::read_string_attribute(root, "plan");
  t.plan_fingerprint = io::read_string_attribute(root, "plan_fingerprint");
  t.code_version = io::read_string_attribute(root, "code_version");
  const auto plan = read_strings(root.openDataSet("plan_toml"), "plan_toml");
  if (plan.size() != 1) throw InputError(what + ": plan_toml is not one string");
  t.plan_text = plan[0];
  t.variables = read_strings(root, "variables");
  t.variable_units = read_strings(root, "variable_units");
  t.variable_min = read_numbers<double>(root, "variable_min", PredType::NATIVE_DOUBLE);
  t.variable_max = read_numbers<double>(root, "variable_max", PredType::NATIVE_DOUBLE);
  t.variable_log = read_numbers<int>(root, "variable_log", PredType::NATIVE_INT);
  t.outputs = read_strings(root, "outputs");
  t.output_units = read_strings(root, "output_units");
  t.design_keys = read_strings(root, "design_keys");
  t.design_values = read_numbers<double>(root, "design_values", PredType::NATIVE_DOUBLE);
  const size_t d = t.variables.size(), m = t.outputs.size();
  if (d == 0) throw InputError(what + ": dataset 'variables' is empty");
  const auto check = [&](size_t got, size_t want, const std::string& name) {
    if (got != want)
      throw InputError(what + ": dataset '" + name + "' holds " + std::to_string(got) +
                       " values, expected " + std::to_string(want));
  };
  check(t.variable_units.size(), d, "variable_units");
  check(t.variable_min.size(), d, "variable_min");
  check(t.variable_max.size(), d, "variable_max");
  check(t.variable_log.size(), d, "variable_log");
  check(t.output_units.size(), m, "output_units");
  check(t.design_values.size(), t.design_keys.size(), "design_values");
  for (double v : t.design_values)
    if (!std::isfinite(v))
      throw InputError(what + ": dataset 'design_values' holds a non-finite value");
  Group g = root.openGroup("runs");
  const auto index = read_numbers<long long>(g, "index", PredType::NATIVE_LLONG);
  const size_t n = index.size();
  const auto kind = read_strings(g, "kind"), error = read_strings(g, "error"),
             warnings = read_strings(g, "warnings");
  const auto seed = read_numbers<unsigned long long>(g, "seed", PredType::NATIVE_ULLONG);
  const auto x = read_numbers<double>(g, "x", PredType::NATIVE_DOUBLE);
  const auto value = read_numbers<double>(g, "value", PredType::NATIVE_DOUBLE);
  const auto se = read_numbers<double>(g, "std_error", PredType::NATIVE_DOUBLE);
  const auto wall = read_numbers<double>(g, "wall_time_s", PredType::NATIVE_DOUBLE);
  const auto balanced = read_numbers<int>(g, "balanced", PredType::NATIVE_INT);
  const auto failed = read_numbers<int>(g, "failed", PredType::NATIVE_INT);
  for (const auto& [got, name] : {std::pair{kind.size(), "runs/kind"},
                                  {error.size(), "runs/error"},
                                  {warnings.size(), "runs/warnings"},
                                  {seed.size(), "runs/seed"},
                                  {wall.size(), "runs/wall_time_s"},
                                  {balanced.size(), "runs/balanced"},
                                  {failed.size(), "runs/failed"}})
    check(got, n, name);
  check(x.size(), n * d, "runs/x");
  check(value.size(), n * m, "runs/value");
  check(se.size(), n * m, "runs/std_error");
  for (double v : x)
    if (!std::isfinite(v)) throw InputError(what + ": dataset 'runs/x' holds a non-finite value");
  for (size_t i = 0; i < n; ++i) {
    TrainingRun r;
    r.index = index[i];
    if (i > 0 && r.index <= index[i - 1])
      throw InputError(what + ": dataset 'runs/index' is not increasing");
    r.kind = kind[i];
    if (r.kind != "train" && r.kind != "heldout" && r.kind != "adaptive")
      throw InputError(what + ": runs/kind '" + r.kind + "' is not train, heldout or adaptive");
    r.seed = seed[i];
    r.x.assign(x.begin() + i * d, x.begin() + (i + 1) * d);
    r.value.assign(value.begin() + i * m, value.begin() + (i + 1) * m);
    r.std_error.assign(se.begin() + i * m, se.begin() + (i + 1) * m);
    r.wall_time_s = wall[i];
    r.balanced = balanced[i] != 0;
    r.failed = failed[i] != 0;
    r.error = error[i];
    r.warnings = split_lines(warnings[i]);
    t.runs.push_back(std::move(r));
  }
  return t;
}

template <class Open>
TrainingRuns read_with(const Open& open, const std::string& what) {
  return io::read_hdf5_named(what, "cannot be read as a beltlab training file", open,
                             [&](H5File& f) { return read_file(f, what); });
}

}  // namespace

std::string training_runs_image(const TrainingRuns& runs) {
  return io::hdf5_image("a training file", [&](H5File& f) { write_file(f, runs); });
}

TrainingRuns read_training_runs_image(const std::string& image, const std::string& what) {
  return read_with([&] { return io::open_hdf5_image(image); }, what);
}

TrainingRuns read_training_runs(const fs::path& file) {
  const std::string what = "training file '" + file.string() + "'";
  if (!fs::is_regular_file(file)) throw InputError(what + ": no such file");
  // libhdf5 does not survive every damaged file (isolated_reader.hpp): a child reads it and
  // sends back an image beltlab wrote.
  const std::string image = io::run_isolated(what, io::kIsolatedReadTimeLimit_s, [&] {
    return training_runs_image(
        read_with([&] { return H5File(file.string(), H5F_ACC_RDONLY); }, what));
  });
  return read_training_runs_image(image, what);
}

void write_training_runs(const TrainingRuns& runs, const fs::path& file) {
  io::write_text_atomically(file, training_runs_image(runs));
}

}  // namespace beltlab::rom
