/// \file recordings/pointing_config.cpp
/// The pointing study's config: read strictly, written back resolved.

#include "wristlab/recordings/pointing_config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/subject_sampling.hpp"
#include "wristlab/study/config.hpp"

namespace wristlab {
namespace fs = std::filesystem;

std::string SpreadOptions::validate() const {
  const std::vector<std::string> presets = preset_names();
  if (std::find(presets.begin(), presets.end(), base) == presets.end()) {
    std::string names;
    for (const std::string& n : presets) names += (names.empty() ? "" : ", ") + n;
    return "base = \"" + base + "\" is not a preset (" + names + ")";
  }
  for (const std::string& k : keys)
    if (!find_parameter_field(k)) return "keys: '" + k + "' is not a parameter (see parameter_fields())";
  return "";
}

PointingStudyConfig parse_pointing_study(const std::string& text, const std::string& source,
                                         const std::string& base_dir) {
  return parse_pointing_study(parse_toml(text, source), text, source, base_dir);
}

PointingStudyConfig parse_pointing_study(const toml::table& root, const std::string& text,
                                         const std::string& source, const std::string& base_dir) {
  PointingStudyConfig c;
  c.source = source;
  c.text = text;
  TomlOptions top(&root, source, "");
  const StudyStart start = read_study_start(top, base_dir);
  c.header = start.header;
  c.output_dir = start.output_dir;
  c.html = start.html;

  c.analysis = read_options<PointingOptions>(top.table("analysis"), source, "analysis");
  c.analysis.signal = read_options<SignalOptions>(top.table("signal"), source, "signal");
  c.analysis.fit = read_options<SineFitOptions>(top.table("fit"), source, "fit");
  c.recording = read_options<RecordingOptions>(top.table("recordings"), source, "recordings");
  if (const std::string e = c.analysis.validate(); !e.empty()) throw InputError(source + ": " + e);

  c.synthetic = top.has("synthetic");
  if (c.synthetic) {
    TomlOptions s(top.table("synthetic"), source, "synthetic");
    PointingSyntheticOptions o;
    OptionReader reader(s, base_dir);
    o.fields(reader);
    TomlOptions hopts(s.table("hypothesis_options"), source, "synthetic.hypothesis_options");
    s.finish();
    check_options(o.experiment, s);
    c.synth = o.experiment;
    c.hypothesis_name = o.hypothesis;
    c.format = o.format;
    c.write_recordings = o.write_recordings;
    BuiltHypothesis built = build_hypothesis(c.hypothesis_name, hopts);
    c.hypothesis = std::move(built.hypothesis);
    c.hypothesis_options = std::move(built.options);
  }

  // Subjects: explicit ones, then a seeded spread.
  if (const toml::node* sn = top.node("subjects")) {
    const toml::array* arr = sn->as_array();
    if (!arr || arr->empty())
      throw InputError(toml_location(source, *sn) + ": key 'subjects' must be an array of tables");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string key = "subjects[" + std::to_string(i) + "]";
      const toml::table* t = (*arr)[i].as_table();
      if (!t) throw InputError(toml_location(source, (*arr)[i]) + ": '" + key + "' must be a table");
      TomlOptions so(t, source, key);
      PointingSubjectSpec s;
      s.name = so.unique_name("name", [&c](const std::string& n) {
        return std::any_of(c.subjects.begin(), c.subjects.end(),
                           [&n](const PointingSubjectSpec& o) { return o.name == n; });
      });
      ConfiguredParameters cp = parameters_from_node(so.node("parameters"), source, so.full_key("parameters"), base_dir);
      s.parameters = cp.parameters;
      s.parameters_source = cp.description;
      const toml::node* sess = so.node("sessions");
      if (c.synthetic && sess)
        throw InputError(so.where("sessions") + ": not allowed with [synthetic] (sessions are synthesized)");
      if (!c.synthetic) {
        if (!sess || !sess->as_array() || sess->as_array()->empty())
          throw InputError(so.where("sessions") + " must be a non-empty array of tables without [synthetic]");
        const toml::array& sa = *sess->as_array();
        for (std::size_t k = 0; k < sa.size(); ++k) {
          const std::string skey = key + ".sessions[" + std::to_string(k) + "]";
          const toml::table* st = sa[k].as_table();
          if (!st) throw InputError(toml_location(source, sa[k]) + ": '" + skey + "' must be a table");
          TomlOptions ss(st, source, skey);
          PointingSessionSpec p;
          for (const char* req : {"recording", "targets"})
            if (!ss.has(req)) throw InputError(ss.where(req) + " is required");
          p.recording = resolve_config_path(ss.string("recording", ""), base_dir);
          p.targets = resolve_config_path(ss.string("targets", ""), base_dir);
          const std::string trials = ss.string("trials", "");
          p.trials = trials.empty() ? "" : resolve_config_path(trials, base_dir);
          p.speed = ss.string("speed", "", {"", "comfortable", "fast"});
          p.label = ss.string("label", fs::path(p.recording).stem().string());
          ss.finish();
          s.sessions.push_back(p);
        }
      }
      so.finish();
      c.subjects.push_back(std::move(s));
    }
  }
  if (top.has("spread")) {
    if (!c.synthetic) throw InputError(top.where("spread") + ": a spread of subjects needs [synthetic]");
    const SpreadOptions sp = read_options<SpreadOptions>(top.table("spread"), source, "spread");
    c.spread = sp;
    MonteCarloDesign d;
    d.samples = static_cast<std::size_t>(sp.count);
    d.seed = sp.seed;
    d.between_presets = sp.between_presets;
    if (sp.scale_sd > 0.0)
      for (const std::string& k : sp.keys)
        d.draws.push_back({k + "_scale", ParameterDraw::Kind::kLognormal, 1.0, sp.scale_sd});
    if (const std::string e = validate(d); !e.empty()) throw InputError(top.where("spread") + ": " + e);
    const std::vector<Parameters> drawn = sample_subjects(preset_parameters(sp.base), d);
    for (std::size_t k = 0; k < drawn.size(); ++k) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "S%02u", static_cast<unsigned>((k + 1) % 100000));
      const std::string name = buf;
      for (const PointingSubjectSpec& other : c.subjects)
        if (other.name == name) throw InputError(top.where("spread") + ": subject name '" + name + "' already used");
      std::ostringstream src;
      src << "spread sample " << k << " (seed " << d.seed << ", base " << sp.base
          << (d.between_presets ? ", between presets" : "") << ", scale_sd " << sp.scale_sd << ")";
      c.subjects.push_back({name, drawn[k], src.str(), {}});
    }
  }
  if (c.subjects.empty())
    throw InputError(source + ": needs [[subjects]] or (with [synthetic]) a [spread]");
  top.finish();
  return c;
}

PointingStudyConfig load_pointing_study(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_pointing_study(ss.str(), path, fs::path(path).parent_path().string());
}

std::string PointingStudyConfig::resolved_toml() const {
  toml::table out = study_start_table(header, output_dir, html);
  out.insert("analysis", options_table(analysis));
  out.insert("signal", options_table(analysis.signal));
  out.insert("fit", options_table(analysis.fit));
  out.insert("recordings", options_table(recording));
  if (synthetic) {
    toml::table s = options_table(PointingSyntheticOptions{synth, hypothesis_name, format, write_recordings});
    s.insert("hypothesis_options", hypothesis_options);
    out.insert("synthetic", std::move(s));
  }
  if (spread) out.insert("spread", options_table(*spread));
  // The subjects the config lists (those of [spread] follow from it), parameters written out.
  toml::array listed;
  for (const PointingSubjectSpec& s : subjects) {
    if (s.parameters_source.rfind("spread sample ", 0) == 0) continue;
    toml::table t{{"name", s.name}, {"parameters", parameters_table(s.parameters)}};
    if (!synthetic) {
      toml::array sessions;
      for (const PointingSessionSpec& p : s.sessions) {
        toml::table st{{"recording", fs::absolute(p.recording).lexically_normal().string()},
                       {"targets", fs::absolute(p.targets).lexically_normal().string()},
                       {"speed", p.speed},
                       {"label", p.label}};
        if (!p.trials.empty()) st.insert("trials", fs::absolute(p.trials).lexically_normal().string());
        sessions.push_back(std::move(st));
      }
      t.insert("sessions", std::move(sessions));
    }
    listed.push_back(std::move(t));
  }
  if (!listed.empty()) out.insert("subjects", std::move(listed));
  std::ostringstream os;
  os << "# Resolved config of pointing study '" << header.name << "': every value used, defaults included,\n"
     << "# paths absolute. `wristlab analyze-pointing` on this file reproduces the analysis.\n"
     << out << '\n';
  return os.str();
}

}  // namespace wristlab
