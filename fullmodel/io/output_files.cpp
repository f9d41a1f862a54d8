#include "output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <H5Cpp.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "beltlab/version.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "hdf5_datasets.hpp"
#include "toml_arrays.hpp"

namespace beltlab::io {

namespace fs = std::filesystem;

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

namespace {
// Throws unless a file can be created in `dir` (for `file`, named as `what`).
void check_folder_writable(const fs::path& dir, const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw OutputError(what + " '" + file.string() + "': folder '" + dir.string() +
                      "' does not exist");
  if (!fs::is_directory(dir, ec))
    throw OutputError(what + " '" + file.string() + "': '" + dir.string() + "' is not a folder");
  if (access(dir.c_str(), W_OK) != 0)
    throw OutputError(what + " '" + file.string() + "': folder '" + dir.string() +
                      "' is not writable");
  // Try it as well: access() says yes to root everywhere, also where creating a file fails
  // (/proc, a read-only mount), and the run would only find out when it writes its results.
  const fs::path probe = atomic_temp_name(dir / ".beltlab-probe").string() + ".probe";
  const int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0600);
  if (fd < 0)
    throw OutputError(what + " '" + file.string() + "': cannot create a file in folder '" +
                      dir.string() + "' (" + std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}
}  // namespace

void check_output_path(const fs::path& file, bool overwrite, const std::string& what) {
  if (fs::exists(file) && !overwrite)
    throw OutputError(what + " '" + file.string() +
                      "' exists; refusing to overwrite it (pass --overwrite to replace it)");
  fs::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  check_folder_writable(dir, file, what);
}

void check_output_folder(const fs::path& dir, const std::string& what) {
  // The folder itself if it exists (files go into it), else the nearest folder above it that
  // exists (the missing ones are created in it).
  fs::path d = fs::absolute(dir).lexically_normal();
  std::error_code ec;
  while (!fs::exists(d, ec) && d.has_parent_path() && d.parent_path() != d) d = d.parent_path();
  check_folder_writable(d, dir, what);
}

void write_text_atomically(const fs::path& file, const std::string& text) {
  write_file_atomically(file, text);
}

namespace {

using namespace H5;

void double_attribute(H5Object& obj, const std::string& name, double value) {
  Attribute a = obj.createAttribute(name, PredType::NATIVE_DOUBLE, DataSpace(H5S_SCALAR));
  a.write(PredType::NATIVE_DOUBLE, &value);
}

void int_attribute(H5Object& obj, const std::string& name, long long value) {
  Attribute a = obj.createAttribute(name, PredType::NATIVE_LLONG, DataSpace(H5S_SCALAR));
  a.write(PredType::NATIVE_LLONG, &value);
}

void double_dataset(Group& g, const std::string& name, const std::vector<double>& data, size_t cols,
                    const std::string& unit) {
  write_numbers(g, name, data, cols, PredType::NATIVE_DOUBLE, unit);
}

Group ensure_group(Group& parent, const std::string& name) {
  if (parent.nameExists(name)) return parent.openGroup(name);
  return parent.createGroup(name);
}

Group ensure_path(Group& parent, const std::string& path) {
  const auto slash = path.find('/');
  Group child = ensure_group(parent, path.substr(0, slash));
  if (slash == std::string::npos) return child;
  return ensure_path(child, path.substr(slash + 1));
}

std::string unit_of(const RunRecord& r, const std::string& key) {
  auto it = r.result_units.find(key);
  return it == r.result_units.end() ? "" : it->second;
}

void write_node(Group& g, const std::string& name, const toml::node& n, const RunRecord& r,
                const std::string& key);

void write_table(Group& g, const toml::table& t, const RunRecord& r, const std::string& prefix) {
  for (auto&& [k, v] : t) {
    const std::string name(k.str());
    write_node(g, name, v, r, prefix.empty() ? name : prefix + "." + name);
  }
}

void write_node(Group& g, const std::string& name, const toml::node& n, const RunRecord& r,
                const std::string& key) {
  if (const auto* t = n.as_table()) {
    Group sub = g.createGroup(name);
    write_table(sub, *t, r, key);
    return;
  }
  if (const auto* a = n.as_array()) {
    bool numeric = true, tables = true;
    for (const auto& e : *a) {
      numeric = numeric && (e.is_floating_point() || e.is_integer());
      tables = tables && e.is_table();
    }
    if (numeric) {
      std::vector<double> v;
      for (const auto& e : *a)
        v.push_back(e.is_integer() ? static_cast<double>(e.as_integer()->get())
                                   : e.as_floating_point()->get());
      double_dataset(g, name, v, 1, unit_of(r, key));
    } else if (tables) {
      Group sub = g.createGroup(name);
      int i = 0;
      for (const auto& e : *a) {
        Group el = sub.createGroup(std::to_string(i++));
        write_table(el, *e.as_table(), r, key);
      }
    } else {
      std::vector<std::string> v;
      for (const auto& e : *a) {
        v.push_back(e.is_string() ? std::string(e.as_string()->get()) : node_text(e));
      }
      write_strings(g, name, v);
    }
    return;
  }
  if (n.is_string()) {
    write_string_dataset(g, name, n.as_string()->get());
    return;
  }
  double v = 0;
  if (n.is_floating_point()) v = n.as_floating_point()->get();
  if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
  if (n.is_boolean()) v = n.as_boolean()->get() ? 1.0 : 0.0;
  DataSet ds = g.createDataSet(name, PredType::NATIVE_DOUBLE, DataSpace(H5S_SCALAR));
  ds.write(&v, PredType::NATIVE_DOUBLE);
  const std::string u = unit_of(r, key);
  if (!u.empty()) write_string_attribute(ds, "unit", u);
}

// The kRunFormat layout (docs/results_format.md) into an open, empty file.
void write_run(H5File& f, const RunRecord& record, const RunMeta& meta) {
  Group root = f.openGroup("/");
  write_string_attribute(root, "format", kRunFormat);
  write_string_attribute(root, "scene", record.scene);
  write_string_attribute(root, "code_version", kVersion);
  write_string_attribute(root, "git_version", kGitVersion);
  write_string_attribute(root, "created_utc", meta.created_utc);
  write_string_attribute(root, "command_line", meta.command_line);
  int_attribute(root, "seed", static_cast<long long>(record.stats.seed));
  int_attribute(root, "threads", record.stats.threads);

  Group inputs = root.createGroup("inputs");
  if (!record.inputs.empty()) {
    write_string_dataset(inputs, "scene_toml", record.inputs.toml);
    std::vector<std::string> keys, values, units;
    for (const auto& e : record.inputs.entries) {
      keys.push_back(e.key);
      values.push_back(e.value);
      units.push_back(e.unit);
    }
    write_strings(inputs, "keys", keys);
    write_strings(inputs, "values", values);
    write_strings(inputs, "units", units);
  }

  Group stats = root.createGroup("stats");
  int_attribute(stats, "steps", record.stats.steps);
  double_attribute(stats, "dt_s", record.stats.dt_s);
  double_attribute(stats, "wall_time_s", record.stats.wall_time_s);
  int_attribute(stats, "particles", record.stats.particles);
  double_attribute(stats, "particle_steps_per_s", record.stats.particle_steps_per_s);

  Group results = root.createGroup("results");
  write_table(results, record.results, record, "");
  write_strings(results, "warnings", record.warnings);

  Group series = root.createGroup("time_series");
  for (const auto& s : record.series) {
    Group g = series.createGroup(s.name());
    for (size_t c = 0; c < s.columns().size(); ++c)
      double_dataset(g, s.columns()[c], s.column(c), 1, s.units()[c]);
  }
  Group fields = root.createGroup("fields");
  for (const auto& fld : record.fields) {
    const auto slash = fld.path.rfind('/');
    if (slash == std::string::npos) {
      double_dataset(fields, fld.path, fld.data, fld.cols, fld.unit);
    } else {
      Group g = ensure_path(fields, fld.path.substr(0, slash));
      double_dataset(g, fld.path.substr(slash + 1), fld.data, fld.cols, fld.unit);
    }
  }
}

}  // namespace

void write_hdf5(const RunRecord& record, const RunMeta& meta, const fs::path& file) {
  // Built in memory, then written as any other file: on a full or failing disk libhdf5 never
  // holds a half-written file open (it cannot close one whose flush failed, and crashes at exit
  // closing it again), and the temporary file is removed (core/atomic_file.hpp).
  write_file_atomically(file, hdf5_image(record, meta));
}

std::string hdf5_image(const RunRecord& record, const RunMeta& meta) {
  return hdf5_image("a run record", [&](H5File& f) { write_run(f, record, meta); });
}

toml::table summary_table(const RunRecord& record, const RunMeta& meta) {
  toml::table t;
  t.insert("scene", record.scene);
  t.insert("code_version", std::string(kGitVersion));
  t.insert("created_utc", meta.created_utc);
  t.insert("seed", static_cast<int64_t>(record.stats.seed));
  t.insert("threads", static_cast<int64_t>(record.stats.threads));
  t.insert("particles", static_cast<int64_t>(record.stats.particles));
  t.insert("steps", static_cast<int64_t>(record.stats.steps));
  t.insert("dt_s", record.stats.dt_s);
  t.insert("wall_time_s", record.stats.wall_time_s);
  t.insert("particle_steps_per_s", record.stats.particle_steps_per_s);
  for (auto&& [k, v] : record.results) t.insert_or_assign(k.str(), v);
  t.insert("units", key_value_table(record.result_units));
  t.insert("warnings", string_array(record.warnings));
  if (!record.inputs.empty()) {
    t.insert("inputs", record.inputs.table);
    toml::table input_units;
    for (const auto& e : record.inputs.entries) input_units.insert(e.key, e.unit);
    t.insert("input_units", std::move(input_units));
  }
  return t;
}

std::string to_json(const toml::table& table) {
  std::ostringstream os;
  os << toml::json_formatter{table} << "\n";
  return os.str();
}

}  // namespace beltlab::io
