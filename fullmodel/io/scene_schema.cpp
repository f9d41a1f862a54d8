#include "scene_schema.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/enum_names.hpp"
#include "core/known_names.hpp"

namespace beltlab::io {

// In the order of KeyType (Real, Integer, Boolean, String, Vec3, RealList, StringList).
constexpr const char* kKeyTypes[] = {"real",      "integer",       "boolean",        "string",
                                     "[x, y, z]", "list of reals", "list of strings"};

const char* key_type_name(KeyType t) {
  return name_of(t, kKeyTypes, "?");
}

static std::string fmt_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string KeySpec::range_text() const {
  if (!choices.empty()) return "one of: " + known_names(choices);
  if (type == KeyType::Boolean) return "true, false";
  if (type == KeyType::String || type == KeyType::StringList) return "any";
  std::string s = std::string(min_inclusive && std::isfinite(min) ? "[" : "(") + fmt_number(min) +
                  ", " + fmt_number(max) + (max_inclusive && std::isfinite(max) ? "]" : ")");
  if (list_size >= 0) s += ", " + std::to_string(list_size) + " values";
  return s;
}

std::string KeySpec::default_text() const {
  struct V {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(double d) const { return fmt_number(d); }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt_number(v[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string s = "[";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
      return s + "]";
    }
  };
  if (required) return "(required)";
  return std::visit(V{}, default_value);
}

namespace {

/// What every key has: its path, type, default (none: the key is required) and meaning.
template <class T>
KeySpec key_with(std::string path, KeyType type, std::optional<T> dflt, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = type;
  if (dflt) k.default_value = std::move(*dflt);
  k.required = !dflt.has_value();
  k.doc = std::move(doc);
  return k;
}

/// A key of numbers in [min, max].
template <class T>
KeySpec number_key(std::string path, KeyType type, std::optional<T> dflt, double min, double max,
                   std::string doc) {
  KeySpec k = key_with(std::move(path), type, std::move(dflt), std::move(doc));
  k.min = min;
  k.max = max;
  return k;
}

}  // namespace

KeySpec real_key(std::string path, std::string unit, std::optional<double> dflt, double min,
                 double max, std::string doc, bool min_inclusive, bool max_inclusive) {
  KeySpec k = number_key(std::move(path), KeyType::Real, dflt, min, max, std::move(doc));
  k.unit = std::move(unit);
  k.min_inclusive = min_inclusive;
  k.max_inclusive = max_inclusive;
  return k;
}

KeySpec int_key(std::string path, std::optional<long long> dflt, long long min, long long max,
                std::string doc) {
  return number_key(std::move(path), KeyType::Integer, dflt, static_cast<double>(min),
                    static_cast<double>(max), std::move(doc));
}

KeySpec bool_key(std::string path, bool dflt, std::string doc) {
  return key_with(std::move(path), KeyType::Boolean, std::optional<bool>(dflt), std::move(doc));
}

KeySpec string_key(std::string path, std::optional<std::string> dflt,
                   std::vector<std::string> choices, std::string doc) {
  KeySpec k = key_with(std::move(path), KeyType::String, std::move(dflt), std::move(doc));
  k.choices = std::move(choices);
  return k;
}

KeySpec vec3_key(std::string path, std::string unit, std::optional<std::vector<double>> dflt,
                 std::string doc, double min, double max) {
  KeySpec k = number_key(std::move(path), KeyType::Vec3, std::move(dflt), min, max, std::move(doc));
  k.unit = std::move(unit);
  k.list_size = 3;
  return k;
}

KeySpec real_list_key(std::string path, std::string unit, std::optional<std::vector<double>> dflt,
                      double min, double max, std::string doc, int size) {
  KeySpec k =
      number_key(std::move(path), KeyType::RealList, std::move(dflt), min, max, std::move(doc));
  k.unit = std::move(unit);
  k.list_size = size;
  return k;
}

KeySpec string_list_key(std::string path, std::optional<std::vector<std::string>> dflt,
                        std::string doc, int size) {
  KeySpec k = key_with(std::move(path), KeyType::StringList, std::move(dflt), std::move(doc));
  k.list_size = size;
  return k;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

SceneSchema::Node* SceneSchema::node_for(const std::string& path, bool create) {
  Node* n = &root_;
  for (const auto& seg : split_path(path)) {
    auto it = n->children.find(seg);
    if (it == n->children.end()) {
      if (!create) return nullptr;
      it = n->children.emplace(seg, std::make_unique<Node>()).first;
    }
    n = it->second.get();
  }
  return n;
}

void SceneSchema::add(KeySpec spec) {
  if (find(spec.path)) throw std::logic_error("schema key declared twice: " + spec.path);
  keys_.push_back(std::make_unique<KeySpec>(std::move(spec)));
  Node* n = node_for(keys_.back()->path, true);
  if (!n->children.empty())
    throw std::logic_error("schema key is also a section: " + keys_.back()->path);
  n->leaf = keys_.back().get();
}

void SceneSchema::describe_section(const std::string& path, std::string doc) {
  node_for(path, true)->section_doc = std::move(doc);
}

const KeySpec* SceneSchema::find(const std::string& pattern_path) const {
  const Node* n = const_cast<SceneSchema*>(this)->node_for(pattern_path, false);
  return n ? n->leaf : nullptr;
}

bool SceneSchema::has_section(const std::string& pattern_path) const {
  const Node* n = const_cast<SceneSchema*>(this)->node_for(pattern_path, false);
  return n && !n->leaf;
}

std::string SceneSchema::to_markdown(const std::string& title) const {
  std::ostringstream os;
  os << "### " << title << "\n\n| key | type | unit | default | allowed | meaning |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& k : keys_) {
    os << "| `" << k->path << "` | " << key_type_name(k->type) << " | " << k->unit << " | "
       << k->default_text() << " | " << k->range_text() << " | " << k->doc << " |\n";
  }
  return os.str();
}

}  // namespace beltlab::io
