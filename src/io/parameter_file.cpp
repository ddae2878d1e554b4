#include "wristlab/io/parameter_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "wristlab/common/error.hpp"
#include "wristlab/io/options_toml.hpp"

namespace wristlab {
namespace {

std::string join_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string valid_keys() {
  std::string s = "preset";
  for (const ParameterField& f : parameter_fields()) s += ", " + f.name + ", " + f.name + "_scale";
  return s + ", [tool], [orthosis], [stiffness_limits]";
}

constexpr std::string_view kLimits = "stiffness_limits";

// The five array keys of [stiffness_limits], from StiffnessLimits's declaration.
std::vector<std::string> limit_array_keys() {
  struct Keys {
    std::vector<std::string> out;
    void operator()(std::string_view k, std::vector<double>&, Range, std::string_view, std::string_view) {
      out.emplace_back(k);
    }
  } keys;
  StiffnessLimits probe;
  probe.fields(keys);
  return keys.out;
}

bool is_limit_array_key(std::string_view name) {
  for (const std::string& k : limit_array_keys())
    if (k == name) return true;
  return false;
}

std::string valid_limit_keys() {
  std::string s;
  for (const std::string& k : limit_array_keys()) s += (s.empty() ? "" : ", ") + k;
  return s + " (arrays of 3: alpha, beta, gamma), or one entry such as k_plus_beta or theta_plus_beta_deg "
             "(each also with _scale)";
}

std::string valid_attachment_keys(std::string_view table) {
  std::string s = table == "tool" ? "mass_kg, com_m, inertia_kg_m2" : "K, B";
  const std::string prefix = std::string(table) + ".";
  for (const ParameterField& f : attachment_fields())
    if (f.name.starts_with(prefix) && f.name != "tool.mass_kg") s += ", " + f.name.substr(prefix.size());
  return s + " (each also with _scale)";
}

double number_of(const toml::node& node, const std::string& source, const std::string& key) {
  std::optional<double> v;
  if (auto d = node.as_floating_point()) v = d->get();
  if (auto i = node.as_integer()) v = static_cast<double>(i->get());
  if (!v)
    throw InputError(toml_location(source, node) + ": key '" + key + "' must be a number");
  if (!std::isfinite(*v))
    throw InputError(toml_location(source, node) + ": key '" + key + "' must be finite");
  return *v;
}

// Where a key stands (toml++ keeps the key's position; fall back on its value's).
std::string key_location(const std::string& source, const toml::key& k, const toml::node& value) {
  if (k.source().begin.line > 0) {
    std::ostringstream os;
    os << source << ':' << k.source().begin.line << ':' << k.source().begin.column;
    return os.str();
  }
  return toml_location(source, value);
}

// A 3-vector or a 3x3 matrix of numbers from a TOML array (of arrays).
Eigen::Vector3d vector_of(const toml::node& node, const std::string& source, const std::string& key) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 3)
    throw InputError(toml_location(source, node) + ": key '" + key + "' must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = number_of(*a->get(i), source, key);
  return v;
}

Eigen::Matrix3d matrix_of(const toml::node& node, const std::string& source, const std::string& key) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 3)
    throw InputError(toml_location(source, node) + ": key '" + key +
                     "' must be a 3 x 3 array of numbers ([[..], [..], [..]])");
  Eigen::Matrix3d m;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d row = vector_of(*a->get(i), source, key);
    m.row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
  const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * (1.0 + m.cwiseAbs().maxCoeff()))
    throw InputError(toml_location(source, node) + ": key '" + key + "' must be symmetric");
  return m;
}

// One parameter of a table: the field it sets (with "_scale", a factor), or a vector or matrix
// key of [tool] or [orthosis].
struct Entry {
  const toml::key* key;
  const toml::node* node;
  std::string full_key;   // as written, for errors ("parameters.tool.mass_kg")
  std::string field;      // "tool.mass_kg", or the composite key "tool.com_m"
  bool composite = false;
  bool scale = false;
};

void collect(const toml::table& table, const std::string& source, const std::string& key_path,
             std::string_view attachment, std::vector<Entry>& out) {
  for (const auto& [k, node] : table) {
    const std::string_view name = k.str();
    if (attachment.empty() && name == "preset") continue;
    const std::string key = join_key(key_path, name);
    if (attachment.empty() && name == kLimits) {
      // Its arrays are read whole (apply_composite); single entries are fields as any other.
      if (!node.is_table())
        throw InputError(key_location(source, k, node) + ": key '" + key + "' must be a table (valid keys: " +
                         valid_limit_keys() + ")");
      for (const auto& [sub, value] : *node.as_table()) {
        if (is_limit_array_key(sub.str())) continue;
        Entry e{&sub, &value, join_key(key, sub.str()), std::string(kLimits) + "." + std::string(sub.str())};
        e.scale = sub.str().size() > 6 && sub.str().ends_with("_scale");
        if (e.scale) e.field.resize(e.field.size() - 6);
        if (!find_parameter_field(e.field))
          throw InputError(key_location(source, sub, value) + ": unknown key '" + e.full_key +
                           "' (valid: " + valid_limit_keys() + ")");
        out.push_back(std::move(e));
      }
      Entry whole{&k, &node, key, std::string(kLimits)};
      whole.composite = true;
      out.push_back(std::move(whole));
      continue;
    }
    if (attachment.empty() && (name == "tool" || name == "orthosis")) {
      if (!node.is_table())
        throw InputError(key_location(source, k, node) + ": key '" + key + "' must be a table (valid keys: " +
                         valid_attachment_keys(name) + ")");
      collect(*node.as_table(), source, key, name, out);
      continue;
    }
    const std::string prefix = attachment.empty() ? "" : std::string(attachment) + ".";
    Entry e{&k, &node, key, prefix + std::string(name)};
    e.composite = (attachment == "tool" && (name == "com_m" || name == "inertia_kg_m2")) ||
                  (attachment == "orthosis" && (name == "K" || name == "B"));
    if (!e.composite) {
      e.scale = name.size() > 6 && name.ends_with("_scale");
      if (e.scale) e.field.resize(e.field.size() - 6);
      if (!find_parameter_field(e.field))
        throw InputError(key_location(source, k, node) + ": unknown key '" + key + "' (valid: " +
                         (attachment.empty() ? valid_keys() : valid_attachment_keys(attachment)) + ")");
    }
    out.push_back(std::move(e));
  }
}

void apply_composite(Parameters& p, const Entry& e, const std::string& source) {
  if (e.field == "tool.com_m") p.tool.com_m = vector_of(*e.node, source, e.full_key);
  else if (e.field == "tool.inertia_kg_m2") p.tool.inertia_kg_m2 = matrix_of(*e.node, source, e.full_key);
  else if (e.field == "orthosis.K") p.orthosis.K = matrix_of(*e.node, source, e.full_key);
  else if (e.field == "orthosis.B") p.orthosis.B = matrix_of(*e.node, source, e.full_key);
  else if (e.field == kLimits) {
    // The arrays, on the defaults; the single entries were checked as fields by collect().
    TomlOptions t(e.node->as_table(), source, e.full_key);
    for (const auto& [sub, value] : *e.node->as_table()) {
      if (!is_limit_array_key(sub.str())) {
        t.node(std::string(sub.str()));
        continue;
      }
      // A value that is not finite, at its element (the reader would refuse the whole array).
      if (const toml::array* a = value.as_array())
        for (const toml::node& x : *a)
          if (const auto* d = x.as_floating_point(); d && !std::isfinite(d->get()))
            throw InputError(toml_location(source, x) + ": key '" + join_key(e.full_key, sub.str()) +
                             "': every entry must be a finite number");
    }
    StiffnessLimits limits;
    OptionReader reader(t, "");
    limits.fields(reader);
    t.finish();
    p.stiffness_limits = std::move(limits);
  }
}

// A value of the stiffness limits that breaks a rule, at the key that gave it: a single entry
// (KEY_beta), the array's element, the array, or the table.
void check_stiffness_limits(const Parameters& p, const toml::table& table, const std::string& source,
                            const std::string& key_path) {
  if (!p.stiffness_limits) return;
  const StiffnessLimits::Problem problem = p.stiffness_limits->problem();
  if (problem.key.empty()) return;
  const std::string array_key = std::string(kLimits) + "." + problem.key;
  std::string where = toml_location(source, table), key = join_key(key_path, array_key);
  const toml::table* limits = table.get(kLimits) ? table.get(kLimits)->as_table() : nullptr;
  if (limits) where = toml_location(source, *limits);
  const std::string entry = problem.joint >= 0 ? stiffness_limit_entry(problem.key, problem.joint) : "";
  const toml::node* given = nullptr;
  for (const std::string& name : {entry, entry + "_scale"})
    if (!entry.empty() && !given && limits && limits->get(name)) {
      given = limits->get(name);
      key = join_key(key_path, std::string(kLimits) + "." + name);
    }
  for (const std::string& name : {std::string(kLimits) + "." + entry, std::string(kLimits) + "." + entry + "_scale"})
    if (!entry.empty() && !given && table.get(name)) {
      given = table.get(name);
      key = join_key(key_path, name);
    }
  if (!given && limits && limits->get(problem.key)) {
    given = limits->get(problem.key);
    const toml::array* a = given->as_array();
    if (a && problem.joint >= 0 && static_cast<std::size_t>(problem.joint) < a->size())
      given = a->get(static_cast<std::size_t>(problem.joint));
  }
  if (given) where = toml_location(source, *given);
  throw InputError(where + ": key '" + key + "': " + problem.message);
}

}  // namespace

Parameters parameters_from_toml(const toml::table& table, const std::string& source,
                                const std::string& key_path) {
  Parameters p = mean_parameters();
  if (const toml::node* preset = table.get("preset")) {
    const auto name = preset->value<std::string>();
    const std::string key = join_key(key_path, "preset");
    if (!name) throw InputError(toml_location(source, *preset) + ": key '" + key + "' must be a string");
    try {
      p = preset_parameters(*name);
    } catch (const InputError& e) {
      throw InputError(toml_location(source, *preset) + ": key '" + key + "': " + e.what());
    }
  }
  std::vector<Entry> entries;
  collect(table, source, key_path, "", entries);
  // Vectors and matrices first, then explicit values (which may overwrite one of their
  // entries), then scale factors, whatever their order in the file.
  for (const Entry& e : entries)
    if (e.composite) apply_composite(p, e, source);
  for (const Entry& e : entries)
    if (!e.composite && !e.scale) find_parameter_field(e.field)->set(p, number_of(*e.node, source, e.full_key));
  for (const Entry& e : entries) {
    if (!e.scale) continue;
    const double v = number_of(*e.node, source, e.full_key);
    if (!(v > 0.0))
      throw InputError(toml_location(source, *e.node) + ": key '" + e.full_key + "' must be a positive factor");
    const ParameterField& field = *find_parameter_field(e.field);
    field.set(p, field.get(p) * v);
  }
  check_stiffness_limits(p, table, source, key_path);
  if (const std::string problem = validate(p); !problem.empty()) {
    // A broken tool or orthosis rule is reported at its own table.
    for (const char* part : {"tool", "orthosis"}) {
      const toml::node* sub = table.get(part);
      if (sub && problem.find(part) != std::string::npos)
        throw InputError(toml_location(source, *sub) + ": key '" + join_key(key_path, part) + "': " + problem);
    }
    throw InputError(toml_location(source, table) + ": parameters" +
                     (key_path.empty() ? "" : " '" + key_path + "'") + ": " + problem);
  }
  return p;
}

Parameters load_parameters_file(const std::string& path) {
  const toml::table root = parse_toml_file(path, "parameter file");
  if (const toml::node* t = root.get("parameters")) {
    if (!t->is_table())
      throw InputError(toml_location(path, *t) + ": key 'parameters' must be a table");
    for (const auto& [k, node] : root)
      if (k.str() != "parameters")
        throw InputError(toml_location(path, node) + ": unknown key '" + std::string(k.str()) +
                         "' (a parameter file holds a [parameters] table or bare parameters)");
    return parameters_from_toml(*t->as_table(), path, "parameters");
  }
  return parameters_from_toml(root, path, "");
}

ConfiguredParameters parameters_from_node(const toml::node* node, const std::string& source,
                                          const std::string& key, const std::string& base_dir) {
  if (!node) return {mean_parameters(), "preset mean (default)"};
  const std::string where = toml_location(source, *node) + ": key '" + key + "'";
  if (auto name = node->value<std::string>()) {
    const auto presets = preset_names();
    const bool preset = std::find(presets.begin(), presets.end(), *name) != presets.end();
    const std::string file = resolve_config_path(*name, base_dir);
    try {
      return {resolve_parameters(preset ? *name : file), (preset ? "preset " : "file ") + *name};
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  if (const toml::table* t = node->as_table()) {
    std::ostringstream text;
    text << toml::toml_formatter(*t, toml::format_flags::none);
    std::string d = text.str();
    std::replace(d.begin(), d.end(), '\n', ' ');
    return {parameters_from_toml(*t, source, key), d};
  }
  throw InputError(where + " must be a preset name, a TOML file or a table");
}

Parameters resolve_parameters(const std::string& preset_or_file) {
  for (const std::string& name : preset_names())
    if (preset_or_file == name) return preset_parameters(name);
  if (preset_or_file.ends_with(".toml") || std::filesystem::exists(preset_or_file))
    return load_parameters_file(preset_or_file);
  throw InputError("--params '" + preset_or_file +
                   "': not a preset (male, female, mean) nor a TOML file");
}

toml::table parameters_table(const Parameters& p) {
  toml::table out;
  // The stiffness limits as the arrays a parameter file gives them.
  if (p.stiffness_limits) out.insert(kLimits, options_table(*p.stiffness_limits));
  for (const ParameterField* f : fields_in_use(p)) {
    if (f->name.starts_with(std::string(kLimits) + ".")) continue;
    const std::size_t dot = f->name.find('.');
    if (dot == std::string::npos) {
      out.insert_or_assign(f->name, f->get(p));
      continue;
    }
    const std::string table = f->name.substr(0, dot);
    if (!out.contains(table)) out.insert(table, toml::table{});
    out.get(table)->as_table()->insert_or_assign(f->name.substr(dot + 1), f->get(p));
  }
  return out;
}

}  // namespace wristlab
