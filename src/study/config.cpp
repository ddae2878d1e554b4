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
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;

std::string json_of(const toml::table* t) { return t ? json_text(*t) : "{}"; }

// "<data>/name" is the project's data folder; any other relative path is the config's.
std::string resolve_data_path(const std::string& path, const std::string& base_dir) {
  constexpr std::string_view kData = "<data>/";
  if (path.rfind(kData, 0) == 0) return share_dir() + "/data/" + path.substr(kData.size());
  return resolve_config_path(path, base_dir);
}

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

}  // namespace

const char* to_string(SummaryMode m) { return spelling(m).data(); }

SummaryMode default_summary_mode(std::size_t sweep_points) {
  return sweep_points > kCompactSummaryAbovePoints ? SummaryMode::kCompact : SummaryMode::kFull;
}

StudyConfig parse_study_config(const std::string& text, const std::string& source,
                               const std::string& base_dir) {
  return parse_study_config(parse_toml(text, source), text, source, base_dir);
}

StudyConfig parse_study_config(const toml::table& root, const std::string& text, const std::string& source,
                               const std::string& base_dir) {
  StudyConfig c;
  c.source = source;
  c.text = text;
  TomlOptions top(&root, source, "");

  // Name, description, threads; the output folder and what goes there.
  const StudyHeader header = read_study_header(top);
  c.name = header.name;
  c.description = header.description;
  c.threads = header.threads;
  TomlOptions out(top.table("output"), source, "output");
  StudyOutputOptions output;
  OptionReader(out, base_dir)("", output, "");
  out.finish();
  c.output_dir = output_folder(output, c.name);

  // Parameters: the base set; sweep points are checked below.
  const toml::table empty;
  const toml::table* params = top.table("parameters");
  c.parameters_json = json_of(params);
  if (params) c.parameters_given = *params;
  const Parameters base = parameters_from_toml(params ? *params : empty, source, "parameters");

  c.targets = read_options<TargetOptions>(top.table("targets"), source, "targets");

  // Hypotheses: the list to run, then each one's options table, read by the hypothesis.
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
      TomlOptions o(h.table(*name), source, "hypotheses." + *name);
      // A variant: a name of its own and `hypothesis` naming the registered one it runs, so
      // that one hypothesis can run with several option sets.
      std::string base_name = *name;
      if (o.has("hypothesis")) {
        if (find(*name) != registered.end())
          throw InputError(o.where("hypothesis") + ": '" + *name +
                           "' is a registered hypothesis; give the variant a name of its own");
        if (!is_valid_study_name(*name))
          throw InputError(toml_location(source, n) + ": key 'hypotheses.run': a variant's name must be "
                           "letters, digits, '.', '_' or '-'");
        base_name = o.string("hypothesis", "");
        if (find(base_name) == registered.end())
          throw InputError(o.where("hypothesis") + ": unknown hypothesis '" + base_name + "' (registered: " +
                           valid + ")");
      } else if (find(*name) == registered.end()) {
        throw InputError(toml_location(source, n) + ": key 'hypotheses.run': unknown hypothesis '" +
                         *name + "' (registered: " + valid + "; or a variant, with [hypotheses." + *name +
                         "] hypothesis = \"<registered>\")");
      }
      HypothesisRun hr;
      hr.name = *name;
      hr.hypothesis_name = base_name;
      hr.description = find(base_name)->description;
      BuiltHypothesis built = build_hypothesis(base_name, o);
      hr.hypothesis = std::move(built.hypothesis);
      hr.options = std::move(built.options);
      hr.traits = built.traits;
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

  // [output] trajectories: names in hypotheses.run that predict a movement, or ["all"].
  for (const std::string& name : output.trajectories) {
    const std::string where = out.where("trajectories");
    if (name == "all") {
      if (output.trajectories.size() > 1) throw InputError(where + ": \"all\" stands alone");
      for (const HypothesisRun& h : c.hypotheses)
        if (h.traits.movement) c.trajectories.push_back(h.name);
      if (c.trajectories.empty()) throw InputError(where + ": no hypothesis in hypotheses.run predicts a movement");
      break;
    }
    const auto run = std::find_if(c.hypotheses.begin(), c.hypotheses.end(),
                                  [&](const HypothesisRun& h) { return h.name == name; });
    if (run == c.hypotheses.end())
      throw InputError(where + ": '" + name + "' is not in hypotheses.run (or write [\"all\"])");
    if (!run->traits.movement)
      throw InputError(where + ": '" + name + "' predicts a final posture only, not a movement");
    c.trajectories.push_back(name);
  }

  // Sweep: points of overrides on top of [parameters], each checked as a parameter set.
  {
    TomlOptions s(top.table("sweep"), source, "sweep");
    Sweep sweep = read_sweep(s, params, base, base_dir);
    c.sweep_kind = sweep.kind;
    c.sweep_keys = std::move(sweep.keys);
    c.sweep = std::move(sweep.points);
    c.sweep_resolved = std::move(sweep.resolved);
  }

  c.fit = read_options<SineFitOptions>(top.table("fit"), source, "fit");
  c.checks = read_options<PredictionCheckOptions>(top.table("checks"), source, "checks");

  // Comparison with the experiment: files and verdict tolerances.
  {
    TomlOptions m(top.table("comparison"), source, "comparison");
    ComparisonConfig cc;
    read_options(m, cc);
    if (cc.thesis.empty())
      throw InputError(m.where("thesis") + ": write \"none\" for no thesis reference");
    c.fits_path = resolve_data_path(cc.fits, base_dir);
    c.thesis_path = cc.thesis == "none" ? "" : resolve_data_path(cc.thesis, base_dir);
    c.comparison = cc.verdicts;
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

  // Repeated noisy movements per target (study/trials.hpp).
  if (const toml::table* t = top.table("trials")) {
    TrialOptions to = read_options<TrialOptions>(t, source, "trials");
    if (to.count > 0) c.trials = to;
  }

  // The summary's extent, once the number of sweep points is known.
  c.summary = output.summary == SummaryMode::kAuto ? default_summary_mode(c.sweep.size()) : output.summary;
  c.mat = output.mat;
  c.html = output.html;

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
  toml::table out;
  StudyHeader header{name, description, threads};
  out = options_table(header);
  StudyOutputOptions output;
  output.folder = output_dir;
  output.summary = summary;
  output.trajectories = trajectories;
  output.mat = mat;
  output.html = html;
  out.insert("output", options_table(output));
  // The parameters as given: a preset and overrides (io/parameter_file.hpp writes no defaults
  // of its own: the preset is the default).
  toml::table params = parameters_given;
  if (!params.contains("preset")) params.insert("preset", "mean");
  out.insert("parameters", params);
  out.insert("targets", options_table(targets));
  toml::table hyps;
  toml::array run;
  for (const HypothesisRun& h : hypotheses) {
    run.push_back(h.name);
    toml::table o = h.options;
    if (h.name != h.hypothesis_name) o.insert("hypothesis", h.hypothesis_name);
    hyps.insert(h.name, std::move(o));
  }
  hyps.insert("run", run);
  out.insert("hypotheses", hyps);
  if (!sweep_resolved.empty()) out.insert("sweep", sweep_resolved);
  out.insert("fit", options_table(fit));
  out.insert("checks", options_table(checks));
  ComparisonConfig cc;
  cc.fits = absolute(fits_path);
  cc.thesis = thesis_path.empty() ? "none" : absolute(thesis_path);
  cc.verdicts = comparison;
  out.insert("comparison", options_table(cc));
  detail::write_study_analyses_toml(*this, out);
  if (trials) out.insert("trials", options_table(*trials));
  std::ostringstream os;
  os << "# Resolved config of study '" << name << "': every value used, defaults included, paths\n"
     << "# absolute. `wristlab run` on this file reproduces the study.\n"
     << out << '\n';
  return os.str();
}

}  // namespace wristlab
