#include "wristlab/io/parameter_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

std::string join_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string valid_keys() {
  std::string s = "preset";
  for (const ParameterField& f : parameter_fields()) s += ", " + f.name + ", " + f.name + "_scale";
  return s;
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
  // Explicit values first, then scale factors, whatever their order in the file.
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& [k, node] : table) {
      const std::string_view name = k.str();
      if (name == "preset") continue;
      const std::string key = join_key(key_path, name);
      const bool is_scale = name.size() > 6 && name.ends_with("_scale");
      const ParameterField* field =
          find_parameter_field(is_scale ? name.substr(0, name.size() - 6) : name);
      if (!field)
        throw InputError(key_location(source, k, node) + ": unknown key '" + key +
                         "' (valid: " + valid_keys() + ")");
      if (is_scale != (pass == 1)) continue;
      const double v = number_of(node, source, key);
      if (is_scale) {
        if (!(v > 0.0))
          throw InputError(toml_location(source, node) + ": key '" + key +
                           "' must be a positive factor");
        field->set(p, field->get(p) * v);
      } else {
        field->set(p, v);
      }
    }
  }
  if (const std::string problem = validate(p); !problem.empty())
    throw InputError(toml_location(source, table) + ": parameters" +
                     (key_path.empty() ? "" : " '" + key_path + "'") + ": " + problem);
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

}  // namespace wristlab
