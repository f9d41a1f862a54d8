#include "scene_config.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/known_names.hpp"
#include "toml_paths.hpp"

namespace beltlab::io {

namespace {

std::string join(const std::string& a, const std::string& b) {
  return a.empty() ? b : a + "." + b;
}

std::string where(const toml::node& n) {
  const auto& src = n.source();
  if (src.begin.line == 0) return "";
  return " (line " + std::to_string(src.begin.line) + ")";
}

[[noreturn]] void fail(const std::string& source, const std::string& msg) {
  throw InputError(source + ": " + msg);
}

bool in_range(const KeySpec& k, double v) {
  if (std::isnan(v)) return false;
  if (k.min_inclusive ? v < k.min : v <= k.min) return false;
  if (k.max_inclusive ? v > k.max : v >= k.max) return false;
  return true;
}

void check_number(const KeySpec& k, const std::string& path, const toml::node& n, double v,
                  const std::string& source) {
  if (!std::isfinite(v))
    fail(source, "key '" + path + "'" + where(n) + " = " + node_text(n) +
                     " is not a finite number; allowed " + k.range_text() + " " + k.unit + " (" +
                     k.doc + ")");
  if (!in_range(k, v))
    fail(source, "key '" + path + "'" + where(n) + " = " + node_text(n) +
                     " is out of range; allowed " + k.range_text() + " " + k.unit + " (" + k.doc +
                     ")");
}

std::optional<double> as_number(const toml::node& n) {
  if (n.is_floating_point()) return n.as_floating_point()->get();
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  return std::nullopt;
}

void check_leaf(const KeySpec& k, const std::string& path, const toml::node& n,
                const std::string& source) {
  auto type_error = [&]() {
    fail(source, "key '" + path + "'" + where(n) + " = " + node_text(n) + " has the wrong type; " +
                     "expected " + key_type_name(k.type) + ", allowed " + k.range_text() + " " +
                     k.unit + " (" + k.doc + ")");
  };
  // A list key's array, of the size the key asks for.
  const auto list = [&]() -> const toml::array& {
    if (!n.is_array()) type_error();
    const auto& arr = *n.as_array();
    if (k.list_size >= 0 && static_cast<int>(arr.size()) != k.list_size)
      fail(source, "key '" + path + "'" + where(n) + " has " + std::to_string(arr.size()) +
                       " values; expected " + std::to_string(k.list_size) + " (" + k.doc + ")");
    return arr;
  };
  switch (k.type) {
    case KeyType::Real: {
      auto v = as_number(n);
      if (!v) type_error();
      check_number(k, path, n, *v, source);
      break;
    }
    case KeyType::Integer: {
      if (!n.is_integer()) type_error();
      check_number(k, path, n, static_cast<double>(n.as_integer()->get()), source);
      break;
    }
    case KeyType::Boolean:
      if (!n.is_boolean()) type_error();
      break;
    case KeyType::String: {
      if (!n.is_string()) type_error();
      const std::string s = n.as_string()->get();
      if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end())
        fail(source, "key '" + path + "'" + where(n) + " = \"" + s + "\" is not allowed; " +
                         k.range_text() + " (" + k.doc + ")");
      break;
    }
    case KeyType::Vec3:
    case KeyType::RealList: {
      const toml::array& arr = list();
      for (const auto& e : arr) {
        auto v = as_number(e);
        if (!v) type_error();
        check_number(k, path, n, *v, source);
      }
      break;
    }
    case KeyType::StringList: {
      const toml::array& arr = list();
      for (const auto& e : arr)
        if (!e.is_string()) type_error();
      break;
    }
  }
}

void insert_default(toml::table& t, const std::string& name, const KeySpec& k) {
  struct V {
    toml::table& t;
    const std::string& name;
    void operator()(std::monostate) const {}
    void operator()(double d) const { t.insert(name, d); }
    void operator()(long long i) const { t.insert(name, static_cast<int64_t>(i)); }
    void operator()(bool b) const { t.insert(name, b); }
    void operator()(const std::string& s) const { t.insert(name, s); }
    void operator()(const std::vector<double>& v) const {
      toml::array a;
      for (double d : v) a.push_back(d);
      t.insert(name, std::move(a));
    }
    void operator()(const std::vector<std::string>& v) const {
      toml::array a;
      for (const auto& s : v) a.push_back(s);
      t.insert(name, std::move(a));
    }
  };
  std::visit(V{t, name}, k.default_value);
}

std::string known_keys(const SceneSchema::Node& n) {
  return known_names(std::views::keys(n.children));
}

bool is_array_of_tables(const toml::node& n) {
  const auto* arr = n.as_array();
  if (!arr) return false;
  for (const auto& e : *arr)
    if (!e.is_table()) return false;
  return true;
}

// Validates `t` against schema node `sn` and fills in defaults, recursively.
void resolve(toml::table& t, const SceneSchema::Node& sn, const std::string& concrete,
             const std::string& source) {
  // 1. Every key present must be known, of the right type and in range.
  for (auto&& [k, node] : t) {
    const std::string name(k.str());
    const std::string path = join(concrete, name);
    const SceneSchema::Node* child = nullptr;
    if (auto it = sn.children.find(name); it != sn.children.end())
      child = it->second.get();
    else if (auto it2 = sn.children.find(name + "[]"); it2 != sn.children.end())
      child = it2->second.get();
    else if (auto it3 = sn.children.find("*"); it3 != sn.children.end())
      child = it3->second.get();
    if (!child)
      fail(source, "unknown key '" + path + "'" + where(node) + "; known keys" +
                       (concrete.empty() ? "" : " under '" + concrete + "'") + ": " +
                       known_keys(sn));
    if (child->leaf) {
      check_leaf(*child->leaf, path, node, source);
    } else if (sn.children.count(name + "[]")) {
      if (!is_array_of_tables(node))
        fail(source, "key '" + path + "'" + where(node) + " must be an array of tables ([[" + path +
                         "]] blocks)");
      int i = 0;
      for (auto& e : *node.as_array())
        resolve(*e.as_table(), *child, path + "[" + std::to_string(i++) + "]", source);
    } else {
      if (!node.is_table())
        fail(source, "key '" + path + "'" + where(node) + " must be a table ([" + path +
                         "]); its keys: " + known_keys(*child));
      resolve(*node.as_table(), *child, path, source);
    }
  }
  // 2. Every key of the schema at this level that is absent gets its default, or is an error.
  for (const auto& [seg, child] : sn.children) {
    if (seg == "*" || seg.ends_with("[]")) continue;
    const std::string path = join(concrete, seg);
    if (child->leaf) {
      if (t.contains(seg)) continue;
      if (child->leaf->required)
        fail(source, "missing key '" + path + "': " + key_type_name(child->leaf->type) + " " +
                         child->leaf->range_text() + " " + child->leaf->unit + " (" +
                         child->leaf->doc + ")");
      insert_default(t, seg, *child->leaf);
    } else if (!t.contains(seg)) {
      t.insert(seg, toml::table{});
      resolve(*t[seg].as_table(), *child, path, source);
    }
  }
}

void flatten_into(const toml::table& t, const SceneSchema::Node& sn, const std::string& concrete,
                  std::vector<SceneConfig::FlatEntry>& out) {
  for (auto&& [k, node] : t) {
    const std::string name(k.str());
    const std::string path = join(concrete, name);
    const SceneSchema::Node* child = nullptr;
    bool array = false;
    if (auto it = sn.children.find(name); it != sn.children.end())
      child = it->second.get();
    else if (auto it2 = sn.children.find(name + "[]"); it2 != sn.children.end())
      child = it2->second.get(), array = true;
    else if (auto it3 = sn.children.find("*"); it3 != sn.children.end())
      child = it3->second.get();
    if (!child) continue;
    if (child->leaf) {
      out.push_back({path, node_text(node), child->leaf->unit});
    } else if (array) {
      int i = 0;
      for (const auto& e : *node.as_array())
        flatten_into(*e.as_table(), *child, path + "[" + std::to_string(i++) + "]", out);
    } else {
      flatten_into(*node.as_table(), *child, path, out);
    }
  }
}

}  // namespace

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string())
    os << '"' << n.as_string()->get() << '"';
  else if (n.is_table())
    os << "{table}";
  else
    n.visit([&](auto&& v) { os << v; });
  return os.str();
}

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + text + "': expected key=value, e.g. --set dem.dt=1e-5");
  // An element of an array of tables is named by its index, as a segment (particles.0.radius)
  // or in brackets (particles[0].radius): the bracket form is rewritten to the segment form.
  const std::string given = text.substr(0, eq);
  std::string key;
  for (size_t i = 0; i < given.size(); ++i) {
    if (given[i] != '[') {
      key += given[i];
      continue;
    }
    const size_t close = given.find(']', i);
    const std::string index =
        close == std::string::npos ? std::string() : given.substr(i + 1, close - i - 1);
    if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("--set '" + text +
                       "': an element of an array of tables is named by its index, from 0: "
                       "e.g. impact.particles[0].radius or impact.particles.0.radius");
    key += "." + index;
    i = close;
  }
  return {key, text.substr(eq + 1)};
}

void apply_overrides(toml::table& table, const std::vector<Override>& overrides) {
  for (const auto& o : overrides) {
    auto segs = split_path(o.key);
    toml::table* t = &table;
    for (size_t i = 0; i + 1 < segs.size(); ++i) {
      toml::node* n = &child_or_new_table(*t, segs[i]);
      // numeric segment into an array of tables: impact.particles.0.radius
      if (n->is_array() && i + 1 < segs.size()) {
        auto& arr = *n->as_array();
        size_t idx = 0;
        try {
          idx = std::stoul(segs[i + 1]);
        } catch (...) {
          throw InputError("--set " + o.key + ": '" + segs[i] + "' is an array; give an index");
        }
        if (idx >= arr.size() || !arr[idx].is_table())
          throw InputError("--set " + o.key + ": index " + segs[i + 1] + " out of range (" +
                           std::to_string(arr.size()) + " elements)");
        t = arr[idx].as_table();
        ++i;
        continue;
      }
      if (!n->is_table())
        throw InputError("--set " + o.key + ": '" + segs[i] + "' is a value, not a table");
      t = n->as_table();
    }
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + o.value);
    } catch (const toml::parse_error&) {
      parsed = toml::table{};
      parsed.insert("v", o.value);  // a bare word: a string
    }
    t->insert_or_assign(segs.back(), *parsed.get("v"));
  }
}

toml::table read_toml_file(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw InputError("scene file not found: " + file.string());
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << file.string() << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw InputError(os.str());
  }
}

std::string scene_name_of(const toml::table& table, const std::string& source) {
  const auto* n = table.get("scene");
  if (!n || !n->is_string())
    throw InputError(source + ": missing key 'scene' (string naming the scene builder)");
  return n->as_string()->get();
}

SceneConfig::SceneConfig(toml::table table, const SceneSchema& schema, std::string source)
    : table_(std::move(table)), schema_(&schema), source_(std::move(source)) {
  resolve(table_, schema.root(), "", source_);
}

std::string SceneConfig::to_toml() const {
  std::ostringstream os;
  os << table_;
  return os.str();
}

std::vector<SceneConfig::FlatEntry> SceneConfig::flatten() const {
  std::vector<FlatEntry> out;
  flatten_into(table_, schema_->root(), "", out);
  return out;
}

// ---- View ----

std::string SceneConfig::View::pattern_of(const std::string& key) const {
  return join(pattern_, key);
}
std::string SceneConfig::View::path_of(const std::string& key) const {
  return join(concrete_, key);
}

const KeySpec& SceneConfig::View::spec(const std::string& key) const {
  const KeySpec* k = schema_->find(pattern_of(key));
  if (!k) throw std::logic_error("scene key not in schema: " + pattern_of(key));
  return *k;
}

const toml::node& SceneConfig::View::node(const std::string& key) const {
  spec(key);
  const toml::node* n = table_->get(key);
  if (!n) throw std::logic_error("resolved scene lacks key " + path_of(key));
  return *n;
}

bool SceneConfig::View::has(const std::string& key) const {
  return table_->contains(key);
}

double SceneConfig::View::real(const std::string& key) const {
  return *as_number(node(key));
}
long long SceneConfig::View::integer(const std::string& key) const {
  return node(key).as_integer()->get();
}
bool SceneConfig::View::boolean(const std::string& key) const {
  return node(key).as_boolean()->get();
}
std::string SceneConfig::View::string(const std::string& key) const {
  return node(key).as_string()->get();
}
std::vector<double> SceneConfig::View::real_list(const std::string& key) const {
  std::vector<double> out;
  for (const auto& e : *node(key).as_array()) out.push_back(*as_number(e));
  return out;
}
Vec3 SceneConfig::View::vec3(const std::string& key) const {
  auto v = real_list(key);
  return Vec3(v[0], v[1], v[2]);
}
std::vector<std::string> SceneConfig::View::string_list(const std::string& key) const {
  std::vector<std::string> out;
  for (const auto& e : *node(key).as_array()) out.push_back(e.as_string()->get());
  return out;
}

SceneConfig::View SceneConfig::View::sub(const std::string& key) const {
  const toml::node* n = table_->get(key);
  if (!n || !n->is_table()) throw std::logic_error("section absent: " + path_of(key));
  // A table under a wildcard section (materials.grit) is matched by the schema's "*".
  std::string pat = pattern_of(key);
  if (!schema_->has_section(pat)) pat = join(pattern_, "*");
  return View(n->as_table(), pat, path_of(key), schema_);
}

std::vector<SceneConfig::View> SceneConfig::View::list(const std::string& key) const {
  std::vector<View> out;
  const toml::node* n = table_->get(key);
  if (!n) return out;
  int i = 0;
  for (const auto& e : *n->as_array())
    out.emplace_back(e.as_table(), pattern_of(key + "[]"),
                     path_of(key) + "[" + std::to_string(i++) + "]", schema_);
  return out;
}

std::vector<std::string> SceneConfig::View::names(const std::string& key) const {
  std::vector<std::string> out;
  const toml::node* n = table_->get(key);
  if (!n || !n->is_table()) return out;
  for (auto&& [k, v] : *n->as_table()) out.emplace_back(k.str());
  return out;
}

}  // namespace beltlab::io
