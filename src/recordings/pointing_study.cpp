/// \file recordings/pointing_study.cpp
/// The pointing-experiment study: config, synthesis or reading, analysis, outputs.

#include "wristlab/recordings/pointing_study.hpp"

#include "wristlab/common/units.hpp"
#include "wristlab/study/config.hpp"


#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <numbers>
#include <sstream>

#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/common/parallel_for.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/share_dir.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/subject_sampling.hpp"
#include "wristlab/recordings/synthetic_protocol.hpp"
#include "wristlab/study/experiment.hpp"
#include "wristlab/study/study_header.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

constexpr double kPi = std::numbers::pi;


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

nlohmann::json fit_json(const SineFit& f) {
  return {{"status", to_string(f.status)}, {"amplitude_deg", f.amplitude},
          {"frequency_cycles_per_rev", f.frequency}, {"phase_deg", f.phase / kDeg},
          {"rms_residual_deg", f.rms_residual}, {"r_squared", f.r_squared}};
}

nlohmann::json dependence_json(const AmplitudeDependence& d) {
  nlohmann::json j = {{"factor", d.factor}, {"levels", d.levels},
                      {"mean_amplitude_deg", d.mean_amplitude_deg}, {"test", d.test},
                      {"ok", d.anova.ok}, {"significant", d.significant}};
  if (d.anova.ok)
    j["anova"] = {{"F", d.anova.fixed.F}, {"df", d.anova.fixed.df}, {"df_error", d.anova.interaction.df},
                  {"p", d.anova.fixed.p}};
  else
    j["message"] = d.anova.message;
  return j;
}

// What the thesis reports of the pointing experiment, from the project's data/ (Table 3-1's
// listed mean and SD rows; the mean curve's fit and the two dependences of Section 3.3.1).
struct PointingReference {
  SubjectFit mean, sd, mean_curve;
  bool depends_on_radius = false, depends_on_speed = false;
};

PointingReference pointing_reference() {
  const std::string data = share_dir() + "/data/";
  const ExperimentalFits fits = load_experimental_fits(data + "table-3-1-experimental-fits.csv");
  const ThesisReference thesis = load_thesis_reference(data + "thesis-chapter3.toml");
  const ThesisReference findings = load_thesis_reference(data + "thesis-pointing.toml");
  if (!fits.listed_mean || !fits.listed_sd)
    throw InputError(fits.source + ": the pointing report needs the mean and sd rows of Table 3-1");
  const auto number = [](const ThesisReference& from, const std::string& key) {
    const auto it = from.numbers.find(key);
    if (it == from.numbers.end()) throw InputError(from.source + ": missing number '" + key + "'");
    return it->second;
  };
  PointingReference r;
  r.mean = *fits.listed_mean;
  r.sd = *fits.listed_sd;
  r.mean_curve = {"mean curve", number(thesis, "experiment_mean_curve_amplitude_deg"),
                  number(thesis, "experiment_mean_curve_frequency_cycles_per_rev"),
                  number(thesis, "experiment_mean_curve_phase_deg"), 0.0};
  r.depends_on_radius = number(findings, "amplitude_depends_on_radius") != 0.0;
  r.depends_on_speed = number(findings, "amplitude_depends_on_speed") != 0.0;
  return r;
}

// Whether subject j's synthetic recordings are written ([synthetic] write_recordings).
bool writes_recordings(const PointingStudyConfig& c, std::size_t j) {
  return c.write_recordings == WriteRecordings::kAll || (c.write_recordings == WriteRecordings::kFirst && j == 0);
}

// The Table 3-1 statistics of a set of fits.
nlohmann::json fits_statistics(const std::vector<SubjectPointingFit>& fits) {
  std::vector<double> a, b, c;
  for (const SubjectPointingFit& f : fits)
    if (f.fit.ok()) a.push_back(f.fit.amplitude), b.push_back(f.fit.frequency), c.push_back(f.row().phase_deg);
  const Descriptive da = describe(a), db = describe(b), dc = describe(c);
  return {{"amplitude_deg", {{"mean", da.mean}, {"sd", da.sd}}},
          {"frequency_cycles_per_rev", {{"mean", db.mean}, {"sd", db.sd}}},
          {"phase_deg", {{"mean", dc.mean}, {"sd", dc.sd}}}};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Config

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
  c.name = start.header.name;
  c.description = start.header.description;
  c.threads = start.header.threads;
  c.output_dir = start.output_dir;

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
  toml::table out = study_start_table(StudyHeader{name, description, threads}, output_dir);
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
  os << "# Resolved config of pointing study '" << name << "': every value used, defaults included,\n"
     << "# paths absolute. `wristlab analyze-pointing` on this file reproduces the analysis.\n"
     << out << '\n';
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Analysis

PointingAnalysis analyze_pointing(const std::vector<std::string>& subjects,
                                  const std::vector<std::vector<PointingSession>>& sessions,
                                  const PointingOptions& options, int threads) {
  if (subjects.size() != sessions.size())
    throw InputError("analyze_pointing: one list of sessions per subject is needed");
  if (const std::string e = options.validate(); !e.empty()) throw InputError("pointing options: " + e);
  const std::size_t n = subjects.size();
  std::vector<std::vector<PointingMovement>> per(n);
  std::vector<std::vector<SessionCounts>> counts(n);
  std::vector<SubjectPointingFit> fits(n), fits_u(n);
  std::vector<std::string> errors(n);
  parallel_for(n, threads, [&](std::size_t j) {
    try {
      ExtractionBuffers buffers;  // reused by the subject's sessions
      for (const PointingSession& s : sessions[j]) {
        SessionExtraction e = extract_outbound_movements(s, subjects[j], options, buffers);
        counts[j].push_back({subjects[j], s.label, e.detected, e.outbound.size(), e.not_outbound,
                             e.trials_without_movement});
        for (PointingMovement& m : e.outbound) per[j].push_back(std::move(m));
      }
      std::vector<PointingMovement*> ptrs;
      for (PointingMovement& m : per[j]) ptrs.push_back(&m);
      fits_u[j] = fit_subject_movements(subjects[j], ptrs, options, false);
      fits[j] = fit_subject_movements(subjects[j], ptrs, options, true);
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  });
  for (std::size_t j = 0; j < n; ++j)
    if (!errors[j].empty()) throw InputError("subject " + subjects[j] + ": " + errors[j]);
  PointingAnalysis a;
  a.subjects = subjects;
  for (std::size_t j = 0; j < n; ++j) {
    for (PointingMovement& m : per[j]) a.movements.push_back(std::move(m));
    for (const SessionCounts& c : counts[j]) a.sessions.push_back(c);
  }
  a.fits = std::move(fits);
  a.fits_uncorrected = std::move(fits_u);
  a.mean = mean_curve(a.movements, a.fits, options, true);
  a.mean_uncorrected = mean_curve(a.movements, a.fits_uncorrected, options, false);
  a.conditions = condition_fits(a.movements, a.fits, options);
  a.radius = amplitude_dependence(a.conditions, a.subjects, "radius", options);
  a.speed = amplitude_dependence(a.conditions, a.subjects, "speed", options);
  return a;
}

void sine_fit_standard_errors(double sigma, std::size_t n, double amplitude, double& se_a,
                              double& se_b, double& se_c) {
  const double rn = std::sqrt(static_cast<double>(std::max<std::size_t>(n, 1)));
  const double a = std::max(amplitude, 1e-12);
  se_a = sigma * std::sqrt(2.0) / rn;
  se_b = sigma * std::sqrt(6.0) / (kPi * a * rn);
  se_c = sigma * std::sqrt(8.0) / (a * rn);
}

// ---------------------------------------------------------------------------------------------
// Synthesis

SyntheticExperiment synthesize_experiment(const PointingStudyConfig& c) {
  if (!c.synthetic || !c.hypothesis) throw InputError(c.source + ": not a synthetic study");
  const std::size_t n = c.subjects.size();
  SyntheticExperiment x;
  x.curves.resize(n);
  x.sessions.resize(n);
  std::vector<std::string> errors(n);
  parallel_for(n, c.threads, [&](std::size_t j) {
    try {
      x.curves[j] = predict_curves(*c.hypothesis, c.subjects[j].parameters, c.synth);
      x.sessions[j] = synthesize_pointing_subject(x.curves[j], c.synth,
                                                  synthetic_subject_seed(c.synth.seed, j));
      const bool keep_true = c.format == RecordingFormat::kOrientations && writes_recordings(c, j);
      if (!keep_true)
        for (SyntheticPointingSession& s : x.sessions[j])
          for (auto& v : s.q_true) std::vector<double>().swap(v);
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  });
  for (std::size_t j = 0; j < n; ++j)
    if (!errors[j].empty()) throw NumericalError("subject " + c.subjects[j].name + ": " + errors[j]);
  return x;
}

std::string write_synthetic_pointing_session(const SyntheticPointingSession& s, const std::string& dir,
                                             const std::string& stem, RecordingFormat format,
                                             double noise_deg, std::uint64_t seed) {
  const std::string rec = (fs::path(dir) / (stem + ".csv")).string();
  if (format == RecordingFormat::kOrientations) {
    if (s.q_true[0].size() != s.session.recording.size())
      throw InputError(rec + ": the noise-free angles were not kept for an orientation recording");
    SyntheticSession ss;
    ss.speed = s.session.speed;
    ss.recording = s.session.recording;
    ss.q_true = s.q_true;
    ProtocolOptions po;
    po.noise_deg = noise_deg;
    const OrientationRecording o = orientations_for_session(ss, po, seed);
    write_file_atomically(rec, [&](std::ostream& out) { write_orientation_recording(out, o); });
  } else {
    write_file_atomically(rec, [&](std::ostream& out) {
      write_joint_recording(out, s.session.recording, AngleUnit::kRadians);
    });
  }
  write_file_atomically((fs::path(dir) / (stem + "-targets.csv")).string(),
                        [&](std::ostream& out) { write_pointing_targets(out, s.session.targets); });
  write_file_atomically((fs::path(dir) / (stem + "-trials.csv")).string(), [&](std::ostream& out) {
    write_pointing_trials(out, s.session.trials, s.session.targets);
  });
  return rec;
}

// ---------------------------------------------------------------------------------------------
// The study

PointingStudyResult run_pointing_study(const PointingStudyConfig& c) {
  PointingStudyResult r;
  std::vector<std::string> names;
  for (const PointingSubjectSpec& s : c.subjects) names.push_back(s.name);
  std::vector<std::vector<PointingSession>> sessions(c.subjects.size());
  SyntheticExperiment x;
  if (c.synthetic) {
    const auto t0 = std::chrono::steady_clock::now();
    x = synthesize_experiment(c);
    r.synthesis_seconds = seconds_since(t0);
    for (std::size_t j = 0; j < c.subjects.size(); ++j) {
      if (writes_recordings(c, j))
        for (std::size_t k = 0; k < x.sessions[j].size(); ++k)
          write_synthetic_pointing_session(x.sessions[j][k], (fs::path(c.output_dir) / "recordings").string(),
                                           names[j] + "-" + x.sessions[j][k].session.label, c.format,
                                           c.synth.noise_deg, synthetic_subject_seed(c.synth.seed + 1, j * 8 + k));
      for (SyntheticPointingSession& s : x.sessions[j]) sessions[j].push_back(s.session);
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!c.synthetic) {
    for (std::size_t j = 0; j < c.subjects.size(); ++j)
      for (const PointingSessionSpec& p : c.subjects[j].sessions) {
        PointingSession s;
        s.label = p.label;
        s.speed = p.speed;
        s.recording = read_recording(p.recording, c.recording);
        s.targets = read_pointing_targets(p.targets);
        if (!p.trials.empty()) s.trials = read_pointing_trials(p.trials, s.targets);
        sessions[j].push_back(std::move(s));
      }
  }
  r.analysis = analyze_pointing(names, sessions, c.analysis, c.threads);
  r.analysis_seconds = seconds_since(t1);
  sessions.clear();

  // Closed loop: the same pipeline on the noise-free generating values.
  if (c.synthetic) {
    for (std::size_t j = 0; j < c.subjects.size(); ++j) {
      ClosedLoopCheck k;
      k.subject = names[j];
      std::vector<double> theta, y;
      for (const SyntheticPointingSession& s : x.sessions[j])
        for (const SyntheticPointingTruth& t : s.truth)
          theta.push_back(t.intrinsic_angle), y.push_back(t.predicted_delta_ps / kDeg);
      const std::vector<bool> keep = within_sd(y, c.analysis.outlier_sd);
      std::vector<double> tk, yk;
      for (std::size_t i = 0; i < y.size(); ++i)
        if (keep[i]) tk.push_back(theta[i]), yk.push_back(y[i]);
      double mean = 0.0;
      for (double v : yk) mean += v / static_cast<double>(yk.size());
      if (c.analysis.remove_bias)
        for (double& v : yk) v -= mean;
      k.reference = fit_sine(tk, yk, c.analysis.fit);
      k.recovered = r.analysis.fits[j].fit;
      k.n = r.analysis.fits[j].kept;
      k.sigma_deg = k.recovered.rms_residual;
      sine_fit_standard_errors(k.sigma_deg, k.n, k.reference.amplitude, k.se_amplitude_deg,
                               k.se_frequency, k.se_phase_deg);
      k.se_phase_deg /= kDeg;
      const double m = c.analysis.closed_loop_sigmas;
      k.amplitude_ok = std::abs(k.recovered.amplitude - k.reference.amplitude) <= m * k.se_amplitude_deg;
      k.frequency_ok = std::abs(k.recovered.frequency - k.reference.frequency) <= m * k.se_frequency;
      k.phase_ok = std::abs(std::remainder(k.recovered.phase - k.reference.phase, 2.0 * kPi)) / kDeg <=
                   m * k.se_phase_deg;
      for (const PredictedCurve& pc : x.curves[j]) k.curve_fits.push_back(pc.fit);
      r.closed_loop.push_back(k);
    }
  }

  // Summary.
  nlohmann::json& s = r.summary;
  const PointingAnalysis& a = r.analysis;
  s["study"] = c.name;
  s["description"] = c.description;
  s["config"] = fs::path(c.source).filename().string();
  s["version"] = WRISTLAB_VERSION;
  s["synthetic"] = c.synthetic;
  if (c.synthetic) {
    s["hypothesis"] = {{"name", c.hypothesis_name}, {"options", nlohmann::json::parse(json_text(c.hypothesis_options))}};
  }
  s["movement_count"] = a.movements.size();
  nlohmann::json subj = nlohmann::json::array();
  for (std::size_t j = 0; j < a.fits.size(); ++j) {
    const SubjectPointingFit& f = a.fits[j];
    subj.push_back({{"name", f.subject}, {"parameters_source", c.subjects[j].parameters_source},
                    {"movements", f.movements}, {"kept", f.kept}, {"outliers", f.outliers},
                    {"mean_deg", f.mean_deg}, {"sd_deg", f.sd_deg}, {"bias_deg", f.bias_deg},
                    {"residual_deg2", f.residual_deg2}, {"fit", fit_json(f.fit)},
                    {"fit_without_drift_correction", fit_json(a.fits_uncorrected[j].fit)}});
  }
  s["subjects"] = subj;
  s["mean_of_subject_fits"] = fits_statistics(a.fits);
  s["mean_of_subject_fits_without_drift_correction"] = fits_statistics(a.fits_uncorrected);
  s["mean_curve"] = {{"bins", c.analysis.mean_curve_bins}, {"fit", fit_json(a.mean.fit)},
                     {"fit_without_drift_correction", fit_json(a.mean_uncorrected.fit)}};
  s["radius_dependence"] = dependence_json(a.radius);
  s["speed_dependence"] = dependence_json(a.speed);
  nlohmann::json sess = nlohmann::json::array();
  for (const SessionCounts& k : a.sessions)
    sess.push_back({{"subject", k.subject}, {"session", k.session}, {"detected", k.detected},
                    {"outbound", k.outbound}, {"not_outbound", k.not_outbound},
                    {"trials_without_movement", k.trials_without_movement}});
  s["sessions"] = sess;
  if (c.synthetic) {
    nlohmann::json cl = nlohmann::json::array();
    for (const ClosedLoopCheck& k : r.closed_loop) {
      nlohmann::json curves = nlohmann::json::array();
      for (std::size_t i = 0; i < k.curve_fits.size(); ++i)
        curves.push_back({{"radius_deg", c.synth.radii_deg[i]}, {"fit", fit_json(k.curve_fits[i])}});
      cl.push_back({{"subject", k.subject}, {"reference", fit_json(k.reference)},
                    {"recovered", fit_json(k.recovered)}, {"sigma_deg", k.sigma_deg}, {"n", k.n},
                    {"se_amplitude_deg", k.se_amplitude_deg}, {"se_frequency", k.se_frequency},
                    {"se_phase_deg", k.se_phase_deg}, {"allowance_sigmas", c.analysis.closed_loop_sigmas},
                    {"amplitude_ok", k.amplitude_ok}, {"frequency_ok", k.frequency_ok},
                    {"phase_ok", k.phase_ok}, {"hypothesis_curves", curves}});
    }
    s["closed_loop"] = cl;
  }
  const PointingReference ref = pointing_reference();
  const auto fit_of = [](const SubjectFit& f) {
    return nlohmann::json{{"amplitude_deg", f.amplitude_deg}, {"frequency_cycles_per_rev", f.frequency_cycles_per_rev},
                          {"phase_deg", f.phase_deg}};
  };
  s["thesis"] = {{"mean_of_subject_fits", fit_of(ref.mean)}, {"mean_curve_fit", fit_of(ref.mean_curve)},
                 {"amplitude_depends_on_radius", ref.depends_on_radius},
                 {"amplitude_depends_on_speed", ref.depends_on_speed},
                 {"source", "Peaden 2013, Section 3.3.1, Table 3-1, Figure 3-5"}};
  s["timing"] = {{"synthesis_seconds", r.synthesis_seconds}, {"analysis_seconds", r.analysis_seconds}};
  return r;
}

void write_pointing_movements_csv(std::ostream& out, const std::vector<PointingMovement>& movements) {
  out << "subject,session,speed,radius_deg,target,assignment,peak_s,screen_angle_deg,target_angle_deg,"
         "start_ps_deg,delta_ps_deg,kept\n";
  for (const PointingMovement& m : movements)
    out << m.subject << ',' << m.session << ',' << m.speed << ',' << format_double(m.radius_deg) << ','
        << m.target_label << ',' << (m.labelled ? "label" : "nearest") << ',' << fixed(m.peak_s, 4) << ','
        << format_double(m.measure.screen_angle / kDeg) << ',' << format_double(m.measure.target_angle / kDeg)
        << ',' << format_double(m.q_start[0] / kDeg) << ',' << format_double(m.measure.delta_ps / kDeg) << ','
        << (m.outlier ? "outlier" : "kept") << '\n';
}

namespace {

std::string fit_cells(const SineFit& f) {
  if (!f.ok()) return "| " + std::string(to_string(f.status)) + " | | |";
  return "| " + fixed(f.amplitude, 2) + " | " + fixed(f.frequency, 3) + " | " + fixed(f.phase / kDeg, 0) + " |";
}

std::string pointing_report(const PointingStudyConfig& c, const PointingStudyResult& r) {
  const PointingAnalysis& a = r.analysis;
  const PointingReference ref = pointing_reference();
  std::ostringstream o;
  o << "# Pointing experiment: " << c.name << "\n\n";
  if (!c.description.empty()) o << c.description << "\n\n";
  o << "Section 3.2.1 analysis (Figure 3-2 drift correction, " << c.analysis.outlier_sd
    << " SD outliers, bias removed: " << (c.analysis.remove_bias ? "yes" : "no") << ") of "
    << a.movements.size() << " outbound movements of " << a.subjects.size() << " subjects"
    << (c.synthetic ? " from the synthetic experiment (hypothesis '" + c.hypothesis_name + "')" : "")
    << ". Method and reading of Figure 3-2: docs/pointing.md.\n\n";
  o << "## Subject fits (Table 3-1 terms), Delta-PS = A sin(B theta + C)\n\n"
    << "| subject | kept | outliers | bias (deg) | A (deg) | B (cyc/rev) | C (deg) | residual (deg^2) "
       "| A, B, C without drift correction |\n|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t j = 0; j < a.fits.size(); ++j) {
    const SubjectPointingFit& f = a.fits[j];
    const SineFit& u = a.fits_uncorrected[j].fit;
    o << "| " << f.subject << " | " << f.kept << " | " << f.outliers << " | " << fixed(f.bias_deg, 2) << " "
      << fit_cells(f.fit) << " " << fixed(f.residual_deg2, 0) << " | " << fixed(u.amplitude, 2) << ", "
      << fixed(u.frequency, 3) << ", " << fixed(u.phase / kDeg, 0) << " |\n";
  }
  const nlohmann::json& m = r.summary["mean_of_subject_fits"];
  const nlohmann::json& mu = r.summary["mean_of_subject_fits_without_drift_correction"];
  o << "\n| | A (deg) | B (cyc/rev) | C (deg) |\n|---|---|---|---|\n"
    << "| mean of subject fits | " << fixed(m["amplitude_deg"]["mean"], 2) << " +- " << fixed(m["amplitude_deg"]["sd"], 2)
    << " | " << fixed(m["frequency_cycles_per_rev"]["mean"], 3) << " +- " << fixed(m["frequency_cycles_per_rev"]["sd"], 3)
    << " | " << fixed(m["phase_deg"]["mean"], 0) << " +- " << fixed(m["phase_deg"]["sd"], 0) << " |\n"
    << "| same without drift correction | " << fixed(mu["amplitude_deg"]["mean"], 2) << " | "
    << fixed(mu["frequency_cycles_per_rev"]["mean"], 3) << " | " << fixed(mu["phase_deg"]["mean"], 0) << " |\n"
    << "| fit of the mean curve (Figure 3-5) " << fit_cells(a.mean.fit) << "\n"
    << "| same without drift correction " << fit_cells(a.mean_uncorrected.fit) << "\n"
    << "| thesis: mean of subject fits | " << fixed(ref.mean.amplitude_deg, 2) << " +- " << fixed(ref.sd.amplitude_deg, 2)
    << " | " << fixed(ref.mean.frequency_cycles_per_rev, 2) << " +- " << fixed(ref.sd.frequency_cycles_per_rev, 2)
    << " | " << fixed(ref.mean.phase_deg, 0) << " +- " << fixed(ref.sd.phase_deg, 0) << " |\n"
    << "| thesis: fit of the mean curve | " << fixed(ref.mean_curve.amplitude_deg, 2) << " | "
    << fixed(ref.mean_curve.frequency_cycles_per_rev, 2) << " | " << fixed(ref.mean_curve.phase_deg, 0) << " |\n\n";
  o << "## Does the amplitude depend on radius or speed?\n\n";
  for (const AmplitudeDependence* d : {&a.radius, &a.speed}) {
    o << "- " << d->factor << ": ";
    for (std::size_t i = 0; i < d->levels.size(); ++i)
      o << (i ? ", " : "") << d->levels[i] << " -> mean A " << fixed(d->mean_amplitude_deg[i], 2) << " deg";
    if (d->anova.ok)
      o << "; F(" << d->anova.fixed.df << ", " << d->anova.interaction.df << ") = " << fixed(d->anova.fixed.F, 2)
        << ", p = " << std::setprecision(3) << d->anova.fixed.p << ": "
        << (d->significant ? "depends" : "no significant dependence");
    else
      o << "; not tested (" << d->anova.message << ")";
    o << ".\n";
  }
  o << "\nTest: " << a.radius.test << ". Thesis: amplitude depends on radius, not on speed.\n\n";
  if (c.synthetic) {
    o << "## Closed loop (synthetic): recovered fit vs. the generating hypothesis\n\n"
      << "Reference: the same pipeline on the noise-free generating Delta-PS at the true intrinsic angles. "
      << "Allowance: " << c.analysis.closed_loop_sigmas << " standard errors (sigma = recovered RMS residual; "
      << "SE_A = sigma sqrt(2/n), SE_B = sigma sqrt(6)/(pi A sqrt n), SE_C = sigma sqrt(8/n)/A).\n\n"
      << "| subject | reference A, B, C | recovered A, B, C | SE A, B, C | within | hypothesis fit per radius (A, B, C) |\n"
      << "|---|---|---|---|---|---|\n";
    for (const ClosedLoopCheck& k : r.closed_loop) {
      o << "| " << k.subject << " | " << fixed(k.reference.amplitude, 2) << ", " << fixed(k.reference.frequency, 3)
        << ", " << fixed(k.reference.phase / kDeg, 1) << " | " << fixed(k.recovered.amplitude, 2) << ", "
        << fixed(k.recovered.frequency, 3) << ", " << fixed(k.recovered.phase / kDeg, 1) << " | "
        << fixed(k.se_amplitude_deg, 3) << ", " << fixed(k.se_frequency, 4) << ", " << fixed(k.se_phase_deg, 2)
        << " | " << (k.amplitude_ok && k.frequency_ok && k.phase_ok ? "yes" : "NO") << " | ";
      for (std::size_t i = 0; i < k.curve_fits.size(); ++i)
        o << (i ? "; " : "") << c.synth.radii_deg[i] << " deg: " << fixed(k.curve_fits[i].amplitude, 2) << ", "
          << fixed(k.curve_fits[i].frequency, 3) << ", " << fixed(k.curve_fits[i].phase / kDeg, 0);
      o << " |\n";
    }
    o << "\n";
  }
  o << "## Sessions\n\n| subject | session | detected | outbound | left out | trials without movement |\n"
    << "|---|---|---|---|---|---|\n";
  for (const SessionCounts& k : a.sessions)
    o << "| " << k.subject << " | " << k.session << " | " << k.detected << " | " << k.outbound << " | "
      << k.not_outbound << " | " << k.trials_without_movement << " |\n";
  o << "\nTiming: synthesis " << fixed(r.synthesis_seconds, 2) << " s, analysis " << fixed(r.analysis_seconds, 3)
    << " s.\n";
  return o.str();
}

}  // namespace

void write_pointing_study(const PointingStudyConfig& c, const PointingStudyResult& r, const std::string& dir) {
  const auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  const PointingAnalysis& a = r.analysis;
  const auto rows = [](const std::vector<SubjectPointingFit>& fits) {
    std::vector<SubjectFit> out;
    for (const SubjectPointingFit& f : fits)
      if (f.fit.ok()) out.push_back(f.row());
    return out;
  };
  const std::string comment =
      "Sine fits Delta-PS = A sin(B*theta + C) of each subject's outbound movements (Section 3.2.1),\n"
      "study " + c.name + ", wristlab " + WRISTLAB_VERSION + "; residual = sum of squared residuals [deg^2].";
  write_file_atomically(path("movements.csv"), [&](std::ostream& o) { write_pointing_movements_csv(o, a.movements); });
  write_file_atomically(path("subject_fits.csv"), [&](std::ostream& o) {
    write_subject_fits_csv(o, rows(a.fits), comment + "\ntheta: drift-corrected target angle (Figure 3-2).");
  });
  write_file_atomically(path("subject_fits_uncorrected.csv"), [&](std::ostream& o) {
    write_subject_fits_csv(o, rows(a.fits_uncorrected), comment + "\ntheta: screen angle (no drift correction).");
  });
  write_file_atomically(path("mean_curve.csv"), [&](std::ostream& o) {
    o << "angle_deg,mean_delta_ps_deg,subjects,correction\n";
    for (std::size_t i = 0; i < a.mean.angle_deg.size(); ++i)
      o << format_double(a.mean.angle_deg[i]) << ',' << format_double(a.mean.mean_deg[i]) << ','
        << a.mean.subjects[i] << ",drift\n";
    for (std::size_t i = 0; i < a.mean_uncorrected.angle_deg.size(); ++i)
      o << format_double(a.mean_uncorrected.angle_deg[i]) << ',' << format_double(a.mean_uncorrected.mean_deg[i])
        << ',' << a.mean_uncorrected.subjects[i] << ",none\n";
  });
  write_file_atomically(path("summary.json"), [&](std::ostream& o) { o << r.summary.dump(2) << '\n'; });
  write_file_atomically(path("report.md"), [&](std::ostream& o) { o << pointing_report(c, r); });
  write_file_atomically(path("config.toml"), [&](std::ostream& o) { o << c.resolved_toml(); });
}

}  // namespace wristlab
