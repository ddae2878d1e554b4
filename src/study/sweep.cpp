#include "wristlab/study/sweep.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/toml.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxSweepPoints = 100000;  // a guard against typos, far above any real study




// Keys a sweep may vary: the preset, any parameter, any parameter's _scale.
bool sweepable(std::string_view key) {
  if (key == "preset") return true;
  if (key.size() > 6 && key.ends_with("_scale")) key.remove_suffix(6);
  return find_parameter_field(key) != nullptr;
}

std::string sweepable_keys() {
  std::string s = "preset";
  for (const ParameterField& f : parameter_fields()) s += ", " + f.name + ", " + f.name + "_scale";
  return s + ", tool.<key>, orthosis.<key> (docs/model.md#tool-and-orthosis), stiffness_limits.<entry> "
             "such as stiffness_limits.k_plus_beta (docs/model.md#large-angle-stiffness)";
}

bool before_in_file(const toml::node& a, const toml::node& b) {
  const auto& x = a.source().begin;
  const auto& y = b.source().begin;
  return x.line != y.line ? x.line < y.line : x.column < y.column;
}

struct SweepAxis {
  std::string key;
  std::vector<const toml::node*> values;
};

std::vector<SweepAxis> read_sweep_axes(const toml::table& sweep, const std::string& source) {
  std::vector<std::pair<std::string, const toml::node*>> keys;
  for (const auto& [k, node] : sweep) {
    if (k.str() == "kind") continue;
    // tool.mass_kg = [...] is a [sweep.tool] table in TOML: its keys are "tool.<key>".
    if ((k.str() == "tool" || k.str() == "orthosis" || k.str() == "stiffness_limits") && node.is_table()) {
      for (const auto& [sub, value] : *node.as_table())
        keys.emplace_back(std::string(k.str()) + "." + std::string(sub.str()), &value);
      continue;
    }
    keys.emplace_back(std::string(k.str()), &node);
  }
  std::sort(keys.begin(), keys.end(),
            [](const auto& a, const auto& b) { return before_in_file(*a.second, *b.second); });
  std::vector<SweepAxis> axes;
  for (const auto& [key, node] : keys) {
    const std::string where = toml_location(source, *node) + ": key 'sweep." + key + "'";
    if (!sweepable(key))
      throw InputError(toml_location(source, *node) + ": unknown key 'sweep." + key +
                       "' (valid: kind, " + sweepable_keys() + ")");
    const toml::array* arr = node->as_array();
    if (!arr || arr->empty())
      throw InputError(where + " must be a non-empty array of " +
                       (key == "preset" ? "preset names" : "numbers"));
    SweepAxis axis{key, {}};
    for (const toml::node& v : *arr) {
      const bool ok = key == "preset" ? v.is_string() : (v.is_integer() || v.is_floating_point());
      if (!ok)
        throw InputError(toml_location(source, v) + ": key 'sweep." + key + "': every value must be " +
                         (key == "preset" ? "a preset name (string)" : "a number"));
      axis.values.push_back(&v);
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

// Sets a parameter of a parameter table by its field name; "tool.mass_kg" goes into the
// table's [tool] sub-table, as a parameter file writes it.
void insert_parameter(toml::table& params, const std::string& key, const toml::node& v) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) {
    params.insert_or_assign(key, v);
    return;
  }
  const std::string table = key.substr(0, dot);
  if (!params.contains(table) || !params.get(table)->is_table()) params.insert_or_assign(table, toml::table{});
  params.get(table)->as_table()->insert_or_assign(key.substr(dot + 1), v);
}

SweepValue value_of(const toml::node& n) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.as_floating_point()->get();
}

// The points of a sweep: each a list of (axis, value index).
std::vector<std::vector<std::size_t>> sweep_indices(const std::vector<SweepAxis>& axes, SweepKind kind,
                                                    const std::string& where_kind) {
  std::vector<std::vector<std::size_t>> out;
  if (axes.empty()) return {{}};
  if (kind == SweepKind::kZip) {
    const std::size_t n = axes.front().values.size();
    for (const SweepAxis& a : axes)
      if (a.values.size() != n)
        throw InputError(where_kind + ": kind 'zip' needs lists of one length; 'sweep." +
                         axes.front().key + "' has " + std::to_string(n) + " values, 'sweep." + a.key +
                         "' has " + std::to_string(a.values.size()));
    for (std::size_t k = 0; k < n; ++k) out.emplace_back(axes.size(), k);
    return out;
  }
  std::size_t total = 1;
  for (const SweepAxis& a : axes) {
    total *= a.values.size();
    if (total > kMaxSweepPoints)
      throw InputError(where_kind + ": the grid has more than " + std::to_string(kMaxSweepPoints) +
                       " points");
  }
  std::vector<std::size_t> idx(axes.size(), 0);
  for (std::size_t k = 0; k < total; ++k) {
    out.push_back(idx);
    for (std::size_t a = axes.size(); a-- > 0;) {  // last axis varies fastest
      if (++idx[a] < axes[a].values.size()) break;
      idx[a] = 0;
    }
  }
  return out;
}

// The resolved table of one draw: its distribution and both of its numbers.
toml::table draw_table(const ParameterDraw& d) {
  switch (d.kind) {
    case ParameterDraw::Kind::kNormal: return toml::table{{"distribution", "normal"}, {"mean", d.a}, {"sd", d.b}};
    case ParameterDraw::Kind::kLognormal: return toml::table{{"distribution", "lognormal"}, {"median", d.a}, {"log_sd", d.b}};
    case ParameterDraw::Kind::kUniform: return toml::table{{"distribution", "uniform"}, {"low", d.a}, {"high", d.b}};
  }
  return {};
}

// kind = "monte_carlo": the design's keys and [sweep.draws] KEY = {distribution = ...}.
std::vector<SweepPoint> monte_carlo_sweep(TomlOptions& s, const Parameters& base, toml::table& resolved) {
  MonteCarloDesign d;
  OptionReader reader(s, "");
  d.fields(reader);
  auto add_draw = [&](const std::string& key, const toml::node& node) {
    TomlOptions t(node.as_table(), s.source(), "sweep.draws." + key);
    if (!node.is_table() || !sweepable(key) || key == "preset")
      throw InputError(toml_location(s.source(), node) + ": key 'sweep.draws." + key +
                       "' must be a parameter (or *_scale) with a table {distribution = ...}");
    ParameterDraw pd;
    pd.key = key;
    const std::string dist = t.string("distribution", "", {"normal", "lognormal", "uniform"});
    if (dist == "normal") {
      pd.kind = ParameterDraw::Kind::kNormal;
      pd.a = t.number("mean", 0.0, -1e9, 1e9);
      pd.b = t.number("sd", 0.0, 0.0, 1e9);
    } else if (dist == "lognormal") {
      pd.kind = ParameterDraw::Kind::kLognormal;
      pd.a = t.number("median", 1.0, 1e-12, 1e9);
      pd.b = t.number("log_sd", 0.0, 0.0, 10.0);
    } else if (dist == "uniform") {
      pd.kind = ParameterDraw::Kind::kUniform;
      pd.a = t.number("low", 0.0, -1e9, 1e9);
      pd.b = t.number("high", 0.0, -1e9, 1e9);
      if (pd.b < pd.a) throw InputError(t.where("high") + " must be >= low");
    } else {
      throw InputError(t.where("distribution") + " is missing (normal, lognormal or uniform)");
    }
    t.finish();
    d.draws.push_back(pd);
  };
  if (const toml::table* draws = s.table("draws")) {
    for (const auto& [k, node] : *draws) {
      const std::string key(k.str());
      // tool.mass_kg = {...} is a [sweep.draws.tool] table in TOML: its keys are "tool.<key>".
      if ((key == "tool" || key == "orthosis" || key == "stiffness_limits") && node.is_table() &&
          !node.as_table()->contains("distribution")) {
        for (const auto& [sub, value] : *node.as_table()) add_draw(key + "." + std::string(sub.str()), value);
        continue;
      }
      add_draw(key, node);
    }
  }
  if (const std::string e = validate(d); !e.empty()) throw InputError(s.where("kind") + ": " + e);
  resolved = options_table(d);
  toml::table draws;
  for (const ParameterDraw& pd : d.draws) {
    const std::size_t dot = pd.key.find('.');
    if (dot == std::string::npos) {
      draws.insert_or_assign(pd.key, draw_table(pd));
      continue;
    }
    const std::string table = pd.key.substr(0, dot);
    if (!draws.contains(table)) draws.insert(table, toml::table{});
    draws.get(table)->as_table()->insert_or_assign(pd.key.substr(dot + 1), draw_table(pd));
  }
  if (!draws.empty()) resolved.insert("draws", std::move(draws));
  std::vector<SweepPoint> points(d.samples);
  for (std::size_t k = 0; k < d.samples; ++k) {
    points[k].overrides = {{"sample", static_cast<double>(k)}};
    try {
      points[k].parameters = sample_subject(base, d, k);
    } catch (const InputError& e) {
      throw InputError(s.where("kind") + ": " + e.what());
    }
  }
  return points;
}

// kind = "files": files = ["subject1.toml", ...], each a parameter file (relative to the config).
std::vector<SweepPoint> file_sweep(TomlOptions& s, const std::string& base_dir, toml::table& resolved) {
  const toml::node* files = s.node("files");
  const toml::array* list = files ? files->as_array() : nullptr;
  if (!list || list->empty()) throw InputError(s.where("files") + " must be a non-empty array of parameter files");
  std::vector<SweepPoint> points;
  toml::array resolved_files;
  for (const toml::node& f : *list) {
    if (!f.is_string()) throw InputError(toml_location(s.source(), f) + ": key 'sweep.files': every entry must be a path");
    const std::string name = f.as_string()->get();
    SweepPoint p;
    p.overrides = {{"parameters_file", name}};
    resolved_files.push_back(fs::absolute(resolve_config_path(name, base_dir)).lexically_normal().string());
    try {
      p.parameters = load_parameters_file(resolve_config_path(name, base_dir));
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (from " + toml_location(s.source(), f) + ": key 'sweep.files')");
    }
    points.push_back(std::move(p));
  }
  resolved.insert("files", std::move(resolved_files));
  return points;
}

}  // namespace

std::string to_string(const SweepValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  std::ostringstream os;
  os << std::get<double>(v);
  return os.str();
}

std::string SweepPoint::label() const {
  if (overrides.empty()) return "base";
  std::string s;
  for (const auto& [k, v] : overrides) s += (s.empty() ? "" : ", ") + k + " = " + to_string(v);
  return s;
}

const char* to_string(SweepKind k) { return spelling(k).data(); }

Sweep read_sweep(TomlOptions& s, const toml::table* params, const Parameters& base, const std::string& base_dir) {
  Sweep out;
  const std::string source = s.source();
  OptionReader reader(s, base_dir);
  reader("kind", out.kind, "");
  if (out.kind == SweepKind::kMonteCarlo || out.kind == SweepKind::kFiles) {
    out.points = out.kind == SweepKind::kFiles ? file_sweep(s, base_dir, out.resolved)
                                               : monte_carlo_sweep(s, base, out.resolved);
    out.keys = {out.kind == SweepKind::kFiles ? "parameters_file" : "sample"};
    s.finish();
    out.resolved.insert("kind", std::string(to_string(out.kind)));
    return out;
  }
  const toml::table* sweep = s.present() ? s.raw() : nullptr;
  const std::vector<SweepAxis> axes = sweep ? read_sweep_axes(*sweep, source) : std::vector<SweepAxis>{};
  for (const SweepAxis& a : axes) out.keys.push_back(a.key);
  if (sweep && axes.empty())
    throw InputError(toml_location(source, *sweep) + ": key 'sweep' has no key to vary (valid: " +
                     sweepable_keys() + ")");
  if (sweep) {
    out.resolved = *sweep;
    out.resolved.insert_or_assign("kind", std::string(to_string(out.kind)));
  }
  for (const std::vector<std::size_t>& idx : sweep_indices(axes, out.kind, s.where("kind"))) {
    SweepPoint p;
    if (idx.empty()) {
      p.parameters = base;
      out.points.push_back(std::move(p));
      continue;
    }
    toml::table merged = params ? *params : toml::table{};
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const toml::node& v = *axes[a].values[idx[a]];
      p.overrides.emplace_back(axes[a].key, value_of(v));
      insert_parameter(merged, axes[a].key, v);
    }
    try {
      p.parameters = parameters_from_toml(merged, source, "parameters");
    } catch (const InputError& e) {
      // The merged table's copies carry no position: point at the first value of the point
      // and drop the inner message's bare file name.
      std::string inner = e.what();
      if (inner.rfind(source + ": ", 0) == 0) inner = inner.substr(source.size() + 2);
      const toml::node& first = *axes.front().values[idx.front()];
      throw InputError(toml_location(source, first) + ": sweep point {" + p.label() + "}: " + inner);
    }
    out.points.push_back(std::move(p));
  }
  return out;
}

}  // namespace wristlab
