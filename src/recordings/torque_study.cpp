#include "wristlab/recordings/torque_study.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/numerics/statistics.hpp"
#include "wristlab/study/study_header.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

constexpr double kFastDuration_s = 0.25;  // Section 2.3.1: "durations less than 250 ms"

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open config");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}


// The files of a folder that are recordings: CSV and OpenSim Storage files.
bool is_recording_file(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".csv" || ext == ".sto" || ext == ".mot";
}

std::vector<std::string> recordings_from_node(const toml::node& n, const std::string& where,
                                              const fs::path& base) {
  std::vector<std::string> items;
  if (auto s = n.value<std::string>()) {
    items.push_back(*s);
  } else if (auto a = n.as_array()) {
    for (const toml::node& e : *a) {
      auto s2 = e.value<std::string>();
      if (!s2) throw InputError(where + " must be a file, a folder or a list of files");
      items.push_back(*s2);
    }
  } else {
    throw InputError(where + " must be a file, a folder or a list of files");
  }
  std::vector<std::string> out;
  for (const std::string& item : items) {
    const std::string path = resolve_config_path(item, base.string());
    if (fs::is_directory(path)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::directory_iterator(path))
        if (entry.is_regular_file() && is_recording_file(entry.path()))
          found.push_back(entry.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) throw InputError(where + ": folder '" + item + "' holds no .csv, .sto or .mot file");
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(path)) {
      out.push_back(path);
    } else {
      throw InputError(where + ": no such file or folder '" + item + "'");
    }
  }
  return out;
}

std::string describe_parameters(const Parameters& p) {
  std::ostringstream s;
  bool first = true;
  for (const ParameterField& f : parameter_fields()) {
    s << (first ? "" : ", ") << f.name << "=" << f.get(p);
    first = false;
  }
  return s.str();
}

// The planned movement whose interval holds time t, or -1.
int planned_at(const std::vector<PlannedMovement>& plan, double t) {
  auto it = std::upper_bound(plan.begin(), plan.end(), t,
                             [](double v, const PlannedMovement& m) { return v < m.start_s; });
  if (it == plan.begin()) return -1;
  --it;
  if (t <= it->start_s + it->duration_s) return static_cast<int>(it - plan.begin());
  return -1;
}

nlohmann::json stats_json(const std::vector<double>& x) {
  const Descriptive d = describe(x);
  return {{"n", d.n}, {"mean", d.mean}, {"sd", d.sd}, {"se", d.se},
          {"ci95_low", d.ci95_low}, {"ci95_high", d.ci95_high}};
}

using Getter = double (*)(const MovementTorques&);
struct Quantity {
  const char* name;
  Getter get;
};
const Quantity kElements[4] = {{"inertia", [](const MovementTorques& t) { return t.M[kInertia]; }},
                               {"damping", [](const MovementTorques& t) { return t.M[kDamping]; }},
                               {"stiffness", [](const MovementTorques& t) { return t.M[kStiffness]; }},
                               {"gravity", [](const MovementTorques& t) { return t.M[kGravity]; }}};
const Quantity kRatios[4] = {{"all", [](const MovementTorques& t) { return t.R; }},
                             {"inertia", [](const MovementTorques& t) { return t.R_element[0]; }},
                             {"damping", [](const MovementTorques& t) { return t.R_element[1]; }},
                             {"stiffness", [](const MovementTorques& t) { return t.R_element[2]; }}};

std::vector<double> collect(const std::vector<const MovementRecord*>& ms, Getter g) {
  std::vector<double> v;
  v.reserve(ms.size());
  for (const MovementRecord* m : ms) v.push_back(g(m->torques));
  return v;
}

nlohmann::json group_json(const std::vector<const MovementRecord*>& ms) {
  nlohmann::json j;
  j["count"] = ms.size();
  for (const Quantity& q : kElements) j["elements"][q.name] = stats_json(collect(ms, q.get));
  for (const Quantity& q : kRatios) j["ratios"][q.name] = stats_json(collect(ms, q.get));
  for (int a = 0; a < kApproximationCount; ++a) {
    std::vector<double> mean, max;
    for (const MovementRecord* m : ms) {
      mean.push_back(m->torques.error[static_cast<std::size_t>(a)].mean_pct);
      max.push_back(m->torques.error[static_cast<std::size_t>(a)].max_pct);
    }
    j["approximations"][approximation_name(a)] = {{"mean_error_pct", stats_json(mean)},
                                                  {"max_error_pct", stats_json(max)}};
  }
  return j;
}

// Mixed two-way ANOVA of quantities (fixed) x subject (random), and each adjacent pair of the
// given ordering on its own.
nlohmann::json anova_json(const std::vector<MovementRecord>& ms,
                          const std::vector<std::string>& subjects,
                          const std::vector<Quantity>& order) {
  auto cells_for = [&](const std::vector<Quantity>& qs) {
    std::vector<std::vector<std::vector<double>>> cells(
        qs.size(), std::vector<std::vector<double>>(subjects.size()));
    std::map<std::string, std::size_t> index;
    for (std::size_t j = 0; j < subjects.size(); ++j) index[subjects[j]] = j;
    for (const MovementRecord& m : ms) {
      const auto it = index.find(m.subject);
      if (it == index.end()) continue;
      for (std::size_t i = 0; i < qs.size(); ++i) cells[i][it->second].push_back(qs[i].get(m.torques));
    }
    // Subjects without movements are left out.
    for (auto& level : cells)
      level.erase(std::remove_if(level.begin(), level.end(),
                                 [](const std::vector<double>& c) { return c.empty(); }),
                  level.end());
    return cells;
  };
  auto table_json = [](const MixedAnovaResult& r) {
    nlohmann::json j;
    j["ok"] = r.ok;
    if (!r.ok) {
      j["message"] = r.message;
      return j;
    }
    j["fixed"] = {{"F", r.fixed.F}, {"df", r.fixed.df}, {"df_error", r.interaction.df}, {"p", r.fixed.p}};
    j["subject"] = {{"F", r.random.F}, {"df", r.random.df}, {"df_error", r.error.df}, {"p", r.random.p}};
    j["interaction"] = {{"F", r.interaction.F}, {"df", r.interaction.df}, {"df_error", r.error.df},
                        {"p", r.interaction.p}};
    return j;
  };
  nlohmann::json out = table_json(mixed_two_way_anova(cells_for(order)));
  out["levels"] = nlohmann::json::array();
  for (const Quantity& q : order) out["levels"].push_back(q.name);
  out["pairwise"] = nlohmann::json::array();
  for (std::size_t i = 0; i + 1 < order.size(); ++i) {
    const auto cells = cells_for({order[i], order[i + 1]});
    const MixedAnovaResult r = mixed_two_way_anova(cells);
    double diff = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < cells[0].size(); ++j)
      for (std::size_t k = 0; k < cells[0][j].size(); ++k, ++n) diff += cells[0][j][k] - cells[1][j][k];
    nlohmann::json pj = table_json(r);
    pj["greater"] = order[i].name;
    pj["smaller"] = order[i + 1].name;
    pj["mean_difference"] = n ? diff / static_cast<double>(n) : 0.0;
    pj["holds"] = n > 0 && diff > 0.0;
    out["pairwise"].push_back(pj);
  }
  return out;
}


}  // namespace

std::uint64_t session_seed(std::uint64_t seed, std::size_t index, int session) {
  // SplitMix64 of a combination: independent streams per subject and session.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (2 * index + static_cast<std::uint64_t>(session) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

TorqueStudyConfig load_torque_study(const std::string& path) {
  return parse_torque_study(read_text(path), path, fs::path(path).parent_path().string());
}

TorqueStudyConfig torque_study_of_recording(const std::string& recording, const std::string& params,
                                            bool degrees, bool opensim_coordinates) {
  TorqueStudyConfig c;
  c.name = fs::path(recording).stem().string();
  c.output_dir = (fs::path("results") / c.name).string();
  c.source = recording;
  c.text = "# wristlab analyze-torques --recording " + recording + " --params " + params +
           (degrees ? " --degrees" : "") + (opensim_coordinates ? " --opensim-coordinates" : "") + "\n";
  c.recording.angle_unit = degrees ? AngleUnit::kDegrees : AngleUnit::kRadians;
  c.recording.opensim_coordinates = opensim_coordinates;
  SubjectSpec s;
  s.name = "subject";
  s.parameters = resolve_parameters(params);
  s.parameters_source = params;
  s.recordings = {recording};
  c.subjects.push_back(s);
  return c;
}

TorqueStudyConfig parse_torque_study(const std::string& text, const std::string& path,
                                     const std::string& base_dir) {
  return parse_torque_study(parse_toml(text, path), text, path, base_dir);
}

TorqueStudyConfig parse_torque_study(const toml::table& root, const std::string& text, const std::string& path,
                                     const std::string& base_dir) {
  TorqueStudyConfig c;
  c.source = path;
  c.text = text;
  const fs::path base(base_dir);
  TomlOptions top(&root, path, "");
  if (top.has("protocol"))
    throw InputError(top.where("protocol") + ": the synthetic protocol is the table [synthetic] (its keys "
                     "unchanged, format included)");

  const StudyStart start = read_study_start(top, base_dir);
  c.name = start.header.name;
  c.description = start.header.description;
  c.threads = start.header.threads;
  c.output_dir = start.output_dir;
  c.signal = read_options<SignalOptions>(top.table("signal"), path, "signal");
  c.recording = read_options<RecordingOptions>(top.table("recordings"), path, "recordings");
  c.synthetic = top.has("synthetic");
  if (c.synthetic) {
    const auto s = read_options<TorqueSyntheticOptions>(top.table("synthetic"), path, "synthetic");
    c.protocol = s.protocol;
    c.synthetic_format = s.format;
  }

  const toml::node* subjects = top.node("subjects");
  if (!subjects) throw InputError(path + ": needs at least one [[subjects]] entry");
  const toml::array* arr = subjects->as_array();
  if (!arr || arr->empty())
    throw InputError(toml_location(path, *subjects) + ": key 'subjects' must be an array of tables");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string key = "subjects[" + std::to_string(i) + "]";
    const toml::table* t = (*arr)[i].as_table();
    if (!t) throw InputError(toml_location(path, (*arr)[i]) + ": '" + key + "' must be a table");
    TomlOptions so(t, path, key);
    SubjectSpec s;
    s.name = so.unique_name("name", [&c](const std::string& n) {
      return std::any_of(c.subjects.begin(), c.subjects.end(), [&n](const SubjectSpec& o) { return o.name == n; });
    });
    s.sex = so.string("sex", "", {"", "male", "female"});
    const ConfiguredParameters cp =
        parameters_from_node(so.node("parameters"), path, so.full_key("parameters"), base.string());
    s.parameters = cp.parameters;
    s.parameters_source = cp.description;
    const toml::node* rn = so.node("recordings");
    if (c.synthetic && rn)
      throw InputError(so.where("recordings") + ": not allowed with [synthetic] (recordings are synthesized)");
    if (!c.synthetic) {
      if (!rn) throw InputError(so.where("recordings") + " is required without [synthetic]");
      s.recordings = recordings_from_node(*rn, so.where("recordings"), base);
    }
    so.finish();
    c.subjects.push_back(std::move(s));
  }
  top.finish();
  return c;
}

std::string TorqueStudyConfig::resolved_toml() const {
  toml::table out = study_start_table(StudyHeader{name, description, threads}, output_dir);
  out.insert("signal", options_table(signal));
  out.insert("recordings", options_table(recording));
  if (synthetic) out.insert("synthetic", options_table(TorqueSyntheticOptions{protocol, synthetic_format}));
  toml::array subject_tables;
  for (const SubjectSpec& s : subjects) {
    toml::table t{{"name", s.name}, {"sex", s.sex}, {"parameters", parameters_table(s.parameters)}};
    if (!synthetic) {
      toml::array files;
      for (const std::string& f : s.recordings) files.push_back(fs::absolute(f).lexically_normal().string());
      t.insert("recordings", std::move(files));
    }
    subject_tables.push_back(std::move(t));
  }
  out.insert("subjects", std::move(subject_tables));
  std::ostringstream os;
  os << "# Resolved config of torque study '" << name << "': every value used, defaults included, paths\n"
     << "# absolute, each subject's parameters written out. `wristlab analyze-torques` on this file\n"
     << "# reproduces the analysis.\n"
     << out << '\n';
  return os.str();
}

std::vector<SyntheticSession> synthesize_subject(const TorqueStudyConfig& c, std::size_t index) {
  std::vector<SyntheticSession> out;
  out.push_back(synthesize_session(c.protocol, "comfortable", c.protocol.comfortable_duration_s,
                                   session_seed(c.protocol.seed, index, 0)));
  out.push_back(synthesize_session(c.protocol, "fast", c.protocol.fast_duration_s,
                                   session_seed(c.protocol.seed, index, 1)));
  return out;
}

std::vector<MovementRecord> analyze_subject(const SubjectSpec& subject,
                                            const std::vector<SubjectRecording>& recordings,
                                            const SignalOptions& options) {
  static const std::vector<StarTarget> targets = star_targets();
  std::vector<MovementRecord> out;
  for (const SubjectRecording& r : recordings) {
    const ProcessedSignals s = process_joint_angles(r.recording.time, r.recording.q, options);
    const std::vector<MovementSegment> segments = detect_movements(s.time, s.speed, options);
    for (const MovementSegment& seg : segments) {
      MovementRecord m;
      m.subject = subject.name;
      m.recording = r.label;
      m.speed = r.speed;
      if (!r.plan.empty()) {
        const int k = planned_at(r.plan, s.time[seg.peak]);
        if (k >= 0) {
          const PlannedMovement& pm = r.plan[static_cast<std::size_t>(k)];
          const StarTarget& t = targets[static_cast<std::size_t>(pm.target)];
          m.target = t.name;
          m.category = t.category;
          m.direction = pm.outbound ? "out" : "in";
        }
      }
      m.torques = analyze_movement(subject.parameters, s, seg);
      out.push_back(std::move(m));
    }
  }
  return out;
}

TorqueStudyResult run_torque_study(const TorqueStudyConfig& c) {
  const std::size_t n = c.subjects.size();
  std::vector<std::vector<MovementRecord>> per_subject(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<double> input_seconds(n, 0.0);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        const auto t_input = std::chrono::steady_clock::now();
        std::vector<SubjectRecording> recs;
        if (c.synthetic) {
          for (SyntheticSession& s : synthesize_subject(c, i))
            recs.push_back({s.speed, std::move(s.recording), std::move(s.plan), s.speed});
        } else {
          for (const std::string& path : c.subjects[i].recordings)
            recs.push_back({fs::path(path).filename().string(), read_recording(path, c.recording), {}, ""});
        }
        input_seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_input).count();
        per_subject[i] = analyze_subject(c.subjects[i], recs, c.signal);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  unsigned threads = c.threads > 0 ? static_cast<unsigned>(c.threads) : std::thread::hardware_concurrency();
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n)));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  TorqueStudyResult r;
  r.analysis_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (double v : input_seconds) r.input_seconds += v;
  r.threads = threads;
  for (auto& v : per_subject)
    for (auto& m : v) r.movements.push_back(std::move(m));
  std::vector<std::string> names;
  for (const SubjectSpec& s : c.subjects) names.push_back(s.name);
  r.summary = summarize_movements(r.movements, names);
  r.summary["study"] = c.name;
  r.summary["version"] = WRISTLAB_VERSION;
  r.summary["config"] = fs::path(c.source).filename().string();
  r.summary["synthetic"] = c.synthetic;
  r.summary["signal"] = nlohmann::json::parse(json_text(options_table(c.signal)));
  if (c.synthetic) r.summary["protocol"] = nlohmann::json::parse(json_text(options_table(c.protocol)));
  nlohmann::json subjects = nlohmann::json::array();
  for (const SubjectSpec& s : c.subjects)
    subjects.push_back({{"name", s.name}, {"sex", s.sex}, {"parameters_source", s.parameters_source},
                        {"parameters", describe_parameters(s.parameters)}});
  r.summary["subjects"] = subjects;
  return r;
}

nlohmann::json summarize_movements(const std::vector<MovementRecord>& ms,
                                   const std::vector<std::string>& subject_names) {
  nlohmann::json j;
  std::vector<const MovementRecord*> all;
  for (const MovementRecord& m : ms) all.push_back(&m);
  const nlohmann::json g = group_json(all);
  j["movement_count"] = ms.size();
  // The shape the issue names: elements -> mean, ratios -> {mean, sd}, approximations ->
  // {mean_error_pct, max_error_pct} (means over movements of each movement's mean and max).
  for (const Quantity& q : kElements) j["elements"][q.name] = g["elements"][q.name]["mean"];
  for (const Quantity& q : kRatios)
    j["ratios"][q.name] = {{"mean", g["ratios"][q.name]["mean"]}, {"sd", g["ratios"][q.name]["sd"]}};
  for (int a = 0; a < kApproximationCount; ++a) {
    const auto& e = g["approximations"][approximation_name(a)];
    double largest = 0.0;
    for (const MovementRecord& m : ms)
      largest = std::max(largest, m.torques.error[static_cast<std::size_t>(a)].max_pct);
    j["approximations"][approximation_name(a)] = {{"mean_error_pct", e["mean_error_pct"]["mean"]},
                                                  {"max_error_pct", e["max_error_pct"]["mean"]},
                                                  {"largest_max_error_pct", largest}};
  }
  // By target category (Figure 2-3) and by speed.
  std::map<std::string, std::vector<const MovementRecord*>> by_category, by_speed;
  for (const MovementRecord& m : ms) {
    if (!m.category.empty()) by_category[m.category].push_back(&m);
    if (!m.speed.empty()) by_speed[m.speed].push_back(&m);
  }
  j["categories"]["all"] = g;
  for (const auto& [name, v] : by_category) j["categories"][name] = group_json(v);
  for (const auto& [name, v] : by_speed) j["speeds"][name] = group_json(v);
  // Pure-PS movements (Figure 2-2 C-D): targets involving PS only.
  // By duration (Figures 2-2, 2-4): bins of 0.1 s.
  std::map<int, std::vector<const MovementRecord*>> bins;
  for (const MovementRecord& m : ms) bins[static_cast<int>(std::floor(m.torques.duration_s / 0.1))].push_back(&m);
  j["durations"] = nlohmann::json::array();
  for (const auto& [b, v] : bins) {
    nlohmann::json bj = group_json(v);
    bj["from_s"] = 0.1 * b;
    bj["to_s"] = 0.1 * (b + 1);
    j["durations"].push_back(bj);
  }
  // Shares of the fastest movements (Section 2.3.1: inertia <= 15 %, damping <= 25 %).
  std::vector<double> inertia_share, damping_share;
  for (const MovementRecord& m : ms) {
    if (m.torques.duration_s >= kFastDuration_s) continue;
    const auto& M = m.torques.M;
    const double sum = M[0] + M[1] + M[2] + M[3];
    if (sum <= 0.0) continue;
    inertia_share.push_back(100.0 * M[kInertia] / sum);
    damping_share.push_back(100.0 * M[kDamping] / sum);
  }
  auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  j["fast_movements"] = {{"duration_below_s", kFastDuration_s},
                         {"count", inertia_share.size()},
                         {"inertia_share_pct", {{"mean", describe(inertia_share).mean}, {"max", max_of(inertia_share)}}},
                         {"damping_share_pct", {{"mean", describe(damping_share).mean}, {"max", max_of(damping_share)}}}};
  // Section 2.2.3's tests: element fixed x subject random, in the thesis's orders.
  j["anova"]["elements"] =
      anova_json(ms, subject_names, {kElements[kGravity], kElements[kStiffness], kElements[kDamping], kElements[kInertia]});
  j["anova"]["ratios"] = anova_json(ms, subject_names, {kRatios[3], kRatios[2], kRatios[1]});
  std::vector<MovementRecord> ps_only;
  for (const MovementRecord& m : ms)
    if (m.category == "PS") ps_only.push_back(m);
  if (!ps_only.empty())
    j["anova"]["elements_pure_ps"] = anova_json(
        ps_only, subject_names, {kElements[kGravity], kElements[kStiffness], kElements[kDamping], kElements[kInertia]});
  return j;
}

void write_movements_csv(std::ostream& out, const std::vector<MovementRecord>& ms) {
  out << "subject,recording,speed,target,category,direction,start_s,duration_s,peak_speed,"
         "M_inertia,M_damping,M_stiffness,M_gravity,R,R_inertia,R_damping,R_stiffness,"
         "E_no_velocity_mean_pct,E_no_velocity_max_pct,E_linearized_mean_pct,E_linearized_max_pct,"
         "E_decoupled_mean_pct,E_decoupled_max_pct,peak_torque,mean_torque\n";
  // Rows are formatted into one string; numbers as printf's %.8g, by std::to_chars (which
  // is specified to give the same text, and is several times faster than snprintf).
  std::string text;
  text.reserve(ms.size() * 256);
  auto put = [&](double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 8);
    text.push_back(',');
    text.append(buf, r.ptr);
  };
  for (const MovementRecord& m : ms) {
    const MovementTorques& t = m.torques;
    for (const std::string* f : {&m.subject, &m.recording, &m.speed, &m.target, &m.category}) {
      text.append(*f);
      text.push_back(',');
    }
    text.append(m.direction);
    put(t.start_s);
    put(t.duration_s);
    put(t.peak_speed);
    for (double v : t.M) put(v);
    put(t.R);
    for (double v : t.R_element) put(v);
    for (const ApproximationError& e : t.error) {
      put(e.mean_pct);
      put(e.max_pct);
    }
    put(t.peak_torque);
    put(t.mean_torque);
    text.push_back('\n');
  }
  out << text;
}

std::string torque_report_markdown(const TorqueStudyConfig& c, const nlohmann::json& s) {
  std::ostringstream r;
  char buf[256];
  auto pct = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.2f", 100.0 * v);
    return std::string(buf);
  };
  auto f = [&](double v, const char* fmt = "%.3g") {
    std::snprintf(buf, sizeof buf, fmt, v);
    return std::string(buf);
  };
  r << "# " << c.name << ": torques of wrist and forearm movements (Chapter 2)\n\n";
  r << "Config `" << fs::path(c.source).filename().string() << "`, wristlab " << WRISTLAB_VERSION << ", "
    << s["movement_count"].get<std::size_t>() << " movements of " << c.subjects.size() << " subjects"
    << (c.synthetic ? " (synthetic protocol; see docs/validation-torques.md)" : "") << ".\n\n";
  r << "## Mean torque-vector magnitude per element (Eq. 2-3) [N m]\n\n"
    << "| element | this study (mean +- SD) | thesis |\n|---|---|---|\n";
  const char* thesis_el[4] = {"smallest (about 1/10 of stiffness)", "about 1/10 of stiffness",
                              "second largest", "largest"};
  for (int e = 3; e >= 0; --e) {
    const auto& st = s["categories"]["all"]["elements"][element_name(e)];
    r << "| " << element_name(e) << " | " << f(st["mean"].get<double>(), "%.4f") << " +- "
      << f(st["sd"].get<double>(), "%.4f") << " | " << thesis_el[e] << " |\n";
  }
  const auto& el = s["anova"]["elements"];
  r << "\nOrdering gravity > stiffness > damping > inertia (thesis: all pairwise p < 0.0001):";
  for (const auto& pw : el["pairwise"])
    r << " " << pw["greater"].get<std::string>() << ">" << pw["smaller"].get<std::string>() << " "
      << (pw["holds"].get<bool>() ? "holds" : "FAILS")
      << (pw["ok"].get<bool>() ? " (p = " + f(pw["fixed"]["p"].get<double>()) + ")" : "") << ";";
  r << "\n\nFastest movements (< 250 ms, " << s["fast_movements"]["count"].get<std::size_t>()
    << "): inertia share of the summed element torques max "
    << f(s["fast_movements"]["inertia_share_pct"]["max"].get<double>(), "%.1f") << " % (thesis at most ~15 %), damping max "
    << f(s["fast_movements"]["damping_share_pct"]["max"].get<double>(), "%.1f") << " % (thesis ~25 %).\n\n";
  r << "## Interaction-to-main torque ratios (Eq. 2-4, 2-5) [%]\n\n"
    << "| ratio | this study (mean +- SD) | thesis |\n|---|---|---|\n";
  const char* thesis_r[4] = {"18 +- 13", "8.9 +- 4.1", "18 +- 11", "18 +- 12"};
  for (int k = 0; k < 4; ++k) {
    const auto& st = s["ratios"][kRatios[k].name];
    r << "| " << (k ? "R_" : "R ") << (k ? kRatios[k].name : "(all)") << " | " << pct(st["mean"].get<double>())
      << " +- " << pct(st["sd"].get<double>()) << " | " << thesis_r[k] << " |\n";
  }
  r << "\nOrdering R_stiffness > R_damping > R_inertia (thesis p < 0.001):";
  for (const auto& pw : s["anova"]["ratios"]["pairwise"])
    r << " " << pw["greater"].get<std::string>() << ">" << pw["smaller"].get<std::string>() << " "
      << (pw["holds"].get<bool>() ? "holds" : "FAILS")
      << (pw["ok"].get<bool>() ? " (p = " + f(pw["fixed"]["p"].get<double>()) + ")" : "") << ";";
  r << "\n\n## Approximation errors [% of the movement's peak torque]\n\n"
    << "| approximation | mean error (this / thesis) | max error (this / thesis) | largest max |\n|---|---|---|---|\n";
  const char* thesis_a[3][2] = {{"0.08", "0.54"}, {"0.83", "1.9"}, {"9.7", "17"}};
  for (int a = 0; a < kApproximationCount; ++a) {
    const auto& e = s["approximations"][approximation_name(a)];
    r << "| " << a + 1 << ". " << approximation_name(a) << " | " << f(e["mean_error_pct"].get<double>()) << " / "
      << thesis_a[a][0] << " | " << f(e["max_error_pct"].get<double>()) << " / " << thesis_a[a][1] << " | "
      << f(e["largest_max_error_pct"].get<double>()) << " |\n";
  }
  r << "\nMean and max error: means over movements of each movement's time-averaged and largest "
       "error.\n\n## By target category (Figure 2-3) [N m]\n\n"
    << "| category | n | inertia | damping | stiffness | gravity | R [%] |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [name, g] : s["categories"].items()) {
    r << "| " << name << " | " << g["count"].get<std::size_t>();
    for (int e = 0; e < 4; ++e) r << " | " << f(g["elements"][element_name(e)]["mean"].get<double>(), "%.4f");
    r << " | " << pct(g["ratios"]["all"]["mean"].get<double>()) << " |\n";
  }
  if (s.contains("speeds")) {
    r << "\n## By session\n\n| speed | n | mean duration [s] | no-velocity | linearized | decoupled (mean error %) |\n|---|---|---|---|---|---|\n";
    for (const auto& [name, g] : s["speeds"].items()) {
      r << "| " << name << " | " << g["count"].get<std::size_t>() << " | - ";
      for (int a = 0; a < kApproximationCount; ++a)
        r << " | " << f(g["approximations"][approximation_name(a)]["mean_error_pct"]["mean"].get<double>());
      r << " |\n";
    }
  }
  r << "\nPlots: fig2-2-elements.png, fig2-3-categories.png, fig2-4-ratios.png, "
       "fig2-5-approximations.png (scripts/plot_torques.py).\n";
  return r.str();
}

void write_torque_study(const TorqueStudyConfig& c, const TorqueStudyResult& r, const std::string& dir) {
  const fs::path d(dir);
  // Everything is formatted before the first file is replaced.
  std::ostringstream csv;
  write_movements_csv(csv, r.movements);
  const std::string json = r.summary.dump(2) + "\n";
  const std::string report = torque_report_markdown(c, r.summary);
  write_file_atomically((d / "movements.csv").string(), [&](std::ostream& o) { o << csv.str(); });
  write_file_atomically((d / "summary.json").string(), [&](std::ostream& o) { o << json; });
  write_file_atomically((d / "report.md").string(), [&](std::ostream& o) { o << report; });
  write_file_atomically((d / "config.toml").string(), [&](std::ostream& o) { o << c.resolved_toml(); });
}

std::vector<std::string> write_synthetic_recordings(const TorqueStudyConfig& c, const std::string& dir) {
  if (!c.synthetic) throw InputError(c.source + ": no [synthetic] table: nothing to synthesize");
  std::vector<std::string> written;
  for (std::size_t i = 0; i < c.subjects.size(); ++i) {
    int k = 0;
    for (const SyntheticSession& s : synthesize_subject(c, i)) {
      const std::string path = (fs::path(dir) / (c.subjects[i].name + "-" + s.speed + ".csv")).string();
      write_file_atomically(path, [&](std::ostream& o) {
        if (c.synthetic_format == RecordingFormat::kOrientations)
          write_orientation_recording(o, orientations_for_session(s, c.protocol, session_seed(c.protocol.seed + 1, i, k)));
        else
          write_joint_recording(o, s.recording, AngleUnit::kRadians);
      });
      written.push_back(path);
      ++k;
    }
  }
  return written;
}

}  // namespace wristlab
