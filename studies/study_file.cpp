#include "study_file.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <sstream>
#include <system_error>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/scene_config.hpp"

namespace beltlab::studies {

namespace fs = std::filesystem;

bool is_study_file(const std::string& name) {
  return name.ends_with(".toml") || fs::is_regular_file(name);
}

namespace {

// The keys a study file may hold, in the order docs/studies.md lists them.
const std::vector<std::string> kTopKeys = {"name",       "summary", "scene", "outputs",
                                           "replicates", "fixed",   "sweep"};
const std::vector<std::string> kSweepKeys = {"key", "name", "values"};
// Replicates beyond this are a typo rather than a study (each is a full run per grid point).
constexpr long long kMaxReplicates = 1000;

std::string line_of(const toml::node& n) {
  const auto line = n.source().begin.line;
  return line == 0 ? "" : " (line " + std::to_string(line) + ")";
}

/// Errors name the file and the field.
struct Reader {
  std::string source;
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    // Messages that start with a line number "(line 3)" or a value "= 2" follow the field.
    throw InputError(source + ": '" + field + "'" + (message.starts_with(' ') ? "" : " ") +
                     message);
  }
  void only_keys(const toml::table& t, const std::vector<std::string>& allowed,
                 const std::string& where) const {
    for (auto&& [k, v] : t)
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
        fail(where + std::string(k.str()),
             line_of(v) + ": unknown key; allowed: " + known_names(allowed));
  }
  std::string string(const toml::table& t, const std::string& key, const std::string& field,
                     const std::string& dflt, bool required) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(field, "is missing (a string)");
      return dflt;
    }
    if (!n->is_string()) fail(field, line_of(*n) + ": expected a string");
    return n->as_string()->get();
  }
};

// File names and HDF5 group names: letters, digits and . _ + - (numbers such as -1.5e-05).
bool file_name_safe(const std::string& s) {
  return !s.empty() && s.front() != '.' && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '+' || c == '-';
  });
}

/// The exact TOML text of a value (toml++'s own writer), for an io::Override.
std::string toml_text(const toml::node& value) {
  toml::table t;
  t.insert("v", value);
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::format_flags::none);
  const std::string s = os.str();
  return s.substr(s.find('=') + 2);
}

/// Every leaf of a (possibly nested) table as a dotted key: [fixed] holds "belt.speed" = 2 as
/// well as belt.speed = 2 or [fixed.belt] speed = 2, all the same override.
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (v.is_table())
      flatten(*v.as_table(), key, out);
    else
      out.emplace_back(key, &v);
  }
}

/// The schema entry of a dotted override key of the template (the path --set takes:
/// pairs.0.friction, materials.grit.density), or an InputError naming the field and the keys
/// that exist where the path left the schema.
const io::KeySpec& schema_key(const Reader& r, const std::string& field, const std::string& key,
                              const io::SceneSchema& schema, const toml::table& scene_table,
                              const std::string& scene) {
  const io::SceneSchema::Node* node = &schema.root();
  const toml::node* data = &scene_table;  // the template's value along the path, if any
  const auto segs = io::split_path(key);
  std::string walked;
  const auto no_key = [&](const std::string& seg) {
    r.fail(field, "= \"" + key + "\": the " + scene + " scene has no key '" +
                      (walked.empty() ? seg : walked + "." + seg) + "'; keys " +
                      (walked.empty() ? "at the top" : "under '" + walked + "'") + ": " +
                      known_names(std::views::keys(node->children)) + " (docs/scene_reference.md)");
  };
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string& seg = segs[i];
    if (node->leaf)
      r.fail(field, "= \"" + key + "\": '" + walked + "' is a key of its own, not a table");
    const toml::node* next = data && data->is_table() ? data->as_table()->get(seg) : nullptr;
    if (auto it = node->children.find(seg); it != node->children.end()) {
      node = it->second.get();
    } else if (auto arr = node->children.find(seg + "[]"); arr != node->children.end()) {
      // An array of tables takes an element index of the template's array (pairs.0.friction).
      const toml::array* a = next ? next->as_array() : nullptr;
      const size_t n = a ? a->size() : 0;
      size_t index = 0;
      const bool numeric = i + 1 < segs.size() && !segs[i + 1].empty() &&
                           std::all_of(segs[i + 1].begin(), segs[i + 1].end(),
                                       [](unsigned char c) { return std::isdigit(c) != 0; });
      if (numeric) index = std::stoul(segs[i + 1]);
      if (!numeric || index >= n)
        r.fail(field, "= \"" + key + "\": '" + seg + "' is an array of " + std::to_string(n) +
                          " tables in the template; give an index 0 ... " +
                          std::to_string(n == 0 ? 0 : n - 1) + ", e.g. " + seg + ".0.<key>");
      node = arr->second.get();
      next = &(*a)[index];
      walked += (walked.empty() ? "" : ".") + seg;
      ++i;
    } else if (auto any = node->children.find("*"); any != node->children.end()) {
      node = any->second.get();
    } else {
      no_key(seg);
    }
    walked += (walked.empty() ? "" : ".") + segs[i];
    data = next;
  }
  if (!node->leaf) {
    const auto full_key = [&](const auto& child) { return key + "." + child.first; };
    r.fail(field, "= \"" + key + "\" is a section, not a key; its keys: " +
                      known_names(node->children, full_key));
  }
  return *node->leaf;
}

fs::path find_scene(const Reader& r, const std::string& scene, const fs::path& study_dir,
                    const fs::path& data_dir) {
  const fs::path relative = study_dir / scene;
  if (fs::is_regular_file(relative)) return relative;
  const fs::path named = data_dir / "scenes" / (scene.ends_with(".toml") ? scene : scene + ".toml");
  if (scene.find('/') == std::string::npos && fs::is_regular_file(named)) return named;
  std::vector<std::string> names;
  std::error_code no_folder;  // an empty list then; the message still names what was tried
  for (const auto& e : fs::directory_iterator(data_dir / "scenes", no_folder))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  r.fail("scene", "= \"" + scene + "\": no file " + relative.string() +
                      " and not a scene of data/scenes (" + known_names(names) + ")");
}

std::string label_value(double v) {
  char buf[32];
  // 10 significant digits: values given in a file as decimals keep their digits (0.3, 1e-05),
  // and values closer than that are refused as duplicate labels.
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

struct Sweep {
  StudyAxis axis;
  std::vector<double> values;
  std::vector<std::string> texts;  // TOML text of each value, exactly as given
};

Sweep read_sweep(const Reader& r, const toml::table& t, size_t index, const io::SceneSchema& schema,
                 const toml::table& scene_table, const std::string& scene) {
  const std::string at = "sweep[" + std::to_string(index) + "].";
  r.only_keys(t, kSweepKeys, at);
  Sweep s;
  s.axis.key = r.string(t, "key", at + "key", "", true);
  const io::KeySpec& spec = schema_key(r, at + "key", s.axis.key, schema, scene_table, scene);
  s.axis.unit = spec.unit;
  const bool integer = spec.type == io::KeyType::Integer;
  if (!integer && spec.type != io::KeyType::Real)
    r.fail(at + "key", "= \"" + s.axis.key + "\" is a " + io::key_type_name(spec.type) +
                           " key; only real and integer keys can be swept (set it in [fixed], "
                           "one study file per value)");
  s.axis.short_name = r.string(t, "name", at + "name", io::split_path(s.axis.key).back(), false);
  if (!file_name_safe(s.axis.short_name) || s.axis.short_name.find('_') != std::string::npos)
    r.fail(at + "name", "= \"" + s.axis.short_name +
                            "\": a label prefix must be letters, digits, '.', '+' or '-' "
                            "(no '_': it separates the swept keys in a label)");
  const toml::node* values = t.get("values");
  if (!values) r.fail(at + "values", "is missing (a list of numbers)");
  const toml::array* a = values->as_array();
  if (!a) r.fail(at + "values", line_of(*values) + ": expected a list of numbers, e.g. [1, 2]");
  if (a->empty())
    r.fail(at + "values", line_of(*values) + ": the list is empty; give at least one value");
  for (const auto& v : *a) {
    if (integer ? !v.is_integer() : !v.is_number())
      r.fail(at + "values", line_of(v) + ": " + io::node_text(v) + " is not " +
                                (integer ? "an integer" : "a number") + " (" + s.axis.key + " is " +
                                io::key_type_name(spec.type) + ", allowed " + spec.range_text() +
                                (spec.unit == "-" ? "" : " " + spec.unit) + ")");
    s.values.push_back(v.value<double>().value());
    s.texts.push_back(toml_text(v));
  }
  return s;
}

}  // namespace

StudyDefinition load_study_file(const fs::path& file, const fs::path& data_dir) {
  if (!fs::is_regular_file(file))
    throw InputError("study file not found: " + file.string() +
                     " (built-in studies: " + known_names(study_names()) + ")");
  const toml::table t = io::read_toml_file(file);
  const Reader r{file.string()};
  r.only_keys(t, kTopKeys, "");

  StudyDefinition d;
  d.name = r.string(t, "name", "name", file.stem().string(), false);
  if (!file_name_safe(d.name))
    r.fail("name", "= \"" + d.name +
                       "\": letters, digits, '.', '_', '+' or '-' (it names the "
                       "default output folder)");
  d.summary = r.string(t, "summary", "summary", "user study " + file.filename().string(), false);

  const std::string scene_name = r.string(t, "scene", "scene", "", true);
  const fs::path scene_file = find_scene(r, scene_name, file.parent_path(), data_dir);
  const toml::table scene_table = io::read_scene_file(scene_file);
  const std::string scene = io::scene_name_of(scene_table, scene_file.string());
  const io::SceneSchema& schema = fullmodel::scene_schema(scene);

  long long replicates = 1;
  if (const toml::node* n = t.get("replicates")) {
    if (!n->is_integer() || n->as_integer()->get() < 1 || n->as_integer()->get() > kMaxReplicates)
      r.fail("replicates", "= " + io::node_text(*n) + line_of(*n) + ": an integer in [1, " +
                               std::to_string(kMaxReplicates) +
                               "] (runs with other seeds per grid point)");
    replicates = n->as_integer()->get();
  }

  if (const toml::node* n = t.get("outputs")) {
    const toml::array* a = n->as_array();
    if (!a || a->empty())
      r.fail("outputs", line_of(*n) +
                            ": a non-empty list of result names (leave it out for "
                            "every scalar result)");
    for (const auto& o : *a) {
      if (!o.is_string())
        r.fail("outputs", line_of(o) + ": " + io::node_text(o) + " is not a string");
      d.outputs.push_back(o.as_string()->get());
    }
  }

  std::vector<io::Override> fixed;
  if (const toml::node* n = t.get("fixed")) {
    if (!n->is_table()) r.fail("fixed", line_of(*n) + ": expected a table ([fixed] key = value)");
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    flatten(*n->as_table(), "", leaves);
    for (const auto& [key, value] : leaves) {
      schema_key(r, "fixed." + key, key, schema, scene_table, scene);
      fixed.push_back({key, toml_text(*value)});
    }
  }

  const toml::node* sweep = t.get("sweep");
  if (!sweep) r.fail("sweep", "is missing: give at least one [[sweep]] with key and values");
  const toml::array* sweeps = sweep->as_array();
  if (!sweeps || sweeps->empty() || !sweeps->is_array_of_tables())
    r.fail("sweep",
           line_of(*sweep) + ": expected [[sweep]] tables (key = \"...\", values = [...])");
  std::vector<Sweep> axes;
  for (size_t i = 0; i < sweeps->size(); ++i) {
    axes.push_back(read_sweep(r, *(*sweeps)[i].as_table(), i, schema, scene_table, scene));
    for (size_t j = 0; j < i; ++j) {
      if (axes[j].axis.key == axes[i].axis.key)
        r.fail("sweep[" + std::to_string(i) + "].key", "= \"" + axes[i].axis.key +
                                                           "\" is swept twice (also sweep[" +
                                                           std::to_string(j) + "])");
      if (axes[j].axis.short_name == axes[i].axis.short_name)
        r.fail("sweep[" + std::to_string(i) + "].name",
               "= \"" + axes[i].axis.short_name + "\" is also sweep[" + std::to_string(j) +
                   "]'s label prefix; give each sweep its own name");
    }
    for (const auto& [key, text] : fixed)
      if (key == axes[i].axis.key)
        r.fail("fixed." + key, "is also swept (sweep[" + std::to_string(i) + "]); keep one");
  }
  for (const auto& a : axes) d.axes.push_back(a.axis);

  // The full-factorial grid, the first sweep varying slowest (the order a table is read in).
  std::vector<size_t> at(axes.size(), 0);
  std::map<std::string, std::string> first_use;  // label -> the values that made it
  for (bool more = true; more;) {
    std::string label, values, case_name;
    StudyPoint p;
    p.scene_file = scene_file;
    p.overrides = fixed;
    for (size_t k = 0; k < axes.size(); ++k) {
      const Sweep& s = axes[k];
      const std::string part = s.axis.short_name + label_value(s.values[at[k]]);
      label += (k == 0 ? "" : "_") + part;
      if (k > 0) case_name += (k == 1 ? "" : "_") + part;
      values += (k == 0 ? "" : ", ") + s.axis.key + " = " + s.texts[at[k]];
      p.coordinates.emplace_back(s.axis.key, s.values[at[k]]);
      p.overrides.push_back({s.axis.key, s.texts[at[k]]});
    }
    p.case_name = axes.size() > 1 ? case_name : d.name;
    if (auto [it, fresh] = first_use.emplace(label, values); !fresh)
      r.fail("sweep", "values give the label '" + label + "' twice (" + it->second + "; " + values +
                          "): give distinct values (labels keep 10 digits)");
    for (long long rep = 0; rep < replicates; ++rep) {
      StudyPoint q = p;
      if (replicates > 1) {
        q.label = label + "_r" + std::to_string(rep);
        q.coordinates.emplace_back("replicate", static_cast<double>(rep));
      } else {
        q.label = label;
      }
      d.points.push_back(std::move(q));
    }
    // The next grid point: the last sweep varies fastest.
    more = false;
    for (size_t k = axes.size(); k-- > 0;) {
      if (++at[k] < axes[k].values.size()) {
        more = true;
        break;
      }
      at[k] = 0;
    }
  }
  return d;
}

}  // namespace beltlab::studies
