#include "run_store.hpp"

#include <H5Cpp.h>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/io/hdf5_datasets.hpp"
#include "fullmodel/io/isolated_hdf5_reader.hpp"
#include "fullmodel/io/output_files.hpp"

namespace beltlab::calibration {

namespace fs = std::filesystem;
using namespace H5;
using io::read_numbers;
using io::read_strings;
using io::write_numbers;
using io::write_strings;

namespace {

void write_runs(H5File& f, const RunsFileContent& content) {
  write_strings(f, "parameter_names", content.parameter_names);
  std::vector<std::string> target, key, phase;
  std::vector<unsigned long long> seed;
  std::vector<int> round;
  std::vector<long long> sequence;
  std::vector<double> params, value, se, wt;
  for (const auto& r : content.runs) {
    sequence.push_back(r.sequence);
    target.push_back(r.target);
    key.push_back(r.key);
    phase.push_back(r.phase);
    seed.push_back(r.seed);
    round.push_back(r.round);
    params.insert(params.end(), r.params.begin(), r.params.end());
    value.push_back(r.value);
    se.push_back(r.std_error);
    wt.push_back(r.wall_time_s);
  }
  write_strings(f, "target", target);
  write_strings(f, "key", key);
  write_strings(f, "phase", phase);
  write_numbers(f, "seed", seed, 1, "-");
  write_numbers(f, "round", round, 1, "-");
  write_numbers(f, "params", params, content.parameter_names.size(), "-");
  write_numbers(f, "value", value, 1, "target unit");
  write_numbers(f, "std_error", se, 1, "target unit");
  write_numbers(f, "wall_time_s", wt, 1, "s");
  write_numbers(f, "sequence", sequence, 1, "-");
}

// Reads the layout, checking what the loop below indexes: a damaged or foreign file gives an
// InputError naming the dataset, never an out-of-range read.
RunsFileContent read_runs(H5File& f, const std::string& what) {
  RunsFileContent c;
  c.parameter_names = read_strings(f, "parameter_names");
  const auto target = read_strings(f, "target"), key = read_strings(f, "key"),
             phase = read_strings(f, "phase");
  const auto seed = read_numbers<unsigned long long>(f, "seed");
  const auto round = read_numbers<int>(f, "round");
  const auto params = read_numbers<double>(f, "params");
  const auto value = read_numbers<double>(f, "value");
  const auto se = read_numbers<double>(f, "std_error");
  const auto wt = read_numbers<double>(f, "wall_time_s");
  const size_t n = key.size(), p = c.parameter_names.size();
  // Stores written before runs were batched have no sequence; they were written in order.
  std::vector<long long> sequence(n);
  std::iota(sequence.begin(), sequence.end(), 0LL);
  if (f.nameExists("sequence")) sequence = read_numbers<long long>(f, "sequence");
  auto check = [&](size_t got, size_t want, const char* name, const char* per) {
    if (got != want)
      throw InputError(what + ": dataset '" + name + "' holds " + std::to_string(got) +
                       " values, expected " + std::to_string(want) + " (" + per + ", " +
                       std::to_string(n) + " runs in 'key')");
  };
  for (const auto& [got, name] : {std::pair{target.size(), "target"},
                                  {phase.size(), "phase"},
                                  {seed.size(), "seed"},
                                  {round.size(), "round"},
                                  {value.size(), "value"},
                                  {se.size(), "std_error"},
                                  {wt.size(), "wall_time_s"},
                                  {sequence.size(), "sequence"}})
    check(got, n, name, "one per run");
  if (p == 0) throw InputError(what + ": dataset 'parameter_names' is empty");
  if (n > params.size() / p || params.size() != n * p)
    check(params.size(), n * p, "params", "runs x parameters");
  for (double x : params)
    if (!std::isfinite(x)) throw InputError(what + ": dataset 'params' holds a non-finite value");
  for (size_t i = 0; i < n; ++i) {
    StoredRun r;
    r.target = target[i];
    r.key = key[i];
    r.phase = phase[i];
    r.seed = seed[i];
    r.round = round[i];
    r.params.assign(params.begin() + i * p, params.begin() + (i + 1) * p);
    r.value = value[i];
    r.std_error = se[i];
    r.wall_time_s = wt[i];
    r.sequence = sequence[i];
    c.runs.push_back(std::move(r));
  }
  return c;
}

constexpr const char* kCannot = "cannot be read";

}  // namespace

std::string runs_file_image(const RunsFileContent& content) {
  return io::hdf5_image("a calibration runs file", [&](H5File& f) { write_runs(f, content); });
}

RunsFileContent read_runs_file_image(const std::string& image, const std::string& what) {
  return io::read_hdf5_named(
      what, kCannot, [&] { return io::open_hdf5_image(image); },
      [&](H5File& f) { return read_runs(f, what); });
}

RunStore::RunStore(fs::path file, std::vector<std::string> names, bool fresh)
    : file_(std::move(file)), names_(std::move(names)) {
  if (fresh || !fs::exists(file_)) return;
  const std::string what = "runs file '" + file_.string() + "'";
  RunsFileContent content;
  try {
    content = io::read_hdf5_isolated(
        file_, what, kCannot, [&](H5File& f) { return read_runs(f, what); }, runs_file_image);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) +
                     "; pass --fresh to start over or --runs to use another file");
  }
  if (content.parameter_names != names_) {
    throw InputError(what + " holds runs over parameters [" + known_names(content.parameter_names) +
                     "], this calibration has [" + known_names(names_) +
                     "]; pass --fresh or another --runs");
  }
  runs_ = std::move(content.runs);
  for (size_t i = 0; i < runs_.size(); ++i) index_[runs_[i].key] = i;
}

const StoredRun* RunStore::find(const std::string& key) const {
  auto it = index_.find(key);
  return it == index_.end() ? nullptr : &runs_[it->second];
}

void RunStore::add(const StoredRun& run) {
  const auto at = std::upper_bound(runs_.begin(), runs_.end(), run.sequence,
                                   [](long long s, const StoredRun& r) { return s < r.sequence; });
  runs_.insert(at, run);
  index_.clear();
  for (size_t i = 0; i < runs_.size(); ++i) index_[runs_[i].key] = i;
  write();
}

void RunStore::write() const {
  io::write_text_atomically(file_, runs_file_image({names_, runs_}));
}

}  // namespace beltlab::calibration
