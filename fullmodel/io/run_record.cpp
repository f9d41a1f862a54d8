#include "run_record.hpp"

#include <iostream>
#include <stdexcept>

namespace beltlab::io {

TimeSeries::TimeSeries(std::string name, std::vector<std::string> columns,
                       std::vector<std::string> units)
    : name_(std::move(name)), columns_(std::move(columns)), units_(std::move(units)) {
  if (columns_.size() != units_.size())
    throw std::logic_error("TimeSeries " + name_ + ": columns and units differ in length");
}

void TimeSeries::append(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::logic_error("TimeSeries " + name_ + ": row of wrong length");
  data_.insert(data_.end(), row.begin(), row.end());
}

void TimeSeries::assign(std::vector<double> row_major) {
  if (!columns_.empty() && row_major.size() % columns_.size() != 0)
    throw std::logic_error("TimeSeries " + name_ + ": data is not a whole number of rows");
  data_ = std::move(row_major);
}

std::vector<double> TimeSeries::column(size_t c) const {
  std::vector<double> out(rows());
  for (size_t r = 0; r < out.size(); ++r) out[r] = data_[r * columns_.size() + c];
  return out;
}

std::vector<double> TimeSeries::column(const std::string& name) const {
  for (size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c] == name) return column(c);
  throw std::logic_error("TimeSeries " + name_ + " has no column " + name);
}

RunInputs RunInputs::of(const SceneConfig& config) {
  RunInputs in;
  in.source = config.source();
  in.toml = config.to_toml();
  in.table = config.table();
  in.entries = config.flatten();
  return in;
}

void RunRecord::set(const std::string& key, double value, const std::string& unit) {
  results.insert_or_assign(key, value);
  result_units[key] = unit;
}
void RunRecord::set(const std::string& key, long long value) {
  results.insert_or_assign(key, static_cast<int64_t>(value));
  result_units[key] = "-";
}
void RunRecord::set(const std::string& key, const std::string& value) {
  results.insert_or_assign(key, value);
}
void RunRecord::set_list(const std::string& key, const std::vector<double>& values,
                         const std::string& unit) {
  toml::array a;
  for (double v : values) a.push_back(v);
  results.insert_or_assign(key, std::move(a));
  result_units[key] = unit;
}

void RunRecord::set_node(const std::string& key, toml::node&& value,
                         const std::map<std::string, std::string>& units) {
  if (auto* t = value.as_table())
    results.insert_or_assign(key, std::move(*t));
  else if (auto* a = value.as_array())
    results.insert_or_assign(key, std::move(*a));
  else
    throw std::logic_error("set_node: " + key + " is neither table nor array");
  for (const auto& [k, u] : units) result_units[key + "." + k] = u;
}

double RunRecord::real(const std::string& key) const {
  const toml::node* n = results.get(key);
  if (!n) throw std::out_of_range("no result named " + key);
  if (n->is_floating_point()) return n->as_floating_point()->get();
  if (n->is_integer()) return static_cast<double>(n->as_integer()->get());
  throw std::out_of_range("result " + key + " is not a number");
}

TimeSeries& RunRecord::add_series(std::string name, std::vector<std::string> columns,
                                  std::vector<std::string> units) {
  series.emplace_back(std::move(name), std::move(columns), std::move(units));
  return series.back();
}

const TimeSeries& RunRecord::series_named(const std::string& name) const {
  for (const auto& s : series)
    if (s.name() == name) return s;
  throw std::out_of_range("no time series named " + name);
}

const Field* RunRecord::find_field(const std::string& path) const {
  for (const auto& f : fields)
    if (f.path == path) return &f;
  return nullptr;
}

void RunRecord::warn(const std::string& message) {
  warnings.push_back(message);
}

}  // namespace beltlab::io
