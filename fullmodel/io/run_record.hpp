#pragma once
// Everything a run produces: the scene's results, time series, final fields and run statistics.
// This is what fullmodel's public API returns and what the HDF5 and JSON writers consume.
#include <toml++/toml.h>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scene_config.hpp"

namespace beltlab::io {

/// The layout of beltlab's HDF5 results files (docs/results_format.md). Run 2 stores every
/// string fixed-length (run 1 stored them variable-length, which libhdf5 1.10 cannot read safely
/// from a damaged file: hdf5_datasets.cpp).
inline constexpr const char* kRunFormat = "beltlab-run-2";

/// A table of samples: one column per quantity, each with its SI unit.
class TimeSeries {
 public:
  TimeSeries(std::string name, std::vector<std::string> columns, std::vector<std::string> units);
  void append(const std::vector<double>& row);
  const std::string& name() const { return name_; }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::string>& units() const { return units_; }
  size_t rows() const { return columns_.empty() ? 0 : data_.size() / columns_.size(); }
  /// Column c as a vector.
  std::vector<double> column(size_t c) const;
  std::vector<double> column(const std::string& name) const;
  /// All samples, row-major (restart files store them as they are).
  const std::vector<double>& data() const { return data_; }
  /// Replaces the samples (a resumed run takes those of the run it continues).
  void assign(std::vector<double> row_major);

 private:
  std::string name_;
  std::vector<std::string> columns_, units_;
  std::vector<double> data_;  // row-major
};

/// A dense 2-D array (rows x cols) written under /fields/<path>, e.g. final/particles/position.
struct Field {
  std::string path;
  size_t rows = 0, cols = 1;
  std::vector<double> data;  // row-major
  std::string unit;
};

struct RunStats {
  long long steps = 0;
  double dt_s = 0;
  double wall_time_s = 0;
  long long particles = 0;
  double particle_steps_per_s = 0;
  unsigned long long seed = 0;
  int threads = 1;
};

/// The resolved inputs of a run as a results file holds them: the scene as TOML, and one row per
/// leaf key (path, value as text, unit). Reading a file gives them as they were written, whatever
/// today's schema says of them; fullmodel::config_of validates them against it where a caller
/// needs a SceneConfig.
struct RunInputs {
  std::string source;  // where the scene came from (a file path, "<memory>")
  std::string toml;    // SceneConfig::to_toml()
  toml::table table;   // the same, parsed
  std::vector<SceneConfig::FlatEntry> entries;
  bool empty() const { return toml.empty(); }
  static RunInputs of(const SceneConfig& config);
};

struct RunRecord {
  std::string scene;
  /// The resolved inputs validated against the schema (set by run_scene; a record read from a
  /// file has none until fullmodel::config_of makes one).
  std::shared_ptr<const SceneConfig> config;
  RunInputs inputs;                                 // the resolved inputs as stored
  toml::table results;                              // the scene's own results
  std::map<std::string, std::string> result_units;  // dotted result key -> unit
  std::deque<TimeSeries> series;  // deque: references stay valid as series are added
  std::vector<Field> fields;
  RunStats stats;
  std::vector<std::string> warnings;

  /// Sets a scalar result with its unit.
  void set(const std::string& key, double value, const std::string& unit);
  void set(const std::string& key, long long value);
  void set(const std::string& key, const std::string& value);
  /// Sets a structured result (a table or array), units given per dotted sub-key.
  void set_node(const std::string& key, toml::node&& value,
                const std::map<std::string, std::string>& units = {});
  /// Sets a list of reals (one unit for every value).
  void set_list(const std::string& key, const std::vector<double>& values, const std::string& unit);
  double real(const std::string& key) const;  // a numeric result, for tests and callers
  TimeSeries& add_series(std::string name, std::vector<std::string> columns,
                         std::vector<std::string> units);
  const TimeSeries& series_named(const std::string& name) const;
  /// The field stored under `path` (e.g. final/particles/position); nullptr if there is none.
  const Field* find_field(const std::string& path) const;
  void warn(const std::string& message);
};

}  // namespace beltlab::io
