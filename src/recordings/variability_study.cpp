#include "wristlab/recordings/variability_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/html_report.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/table_file.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/recordings/pointing_config.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"
#include "wristlab/study/targets.hpp"
#include "wristlab/study/variability_report.hpp"

namespace wristlab {
namespace fs = std::filesystem;

namespace {

constexpr const char* kTrialCsvColumns[] = {"target_angle_deg", "trial", "time_s", "alpha", "beta", "gamma"};

// The target angle of a screen point, the convention of study/targets.hpp (0 radial, clockwise).
double screen_angle_deg(const Eigen::Vector2d& xy) {
  const Target t0 = make_target(0.0, 15.0), t90 = make_target(90.0, 15.0);
  const double a = std::atan2(xy.dot(t90.screen.normalized()), xy.dot(t0.screen.normalized()));
  return a * 180.0 / std::numbers::pi;
}

double angle_difference_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return std::abs(d);
}

}  // namespace

TrialsByTarget read_trials_csv(const std::string& path) {
  const CsvTable t = read_csv_file(path);
  std::size_t col[6];
  for (int k = 0; k < 6; ++k) col[k] = t.column(kTrialCsvColumns[k]);
  // Trials by (angle, trial id), in order of first appearance within each angle.
  std::map<double, std::map<long, Trial>> by;
  std::map<long, std::pair<double, std::size_t>> trial_angle;  // trial id -> (angle, first row)
  std::map<std::pair<double, long>, std::size_t> last_row;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double angle = t.number(r, col[0]);
    const double id_value = t.number(r, col[1]);
    if (id_value != std::floor(id_value) || std::abs(id_value) > 1e15)
      throw InputError(t.where(r, col[1]) + ": a trial number must be an integer");
    const long id = static_cast<long>(id_value);
    // Trials of different targets mixed under one number: a trial has one target angle.
    if (const auto it = trial_angle.find(id); it == trial_angle.end()) trial_angle[id] = {angle, r};
    else if (it->second.first != angle) {
      std::ostringstream m;
      m << t.where(r, col[0]) << ": trial " << id << " has rows under target angles " << it->second.first << " (line "
        << t.line_numbers[it->second.second] << ") and " << angle << " deg; number the trials of each target apart";
      throw InputError(m.str());
    }
    Trial& trial = by[angle][id];
    const double time = t.number(r, col[2]);
    if (!trial.t.empty() && !(time > trial.t.back())) {
      std::ostringstream m;
      m << t.where(r, col[2]) << ": time " << time << " s does not increase within trial " << id << " (previous "
        << trial.t.back() << " s)";
      throw InputError(m.str());
    }
    trial.t.push_back(time);
    trial.q.emplace_back(t.number(r, col[3]), t.number(r, col[4]), t.number(r, col[5]));
    last_row[{angle, id}] = r;
  }
  if (by.empty()) throw InputError(path + ": no trials (no data rows)");
  TrialsByTarget out;
  for (auto& [angle, trials] : by) {
    out.angle_deg.push_back(angle);
    TrialSet set;
    std::vector<std::string> origin;
    for (auto& [id, trial] : trials) {
      origin.push_back(t.where(last_row[{angle, id}], col[0]) + " (trial " + std::to_string(id) + ")");
      if (trial.t.size() < 2) {
        const std::size_t r = last_row[{angle, id}];
        throw InputError(t.where(r, col[2]) + ": trial " + std::to_string(id) + " has a single sample; a trial needs at least 2");
      }
      set.push_back(std::move(trial));
    }
    out.sets.push_back(std::move(set));
    out.origin.push_back(std::move(origin));
  }
  return out;
}

void check_trials(const TrialsByTarget& trials, double tolerance_deg,
                  const std::function<std::string(std::size_t, std::size_t)>& where) {
  const auto place = [&](std::size_t k, std::size_t i) {
    if (k < trials.origin.size() && i < trials.origin[k].size()) return trials.origin[k][i];
    return where(k, i);
  };
  for (std::size_t k = 0; k < trials.sets.size(); ++k) {
    const TrialSet& set = trials.sets[k];
    if (set.size() < 2) {
      std::ostringstream m;
      m << place(k, 0) << ": target angle " << trials.angle_deg[k] << " deg has " << set.size()
        << " trial; the variance needs at least 2";
      throw InputError(m.str());
    }
    for (std::size_t i = 0; i < set.size(); ++i) {
      if (const std::string e = validate(set[i]); !e.empty()) throw InputError(place(k, i) + ": " + e);
      const Eigen::Vector2d xy = screen_coordinates(set[i].q.back());
      if (xy.norm() < 1e-6) continue;  // ends at the centre: no direction to judge
      const double a = screen_angle_deg(xy);
      if (angle_difference_deg(a, trials.angle_deg[k]) > tolerance_deg) {
        std::ostringstream m;
        m.precision(4);
        m << place(k, i) << ": this trial ends at target angle " << a << " deg, not near " << trials.angle_deg[k]
          << " deg (angle_tolerance_deg " << tolerance_deg << "): trials of different targets mixed under one angle?";
        throw InputError(m.str());
      }
    }
  }
}

VariabilityStudyConfig load_variability_study(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open config");
  std::ostringstream text;
  text << f.rdbuf();
  return parse_variability_study(text.str(), path, fs::path(path).parent_path().string());
}

VariabilityStudyConfig parse_variability_study(const std::string& text, const std::string& path,
                                               const std::string& base_dir) {
  VariabilityStudyConfig c;
  c.source = path;
  c.text = text;
  const toml::table root = parse_toml(c.text, path);
  TomlOptions top(&root, path, "");
  const StudyStart start = read_study_start(top, base_dir);
  c.header = start.header;
  c.output_dir = start.output_dir;
  c.html = start.html;
  TomlOptions tr(top.table("trials"), path, "trials");
  if (!tr.present()) throw InputError(top.where("trials") + " is missing: give file, files or pointing");
  // files = [{file, target_angle_deg}, ...], read by hand; the rest declared.
  if (const toml::node* n = tr.node("files")) {
    const toml::array* list = n->as_array();
    if (!list || list->empty()) throw InputError(tr.where("files") + " must be a non-empty array of tables");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const toml::table* e = (*list)[i].as_table();
      const std::string key = "trials.files[" + std::to_string(i) + "]";
      if (!e) throw InputError(tr.where("files") + ": entry " + std::to_string(i) + " must be a table {file, target_angle_deg}");
      TomlOptions eo(e, path, key);
      TrialFileSpec s;
      const std::string file = eo.string("file", "");
      if (file.empty()) throw InputError(eo.where("file") + " is missing");
      s.file = (fs::path(base_dir) / file).lexically_normal().string();
      if (!eo.has("target_angle_deg")) throw InputError(eo.where("target_angle_deg") + " is missing");
      s.target_angle_deg = eo.number("target_angle_deg", 0.0, -360.0, 360.0);
      eo.finish();
      c.files.push_back(s);
    }
  }
  TrialSourceOptions so;
  OptionReader reader(tr, base_dir);
  so.fields(reader);
  c.synthetic.count = 20;
  c.synthetic.fields(reader);
  tr.finish();
  if (const std::string e = c.synthetic.validate(); !e.empty()) throw InputError(tr.location() + ": [trials]: " + e);
  c.file = so.file;
  c.pointing = so.pointing;
  c.angle_tolerance_deg = so.angle_tolerance_deg;
  const int sources = !c.file.empty() + !c.files.empty() + !c.pointing.empty();
  if (sources != 1)
    throw InputError(tr.location() + ": [trials] needs exactly one of file, files and pointing (" +
                     std::to_string(sources) + " given)");
  c.ucm = read_options<UcmOptions>(top.table("ucm"), path, "ucm");
  top.finish();
  return c;
}

std::string VariabilityStudyConfig::resolved_toml() const {
  toml::table out = study_start_table(header, output_dir, html);
  toml::table trials = options_table(synthetic);
  if (!file.empty()) trials.insert("file", fs::absolute(file).string());
  if (!pointing.empty()) trials.insert("pointing", fs::absolute(pointing).string());
  if (!files.empty()) {
    toml::array list;
    for (const TrialFileSpec& s : files)
      list.push_back(toml::table{{"file", fs::absolute(s.file).string()}, {"target_angle_deg", s.target_angle_deg}});
    trials.insert("files", list);
  }
  trials.insert("angle_tolerance_deg", angle_tolerance_deg);
  out.insert("trials", trials);
  out.insert("ucm", options_table(ucm));
  std::ostringstream os;
  os << "# Resolved config of analyze-variability '" << header.name << "': every value used, defaults included.\n"
     << out << '\n';
  return os.str();
}

namespace {

// The pointing config's hypothesis, its first subject's parameters and its synthetic
// experiment's targets at the first radius, each movement repeated with motor noise.
TrialsByTarget synthetic_trials(const VariabilityStudyConfig& c, std::string& note) {
  const PointingStudyConfig p = load_pointing_study(c.pointing);
  if (p.subjects.empty()) throw InputError(c.pointing + ": no subjects");
  const Parameters& params = p.subjects.front().parameters;
  const std::vector<Target> targets = make_targets(p.synth.target_count, p.synth.radii_deg.at(0));
  TrialsByTarget out;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const TrialRequest request = trial_request(c.synthetic, k);
    Prediction pr = predict_target(*p.hypothesis, params, targets[k], true, &request);
    if (pr.status == PredictionStatus::kFailed)
      throw NumericalError("target " + std::to_string(targets[k].angle_deg) + " deg: " + pr.reason);
    TrialSet set;
    if (pr.trials) set = *pr.trials;
    else {
      const PredictedMovement m = pr.movement ? *pr.movement
                                              : minimum_jerk_movement_to(params, pr.posture, c.synthetic.duration_s);
      set = open_loop_trials(params, m, request);
    }
    out.angle_deg.push_back(targets[k].angle_deg);
    out.sets.push_back(std::move(set));
  }
  std::ostringstream n;
  n << c.synthetic.count << " open-loop noisy trials per target of the `" << p.hypothesis_name << "` hypothesis ("
    << fs::path(c.pointing).filename().string() << ", subject `" << p.subjects.front().name << "`, "
    << targets.size() << " targets at " << p.synth.radii_deg.at(0) << " deg), c_sdn = " << c.synthetic.noise.c_sdn;
  note = n.str();
  return out;
}

}  // namespace

VariabilityStudyResult run_variability_study(const VariabilityStudyConfig& c) {
  const auto t0 = std::chrono::steady_clock::now();
  VariabilityStudyResult r;
  if (!c.file.empty()) {
    r.trials = read_trials_csv(c.file);
    // Where a trial of the CSV is: its file (the rows were checked there already).
    check_trials(r.trials, c.angle_tolerance_deg, [&](std::size_t, std::size_t) { return c.file; });
    r.source_note = "recorded trials of " + fs::path(c.file).filename().string();
  } else if (!c.files.empty()) {
    std::map<double, TrialSet> by;
    std::map<double, std::vector<std::size_t>> index;
    for (std::size_t f = 0; f < c.files.size(); ++f) {
      const CsvTable t = read_table_file(c.files[f].file);
      const std::size_t ct = t.column("time"), ca = t.column("alpha"), cb = t.column("beta"), cg = t.column("gamma");
      Trial trial;
      for (std::size_t row = 0; row < t.rows.size(); ++row) {
        const double time = t.number(row, ct);
        if (!trial.t.empty() && !(time > trial.t.back()))
          throw InputError(t.where(row, ct) + ": time does not increase");
        trial.t.push_back(time);
        trial.q.emplace_back(t.number(row, ca), t.number(row, cb), t.number(row, cg));
      }
      if (trial.t.size() < 2) throw InputError(c.files[f].file + ": a trial needs at least 2 samples");
      by[c.files[f].target_angle_deg].push_back(std::move(trial));
      index[c.files[f].target_angle_deg].push_back(f);
    }
    for (auto& [a, s] : by) {
      r.trials.angle_deg.push_back(a);
      r.trials.sets.push_back(std::move(s));
    }
    check_trials(r.trials, c.angle_tolerance_deg, [&](std::size_t k, std::size_t i) {
      const std::vector<std::size_t>& files = index[r.trials.angle_deg[k]];
      return c.source + ": key 'trials.files[" + std::to_string(files.at(std::min(i, files.size() - 1))) + "]' (" +
             c.files[files.at(std::min(i, files.size() - 1))].file + ")";
    });
    r.source_note = std::to_string(c.files.size()) + " recorded trial files";
  } else {
    r.trials = synthetic_trials(c, r.source_note);
    check_trials(r.trials, 180.0, [&](std::size_t k, std::size_t) {
      return c.pointing + ": target " + std::to_string(r.trials.angle_deg[k]) + " deg";
    });
  }
  std::vector<TrialSummary> summaries;
  summaries.reserve(r.trials.sets.size());
  for (const TrialSet& s : r.trials.sets) summaries.push_back(summarise_trials(s, c.ucm));
  std::vector<TargetTrialsRef> refs;
  for (std::size_t k = 0; k < summaries.size(); ++k) refs.push_back({r.trials.angle_deg[k], &summaries[k]});
  r.analysis = analyse_study_trials(refs, c.ucm);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void write_variability_study(const VariabilityStudyConfig& c, const VariabilityStudyResult& r, const std::string& dir) {
  // The tables of a one-hypothesis study result, named after this study.
  StudyConfig sc;
  sc.name = c.header.name;
  TrialOptions to = c.synthetic;
  to.ucm = c.ucm;
  sc.trials = to;
  StudyResult sr;
  sr.points.resize(1);
  sr.points[0].hypotheses.resize(1);
  sr.points[0].hypotheses[0].name = "trials";
  sr.points[0].hypotheses[0].variability = std::make_shared<const HypothesisVariability>(r.analysis);
  sr.complete = true;
  const std::string csv = variability_csv(sc, sr), end = variability_end_csv(sc, sr);
  nlohmann::json j = variability_json(sc, sr);
  j["study"] = c.header.name;
  j["source"] = r.source_note;
  j["wall_seconds"] = r.seconds;
  j["wristlab_version"] = WRISTLAB_VERSION;
  const std::string json = j.dump(1) + "\n";
  std::ostringstream md;
  md << "# Variability `" << c.header.name << "`\n\n";
  if (!c.header.description.empty()) md << c.header.description << "\n\n";
  md << "Trials: " << r.source_note << ". Config: `" << fs::path(c.source).filename().string()
     << "` (resolved: `config.toml`); wristlab " << WRISTLAB_VERSION << ".\n\n";
  std::string section = variability_markdown(sc, sr);
  // The study's first paragraph speaks of its noise; recorded trials have none of it.
  if (!c.pointing.empty()) md << section;
  else md << section.substr(section.find("\n\n", section.find("\n\n") + 2) + 2);
  const std::string toml = c.resolved_toml();
  const std::string report = md.str();
  const std::string html = c.html ? report_html(report, variability_figures(sc, sr)) : std::string();
  const fs::path d(dir);
  fs::create_directories(d);
  for (const auto& [name, text] : {std::pair<const char*, const std::string*>{"variability.csv", &csv},
                                   {"variability-end.csv", &end}, {"summary.json", &json}, {"config.toml", &toml}})
    write_file_atomically((d / name).string(), [&](std::ostream& os) { os << *text; });
  write_file_atomically((d / "report.md").string(), [&](std::ostream& os) { os << report; });
  if (c.html) write_file_atomically((d / kReportHtmlFile).string(), [&](std::ostream& os) { os << html; });
}

}  // namespace wristlab
