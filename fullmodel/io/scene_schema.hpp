#pragma once
// The schema of scene files: every key a scene may hold, with its type, SI unit, default, allowed
// range and a one-line description. Validation and the key reference (docs/scene_reference.md)
// are both generated from it, so the documentation cannot drift from what the reader accepts.
//
// Key paths are dotted; a segment "*" matches any table name (materials.*.density), a segment
// ending in "[]" is an array of tables (impact.particles[].radius).
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace beltlab::io {

enum class KeyType { Real, Integer, Boolean, String, Vec3, RealList, StringList };
const char* key_type_name(KeyType t);

using DefaultValue = std::variant<std::monostate, double, long long, bool, std::string,
                                  std::vector<double>, std::vector<std::string>>;

struct KeySpec {
  std::string path;
  KeyType type = KeyType::Real;
  std::string unit = "-";
  DefaultValue default_value;  // monostate: no default
  bool required = false;       // true: the scene must give it (no default)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  std::vector<std::string> choices;  // String / StringList: allowed values (empty: any)
  int list_size = -1;                // RealList / StringList: required length (-1: any)
  std::string doc;

  std::string range_text() const;  // e.g. "(0, 1]" or "one of: hertz, hooke"
  std::string default_text() const;
};

/// Fluent helpers so that scenes declare keys in one readable line each.
KeySpec real_key(std::string path, std::string unit, std::optional<double> dflt, double min,
                 double max, std::string doc, bool min_inclusive = true, bool max_inclusive = true);
KeySpec int_key(std::string path, std::optional<long long> dflt, long long min, long long max,
                std::string doc);
KeySpec bool_key(std::string path, bool dflt, std::string doc);
KeySpec string_key(std::string path, std::optional<std::string> dflt,
                   std::vector<std::string> choices, std::string doc);
KeySpec vec3_key(std::string path, std::string unit, std::optional<std::vector<double>> dflt,
                 std::string doc, double min = -std::numeric_limits<double>::infinity(),
                 double max = std::numeric_limits<double>::infinity());
KeySpec real_list_key(std::string path, std::string unit, std::optional<std::vector<double>> dflt,
                      double min, double max, std::string doc, int size = -1);
KeySpec string_list_key(std::string path, std::optional<std::vector<std::string>> dflt,
                        std::string doc, int size = -1);

class SceneSchema {
 public:
  struct Node {
    std::map<std::string, std::unique_ptr<Node>> children;  // segment -> child
    const KeySpec* leaf = nullptr;
    std::string section_doc;
  };

  /// Adds a key. A path may be declared once only.
  void add(KeySpec spec);
  /// Documents a section (shown in the key reference), e.g. "dem" -> "DEM solver settings".
  void describe_section(const std::string& path, std::string doc);
  const KeySpec* find(const std::string& pattern_path) const;
  /// True where the pattern path names a section (a table of keys) of the schema.
  bool has_section(const std::string& pattern_path) const;
  const Node& root() const { return root_; }
  const std::vector<std::unique_ptr<KeySpec>>& keys() const { return keys_; }
  /// Markdown table of all keys, in declaration order.
  std::string to_markdown(const std::string& title) const;

 private:
  Node* node_for(const std::string& path, bool create);
  std::vector<std::unique_ptr<KeySpec>> keys_;
  Node root_;
};

/// Splits a dotted path into segments.
std::vector<std::string> split_path(const std::string& path);

}  // namespace beltlab::io
