#include "wristlab/study/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "analysis_config.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/share_dir.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/subject_sampling.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxSweepPoints = 100000;  // a guard against typos, far above any real study

std::string json_of(const toml::table* t) {
  if (!t) return "{}";
  std::ostringstream os;
  os << toml::json_formatter(*t);
  return os.str();
}



// Keys a sweep may vary: the preset, any parameter, any parameter's _scale.
bool sweepable(std::string_view key) {
  if (key == "preset") return true;
  if (key.size() > 6 && key.ends_with("_scale")) key.remove_suffix(6);
  return find_parameter_field(key) != nullptr;
}

std::string sweepable_keys() {
  std::string s = "preset";
  for (const ParameterField& f : parameter_fields()) s += ", " + f.name + ", " + f.name + "_scale";
  return s + ", tool.<key>, orthosis.<key> (docs/model.md#tool-and-orthosis)";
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
    if ((k.str() == "tool" || k.str() == "orthosis") && node.is_table()) {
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

// kind = "monte-carlo": samples, seed, between_presets and [sweep.draws] KEY = {distribution = ...}.
std::vector<SweepPoint> monte_carlo_sweep(TomlOptions& s, const Parameters& base) {
  MonteCarloDesign d;
  d.samples = static_cast<std::size_t>(s.integer("samples", static_cast<long>(d.samples), 1, 1000000));
  d.seed = static_cast<std::uint64_t>(s.integer("seed", static_cast<long>(d.seed), 0, 1L << 62));
  d.between_presets = s.boolean("between_presets", d.between_presets);
  d.max_redraws = static_cast<int>(s.integer("max_redraws", d.max_redraws, 0, 100000));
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
      if ((key == "tool" || key == "orthosis") && node.is_table() && !node.as_table()->contains("distribution")) {
        for (const auto& [sub, value] : *node.as_table()) add_draw(key + "." + std::string(sub.str()), value);
        continue;
      }
      add_draw(key, node);
    }
  }
  if (const std::string e = validate(d); !e.empty()) throw InputError(s.where("kind") + ": " + e);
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
std::vector<SweepPoint> file_sweep(TomlOptions& s, const std::string& base_dir) {
  const toml::node* files = s.node("files");
  const toml::array* list = files ? files->as_array() : nullptr;
  if (!list || list->empty()) throw InputError(s.where("files") + " must be a non-empty array of parameter files");
  std::vector<SweepPoint> points;
  for (const toml::node& f : *list) {
    if (!f.is_string()) throw InputError(toml_location(s.source(), f) + ": key 'sweep.files': every entry must be a path");
    const std::string name = f.as_string()->get();
    SweepPoint p;
    p.overrides = {{"parameters_file", name}};
    try {
      p.parameters = load_parameters_file(resolve_config_path(name, base_dir));
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (from " + toml_location(s.source(), f) + ": key 'sweep.files')");
    }
    points.push_back(std::move(p));
  }
  return points;
}

}  // namespace

bool is_valid_study_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '-';
  });
}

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

const char* to_string(SummaryMode m) { return m == SummaryMode::kCompact ? "compact" : "full"; }

SummaryMode default_summary_mode(std::size_t sweep_points) {
  return sweep_points > kCompactSummaryAbovePoints ? SummaryMode::kCompact : SummaryMode::kFull;
}

const char* to_string(SweepKind k) {
  switch (k) {
    case SweepKind::kGrid: return "grid";
    case SweepKind::kZip: return "zip";
    case SweepKind::kMonteCarlo: return "monte-carlo";
    case SweepKind::kFiles: return "files";
  }
  return "grid";
}

StudyConfig parse_study_config(const std::string& text, const std::string& source,
                               const std::string& base_dir) {
  const toml::table root = parse_toml(text, source);
  StudyConfig c;
  c.source = source;
  c.text = text;
  TomlOptions top(&root, source, "");

  // Name, description, output folder.
  if (!top.has("study")) throw InputError(source + ": missing key 'study' (the study's name)");
  c.name = top.string("study", "");
  if (!is_valid_study_name(c.name))
    throw InputError(top.where("study") + " must be a name of letters, digits, '.', '_' or '-'");
  c.description = top.string("description", "");
  // `output = "folder"`, or a table [output] with the folder and the summary's extent.
  std::string output;
  std::string summary;
  const toml::node* trajectories = nullptr;  // checked once the hypotheses are known
  if (const toml::node* o = top.node("output"); o && o->is_table()) {
    TomlOptions t(o->as_table(), source, "output");
    output = t.string("folder", "");
    summary = t.string("summary", "", {"full", "compact"});
    trajectories = t.node("trajectories");
    t.finish();
  } else if (o && !o->is_string()) {
    throw InputError(top.where("output") + " must be a string (the output folder) or a table "
                     "[output] (folder, summary, trajectories)");
  } else {
    output = top.string("output", "");
  }
  c.output_dir = output.empty() ? (fs::path("results") / c.name).string() : resolve_config_path(output, base_dir);

  // Parameters: the base set; sweep points are checked below.
  const toml::table empty;
  const toml::table* params = top.table("parameters");
  c.parameters_json = json_of(params);
  const Parameters base = parameters_from_toml(params ? *params : empty, source, "parameters");

  // Targets.
  {
    TomlOptions t(top.table("targets"), source, "targets");
    const TargetOptions d;
    c.targets.count = static_cast<int>(t.integer("count", d.count, 1, 3600));
    c.targets.radius_deg = t.number("radius_deg", d.radius_deg, 0.1, 60.0);
    t.finish();
  }

  // Hypotheses: the list to run, then each one's options table, checked by the hypothesis.
  {
    TomlOptions h(top.table("hypotheses"), source, "hypotheses");
    const toml::node* run = h.node("run");
    if (!run) throw InputError(h.where("run") + " is missing (the list of hypotheses to run)");
    const toml::array* names = run->as_array();
    if (!names || names->empty())
      throw InputError(h.where("run") + " must be a non-empty array of hypothesis names");
    const std::vector<HypothesisInfo> registered = registered_hypotheses();
    std::string valid;
    for (const HypothesisInfo& r : registered) valid += (valid.empty() ? "" : ", ") + r.name;
    for (const toml::node& n : *names) {
      const auto name = n.value<std::string>();
      if (!name || !n.is_string())
        throw InputError(toml_location(source, n) + ": key 'hypotheses.run': every entry must be a string");
      const auto find = [&](const std::string& r) {
        return std::find_if(registered.begin(), registered.end(),
                            [&](const HypothesisInfo& i) { return i.name == r; });
      };
      for (const HypothesisRun& prev : c.hypotheses)
        if (prev.name == *name)
          throw InputError(toml_location(source, n) + ": key 'hypotheses.run': '" + *name +
                           "' is listed twice");
      const toml::table* opts = h.table(*name);
      TomlOptions o(opts, source, "hypotheses." + *name);
      // A variant: a name of its own and `hypothesis` naming the registered one it runs, so
      // that one hypothesis can run with several option sets.
      std::string base = *name;
      if (o.has("hypothesis")) {
        if (find(*name) != registered.end())
          throw InputError(o.where("hypothesis") + ": '" + *name +
                           "' is a registered hypothesis; give the variant a name of its own");
        if (!is_valid_study_name(*name))
          throw InputError(toml_location(source, n) + ": key 'hypotheses.run': a variant's name must be "
                           "letters, digits, '.', '_' or '-'");
        base = o.string("hypothesis", "");
        if (find(base) == registered.end())
          throw InputError(o.where("hypothesis") + ": unknown hypothesis '" + base + "' (registered: " +
                           valid + ")");
      } else if (find(*name) == registered.end()) {
        throw InputError(toml_location(source, n) + ": key 'hypotheses.run': unknown hypothesis '" +
                         *name + "' (registered: " + valid + "; or a variant, with [hypotheses." + *name +
                         "] hypothesis = \"<registered>\")");
      }
      HypothesisRun hr;
      hr.name = *name;
      hr.hypothesis_name = base;
      hr.description = find(base)->description;
      hr.hypothesis = make_hypothesis(base, o);
      hr.options_json = json_of(opts);
      c.hypotheses.push_back(std::move(hr));
    }
    if (const toml::table* ht = top.table("hypotheses")) {
      for (const auto& [k, n] : *ht) {
        const std::string key(k.str());
        if (key == "run" || !n.is_table()) continue;
        const bool listed = std::any_of(c.hypotheses.begin(), c.hypotheses.end(),
                                        [&](const HypothesisRun& r) { return r.name == key; });
        if (!listed)
          throw InputError(toml_location(source, n) + ": key 'hypotheses." + key +
                           "': options for a hypothesis that is not in hypotheses.run");
      }
    }
    h.finish();
  }

  // [output] trajectories: true (every hypothesis that predicts a movement) or a list of names.
  if (trajectories) {
    const std::string where = toml_location(source, *trajectories) + ": key 'output.trajectories'";
    if (const auto all = trajectories->value<bool>(); all && trajectories->is_boolean()) {
      if (*all) {
        for (const HypothesisRun& h : c.hypotheses)
          if (h.hypothesis->movement_path()) c.trajectories.push_back(h.name);
        if (c.trajectories.empty())
          throw InputError(where + ": no hypothesis in hypotheses.run predicts a movement");
      }
    } else if (const toml::array* names = trajectories->as_array()) {
      for (const toml::node& n : *names) {
        const auto name = n.value<std::string>();
        const auto run = std::find_if(c.hypotheses.begin(), c.hypotheses.end(),
                                      [&](const HypothesisRun& h) { return n.is_string() && h.name == *name; });
        if (run == c.hypotheses.end())
          throw InputError(toml_location(source, n) + ": key 'output.trajectories': every entry must be "
                           "a name in hypotheses.run");
        if (!run->hypothesis->movement_path())
          throw InputError(toml_location(source, n) + ": key 'output.trajectories': '" + *name +
                           "' predicts a final posture only, not a movement");
        if (std::find(c.trajectories.begin(), c.trajectories.end(), *name) == c.trajectories.end())
          c.trajectories.push_back(*name);
      }
    } else {
      throw InputError(where + " must be true, false or a list of hypothesis names");
    }
  }

  // Sweep: points of overrides on top of [parameters], each checked as a parameter set.
  {
    const toml::table* sweep = top.table("sweep");
    TomlOptions s(sweep, source, "sweep");
    const std::string kind = s.string("kind", "grid", {"grid", "zip", "monte-carlo", "files"});
    if (kind == "monte-carlo" || kind == "files") {
      c.sweep = kind == "files" ? file_sweep(s, base_dir) : monte_carlo_sweep(s, base);
      c.sweep_kind = kind == "files" ? SweepKind::kFiles : SweepKind::kMonteCarlo;
      c.sweep_keys = {kind == "files" ? "parameters_file" : "sample"};
      s.finish();
    } else {
    c.sweep_kind = kind == "zip" ? SweepKind::kZip : SweepKind::kGrid;
    const std::vector<SweepAxis> axes = sweep ? read_sweep_axes(*sweep, source) : std::vector<SweepAxis>{};
    for (const SweepAxis& a : axes) c.sweep_keys.push_back(a.key);
    if (sweep && axes.empty())
      throw InputError(toml_location(source, *sweep) + ": key 'sweep' has no key to vary (valid: " +
                       sweepable_keys() + ")");
    for (const std::vector<std::size_t>& idx : sweep_indices(axes, c.sweep_kind, s.where("kind"))) {
      SweepPoint p;
      if (idx.empty()) {
        p.parameters = base;
        c.sweep.push_back(std::move(p));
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
      c.sweep.push_back(std::move(p));
    }
    }
  }

  // Sine fit.
  {
    TomlOptions f(top.table("fit"), source, "fit");
    const SineFitOptions d;
    c.fit.fit_offset = f.boolean("offset", d.fit_offset);
    c.fit.min_frequency = f.number("min_frequency_cycles_per_rev", d.min_frequency, 0.01, 10.0);
    c.fit.max_frequency = f.number("max_frequency_cycles_per_rev", d.max_frequency, 0.02, 20.0);
    c.fit.scan_points = static_cast<int>(f.integer("scan_points", d.scan_points, 3, 100000));
    f.finish();
    if (const std::string problem = c.fit.validate(); !problem.empty())
      throw InputError(f.where("max_frequency_cycles_per_rev") + ": " + problem);
  }

  // Comparison with the experiment: files and verdict tolerances.
  {
    TomlOptions m(top.table("comparison"), source, "comparison");
    const ComparisonOptions d;
    // Files the config does not name are the reference data of the share folder.
    const auto reference = [](const std::string& name) { return share_dir() + "/data/" + name; };
    c.fits_path = m.has("fits") ? resolve_config_path(m.string("fits", ""), base_dir)
                                : reference("table-3-1-experimental-fits.csv");
    if (m.has("thesis")) {
      const std::string t = m.string("thesis", "");
      c.thesis_path = t.empty() ? "" : resolve_config_path(t, base_dir);
    } else {
      c.thesis_path = reference("thesis-chapter3.toml");
    }
    c.comparison.frequency_sd_factor = m.number("frequency_sd_factor", d.frequency_sd_factor, 1e-3, 10.0);
    c.comparison.amplitude_ratio = m.number("amplitude_ratio", d.amplitude_ratio, 1.0, 100.0);
    c.comparison.phase_sd_factor = m.number("phase_sd_factor", d.phase_sd_factor, 1e-3, 10.0);
    c.comparison.phase_min_r_squared = m.number("phase_min_r_squared", d.phase_min_r_squared, 0.0, 1.0);
    m.finish();
    try {
      c.experiment = load_experimental_fits(c.fits_path);
      if (!c.thesis_path.empty())
        c.thesis = std::make_shared<const ThesisReference>(load_thesis_reference(c.thesis_path));
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (from " + m.where(m.has("fits") ? "fits" : "thesis") + ")");
    }
  }

  // Local sensitivity and parameter estimation (src/study/analysis_config.cpp).
  detail::read_study_analyses(top, root, c);

  // The summary's extent, once the number of sweep points is known.
  c.summary = summary == "compact" ? SummaryMode::kCompact
              : summary == "full"  ? SummaryMode::kFull
                                   : default_summary_mode(c.sweep.size());

  top.finish();
  return c;
}

StudyConfig load_study_config(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open study config");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_study_config(text.str(), path, fs::path(path).parent_path().string());
}

std::string StudyConfig::resolved_toml() const {
  // Rebuild the config from the checked values, keeping the given tables where they are not ours.
  toml::table root = toml::parse(text, source);
  toml::table out;
  out.insert("study", name);
  if (!description.empty()) out.insert("description", description);
  toml::table output{{"folder", fs::absolute(output_dir).lexically_normal().string()},
                     {"summary", std::string(to_string(summary))}};
  if (!trajectories.empty()) {
    toml::array names;
    for (const std::string& n : trajectories) names.push_back(n);
    output.insert("trajectories", names);
  }
  out.insert("output", output);
  if (const toml::table* p = root["parameters"].as_table()) out.insert("parameters", *p);
  else out.insert("parameters", toml::table{{"preset", "mean"}});
  out.insert("targets", toml::table{{"count", targets.count}, {"radius_deg", targets.radius_deg}});
  toml::table hyps;
  toml::array run;
  for (const HypothesisRun& h : hypotheses) {
    run.push_back(h.name);
    if (const toml::table* o = root["hypotheses"][h.name].as_table()) hyps.insert(h.name, *o);
    else hyps.insert(h.name, toml::table{});
  }
  hyps.insert("run", run);
  out.insert("hypotheses", hyps);
  if (const toml::table* s = root["sweep"].as_table()) {
    toml::table sweep = *s;
    sweep.insert_or_assign("kind", std::string(to_string(sweep_kind)));
    out.insert("sweep", sweep);
  }
  out.insert("fit", toml::table{{"offset", fit.fit_offset},
                                {"min_frequency_cycles_per_rev", fit.min_frequency},
                                {"max_frequency_cycles_per_rev", fit.max_frequency},
                                {"scan_points", fit.scan_points}});
  out.insert("comparison",
             toml::table{{"fits", fs::absolute(fits_path).lexically_normal().string()},
                         {"thesis", thesis_path.empty() ? std::string()
                                                        : fs::absolute(thesis_path).lexically_normal().string()},
                         {"frequency_sd_factor", comparison.frequency_sd_factor},
                         {"amplitude_ratio", comparison.amplitude_ratio},
                         {"phase_sd_factor", comparison.phase_sd_factor},
                         {"phase_min_r_squared", comparison.phase_min_r_squared}});
  detail::write_study_analyses_toml(*this, out);
  std::ostringstream os;
  os << "# Resolved config of study '" << name << "': every default of the study's keys written out,\n"
     << "# paths made absolute. Hypothesis option tables are as given (their defaults are in code).\n"
     << out << '\n';
  return os.str();
}

}  // namespace wristlab
