#include "wristlab/study/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/csv.hpp"
#include "wristlab/io/json_writer.hpp"
#include "wristlab/io/mat_file.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/analysis.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/numerics/statistics.hpp"
#include "wristlab/study/path_comparison.hpp"
#include "wristlab/study/variability_report.hpp"

namespace wristlab {
nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  // std::to_chars in fixed format with a precision is printf's %.*f, which is what a stream
  // with std::fixed writes, without a stream and its locale per number.
  char buf[400];  // |v| < 1e308: at most 309 digits before the point
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits).ptr);
}

nlohmann::json point_json(const SweepPoint& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : p.overrides) {
    if (const auto* s = std::get_if<std::string>(&v)) j[k] = *s;
    else j[k] = std::get<double>(v);
  }
  return j;
}

nlohmann::json parameters_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const ParameterField* f : fields_in_use(p)) j[f->name] = f->get(p);
  return j;
}

nlohmann::json stat_json(const FitStatistic& s) { return {{"mean", s.mean}, {"sd", s.sd}}; }

// What report.md says about summary.json: which extent, and how to get the other.
std::string summary_extent(SummaryMode m) {
  const std::string rule = "the default is compact for sweeps of more than " +
                           std::to_string(kCompactSummaryAbovePoints) + " points and full otherwise";
  if (m == SummaryMode::kCompact)
    return "compact (the fits and verdicts of each sweep point, of its targets only those not ok; "
           "predictions.csv has every target; " + rule + "); `[output] summary = \"full\"` writes every target";
  return "full (every target of every sweep point; " + rule +
         "); `[output] summary = \"compact\"` leaves the targets that are ok out";
}

std::string thesis_value(const std::optional<double>& v, int digits) {
  return v ? fixed(*v, digits) : "";
}

// The targets in the fit and the peak |dPS|: the usable ones, without the warned ones when the
// fit leaves them out.
int fitted_targets(const HypothesisResult& h, const PredictionCheckOptions& checks) {
  return h.usable_targets - (checks.fit_warnings ? 0 : h.warning_targets);
}

// What the verdict table says beside a fit over warned targets, or over fewer targets.
std::string fit_note(const HypothesisResult& h, const PredictionCheckOptions& checks) {
  if (h.warning_targets == 0) return {};
  if (checks.fit_warnings) return "fit over " + std::to_string(h.fitted_warning_targets) + " warned targets";
  return "fit without " + std::to_string(h.warning_targets) + " warned targets";
}

// " [3 warned, 72 failed]" for the sweep table; "" when every target is ok.
std::string status_counts(const HypothesisResult& h) {
  if (h.warning_targets == 0 && h.failed_targets == 0) return {};
  std::string out = " [";
  if (h.warning_targets) out += std::to_string(h.warning_targets) + " warned";
  if (h.warning_targets && h.failed_targets) out += ", ";
  if (h.failed_targets) out += std::to_string(h.failed_targets) + " failed";
  return out + "]";
}

// "- `name` <verb> first at target 5.0 deg: reason" for the first target of a status.
std::string first_not_ok(const HypothesisResult& h, PredictionStatus status, const char* verb) {
  for (const TargetResult& t : h.targets)
    if (t.prediction.status == status)
      return "- `" + h.name + "` " + verb + " first at target " + fixed(t.target.angle_deg, 1) +
             " deg: " + t.prediction.reason;
  return {};
}

}  // namespace

std::string predictions_csv(const StudyConfig& c, const StudyResult& r) {
  std::string out = kPredictionColumns;
  out += '\n';
  out.reserve(out.size() + 200 * study_items(c));  // a row is about 170 characters
  for (std::size_t p = 0; p < r.points.size(); ++p) {
    const std::string point = std::to_string(p) + ',';
    for (const HypothesisResult& h : r.points[p].hypotheses) {
      const std::string name = csv_field(h.name) + ',';
      for (const TargetResult& t : h.targets) {
        const Prediction& pr = t.prediction;
        out += point;
        out += name;
        for (const double v : {t.target.angle_deg, pr.delta_ps * kRadToDeg, pr.posture[0] * kRadToDeg,
                               pr.posture[1] * kRadToDeg, pr.posture[2] * kRadToDeg, pr.cost,
                               pr.pointing_error * kRadToDeg}) {
          append_number(out, v);
          out += ',';
        }
        out += to_string(pr.status);
        out += '\n';
      }
    }
  }
  return out;
}

std::string trajectories_csv(const StudyConfig& c, const StudyResult& r) {
  std::string out = kTrajectoryColumns;
  out += '\n';
  if (!r.movements) return out;
  for (const StudyMovement& m : *r.movements) {
    const TargetResult& t = r.points[m.point].hypotheses[m.hypothesis].targets[m.target];
    const std::string head = std::to_string(m.point) + ',' + csv_field(c.hypotheses[m.hypothesis].name) + ',' +
                             to_string(m.movement->path) + ',';
    const PredictedMovement& mv = *m.movement;
    for (std::size_t k = 0; k < mv.t.size(); ++k) {
      out += head;
      const Eigen::Vector2d xy = screen_coordinates(mv.q[k]);
      for (const double v : {t.target.angle_deg, mv.t[k], mv.q[k][0] * kRadToDeg, mv.q[k][1] * kRadToDeg,
                             mv.q[k][2] * kRadToDeg, mv.qd[k][0] * kRadToDeg, mv.qd[k][1] * kRadToDeg,
                             mv.qd[k][2] * kRadToDeg, mv.tau[k][0], mv.tau[k][1], mv.tau[k][2], xy[0], xy[1]}) {
        append_number(out, v);
        out += ',';
      }
      out.back() = '\n';
    }
  }
  return out;
}

namespace {

// summary.json's sweep is written as it goes (JsonWriter); the keys of every object in the
// order a dump of nlohmann's sorted objects gives them, so that the text is that of the tree.

void write_fit(JsonWriter& w, const SineFit& f) {
  w.begin_object()
      .field("amplitude_deg", f.amplitude)
      .field("evaluations", f.evaluations)
      .field("frequency_cycles_per_rev", f.frequency)
      .field("message", f.message)
      .field("offset_deg", f.offset)
      .field("phase_deg", f.phase * kRadToDeg)
      .field("r_squared", f.r_squared)
      .field("rms_residual_deg", f.rms_residual)
      .field("status", to_string(f.status))
      .end_object();
}

void write_target(JsonWriter& w, const TargetResult& t) {
  const Prediction& pr = t.prediction;
  w.begin_object()
      .field("alpha_deg", pr.posture[0] * kRadToDeg)
      .field("angle_deg", t.target.angle_deg)
      .field("beta_deg", pr.posture[1] * kRadToDeg)
      .field("cost", pr.cost)
      .field("delta_ps_deg", pr.delta_ps * kRadToDeg)
      .key("diagnostics")
      .begin_object();
  for (const auto& [k, v] : pr.diagnostics) w.field(k, v);  // a std::map: sorted as nlohmann sorts
  w.end_object()
      .field("gamma_deg", pr.posture[2] * kRadToDeg)
      .field("pointing_error_deg", pr.pointing_error * kRadToDeg)
      .field("reason", pr.reason);
  if (pr.solver)
    w.key("solver")
        .begin_object()
        .field("evaluations", pr.solver->evaluations)
        .field("iterations", pr.solver->iterations)
        .field("message", pr.solver->message)
        .field("status", to_string(pr.solver->status))
        .end_object();
  w.field("status", to_string(pr.status)).end_object();
}

void write_hypothesis(JsonWriter& w, const HypothesisResult& h, SummaryMode mode) {
  w.begin_object().field("failed_targets", h.failed_targets).key("fit");
  write_fit(w, h.fit);
  w.field("fitted_warning_targets", h.fitted_warning_targets)
      .field("name", h.name)
      .field("peak_abs_delta_ps_deg", h.peak_abs_delta_ps_deg)
      .field("pointing_error_max_deg", h.pointing_error_max_deg)
      .field("pointing_error_mean_deg", h.pointing_error_mean_deg);
  if (mode == SummaryMode::kFull) {
    w.key("targets").begin_array();
    for (const TargetResult& t : h.targets) write_target(w, t);
    w.end_array();
  } else {
    // Compact: only the targets that need a reason (failed or warned); predictions.csv has all.
    w.key("targets_not_ok").begin_array();
    for (const TargetResult& t : h.targets)
      if (t.prediction.status != PredictionStatus::kOk) write_target(w, t);
    w.end_array();
  }
  const Verdict& v = h.verdict;
  w.field("usable_targets", h.usable_targets)
      .key("verdict")
      .begin_object()
      .field("amplitude", v.amplitude)
      .field("frequency", v.frequency)
      .field("phase", v.phase)
      .key("reasons")
      .begin_object()
      .field("amplitude", v.amplitude_reason)
      .field("frequency", v.frequency_reason)
      .field("phase", v.phase_reason)
      .end_object()
      .end_object()
      .field("warning_targets", h.warning_targets)
      .end_object();
}

void write_start_posture(JsonWriter& w, const StaticStability& s) {
  w.begin_object().field("min_stiffness_nm_per_rad", s.min_stiffness_nm_per_rad).key("softest_direction").begin_array();
  for (int j = 0; j < 3; ++j) w.value(s.softest_direction[j]);
  w.end_array().field("stable", s.stable()).end_object();
}

void write_sweep(JsonWriter& w, const StudyConfig& c, const StudyResult& r) {
  w.begin_array();
  for (std::size_t p = 0; p < r.points.size(); ++p) {
    w.begin_object().key("hypotheses").begin_array();
    for (const HypothesisResult& h : r.points[p].hypotheses) write_hypothesis(w, h, c.summary);
    w.end_array()
        .field("label", c.sweep[p].label())
        .field("parameters", parameters_json(c.sweep[p].parameters))
        .field("point", point_json(c.sweep[p]))
        .key("start_posture");
    write_start_posture(w, r.points[p].start);
    w.end_object();
  }
  w.end_array();
}

}  // namespace

std::string summary_json_text(const StudyConfig& c, const StudyResult& r) {
  using nlohmann::json;
  // Everything but the sweep is small: a tree, written into the stream at its sorted place.
  json j;
  j["study"] = c.name;
  j["description"] = c.description;
  j["wristlab_version"] = WRISTLAB_VERSION;
  j["config"] = {{"file", c.source}, {"text", c.text}, {"parameters", json::parse(c.parameters_json)}};
  j["targets"] = {{"count", c.targets.count}, {"radius_deg", c.targets.radius_deg}};
  json hyps = json::array();
  for (const HypothesisRun& h : c.hypotheses)
    hyps.push_back({{"name", h.name}, {"description", h.description}, {"options", json::parse(json_text(h.options))}});
  j["hypotheses"] = hyps;
  j["fit_options"] = {{"offset", c.fit.fit_offset},
                      {"min_frequency_cycles_per_rev", c.fit.min_frequency},
                      {"max_frequency_cycles_per_rev", c.fit.max_frequency},
                      {"scan_points", c.fit.scan_points},
                      {"frequency_tolerance_cycles_per_rev", c.fit.frequency_tolerance}};
  j["comparison"] = {{"frequency_sd_factor", c.comparison.frequency_sd_factor},
                     {"amplitude_ratio", c.comparison.amplitude_ratio},
                     {"phase_sd_factor", c.comparison.phase_sd_factor},
                     {"phase_min_r_squared", c.comparison.phase_min_r_squared}};
  json subjects = json::array();
  for (const SubjectFit& s : c.experiment.subjects)
    subjects.push_back({{"subject", s.subject},
                        {"amplitude_deg", s.amplitude_deg},
                        {"frequency_cycles_per_rev", s.frequency_cycles_per_rev},
                        {"phase_deg", s.phase_deg},
                        {"residual", json_number(s.residual)}});
  j["experiment"] = {{"file", c.fits_path},
                     {"subjects", subjects},
                     {"amplitude_deg", stat_json(c.experiment.amplitude_deg)},
                     {"frequency_cycles_per_rev", stat_json(c.experiment.frequency_cycles_per_rev)},
                     {"phase_deg", stat_json(c.experiment.phase_deg)}};
  j["sweep_kind"] = to_string(c.sweep_kind);
  j["sweep_keys"] = c.sweep_keys;
  // A full summary has no "summary" key (as before the compact mode existed).
  if (c.summary == SummaryMode::kCompact) j["summary"] = to_string(c.summary);
  j["sweep"] = nullptr;  // its place; written by write_sweep()

  // How it ran: the only part that depends on the machine and the thread count.
  json per_hyp = json::object();
  for (std::size_t h = 0; h < c.hypotheses.size(); ++h) {
    double s = 0.0;
    for (const PointResult& p : r.points) s += p.hypotheses[h].seconds;
    per_hyp[c.hypotheses[h].name] = s;
  }
  if (r.analyses && r.analyses->sensitivity) j["sensitivity"] = sensitivity_json(c, *r.analyses->sensitivity);
  if (r.analyses && r.analyses->estimate) j["estimate"] = estimate_json(c, *r.analyses->estimate);
  if (c.trials && r.complete) j["variability"] = variability_json(c, r);
  json run = {{"threads", r.threads}, {"wall_seconds", r.wall_seconds}, {"predict_seconds_by_hypothesis", per_hyp}};
  if (r.analyses && r.analyses->estimate) run["estimate_seconds"] = r.analyses->estimate->seconds;
  j["run"] = run;

  std::string text;
  // About 400 bytes a target in a full summary.
  if (c.summary == SummaryMode::kFull) text.reserve(4096 + 400 * study_items(c));
  JsonWriter w(text, 1);
  w.begin_object();
  for (const auto& [key, value] : j.items()) {
    w.key(key);
    if (key == "sweep") write_sweep(w, c, r);
    else w.value(value);
  }
  w.end_object();
  return text;
}

nlohmann::json summary_json(const StudyConfig& c, const StudyResult& r) {
  return nlohmann::json::parse(summary_json_text(c, r));
}

namespace {

// The sampled population's fits: mean +- SD (min - max) over the subjects whose fit is ok.
std::string population_markdown(const StudyConfig& c, const StudyResult& r) {
  std::ostringstream os;
  os << "## The population\n\nOver the " << r.points.size()
     << " sampled subjects whose sine fit is ok: mean +- SD (min - max).\n\n"
     << "| Hypothesis | subjects | peak abs(dPS) [deg] | amplitude A [deg] | frequency [cycles/rev] | phase [deg] |\n"
     << "|---|--:|---|---|---|---|\n";
  const auto cell = [](const std::vector<double>& v, int digits) {
    if (v.empty()) return std::string("-");
    const Descriptive d = describe(v);
    return fixed(d.mean, digits) + " +- " + fixed(d.sd, digits) + " (" +
           fixed(*std::min_element(v.begin(), v.end()), digits) + " - " +
           fixed(*std::max_element(v.begin(), v.end()), digits) + ")";
  };
  for (std::size_t h = 0; h < c.hypotheses.size(); ++h) {
    std::vector<double> peak, amplitude, frequency, phase;
    for (const PointResult& p : r.points) {
      const HypothesisResult& hr = p.hypotheses[h];
      if (!hr.fit.ok() || !fitted_targets(hr, c.checks)) continue;
      peak.push_back(hr.peak_abs_delta_ps_deg);
      amplitude.push_back(hr.fit.amplitude);
      frequency.push_back(hr.fit.frequency);
      phase.push_back(hr.fit.phase * kRadToDeg);
    }
    os << "| `" << c.hypotheses[h].name << "` | " << peak.size() << " | " << cell(peak, 3) << " | "
       << cell(amplitude, 3) << " | " << cell(frequency, 3) << " | " << cell(phase, 1) << " |\n";
  }
  os << "\nPhases as fitted, in [0, 360) deg (not averaged on the circle).\n\n";
  return os.str();
}

}  // namespace

std::string report_markdown(const StudyConfig& c, const StudyResult& r) {
  std::ostringstream os;
  const ExperimentalFits& e = c.experiment;
  const ComparisonOptions& o = c.comparison;
  os << "# Study `" << c.name << "`\n\n";
  if (!c.description.empty()) os << c.description << "\n\n";
  os << "- Config: `" << std::filesystem::path(c.source).filename().string() << "` (resolved: `config.toml`)\n"
     << "- Targets: " << c.targets.count << " at " << fixed(c.targets.radius_deg, 1)
     << " deg from neutral; hypotheses: ";
  for (std::size_t h = 0; h < c.hypotheses.size(); ++h) os << (h ? ", " : "") << '`' << c.hypotheses[h].name << '`';
  os << "\n- Sine fit: dPS = A sin(B theta + C)" << (c.fit.fit_offset ? " + D" : "") << ", B scanned over ["
     << fixed(c.fit.min_frequency, 2) << ", " << fixed(c.fit.max_frequency, 2)
     << "] cycles/rev; amplitude for the verdict is the peak |dPS| (Section 3.2.3)\n"
     << "- summary.json: " << summary_extent(c.summary) << "\n";
  if (r.movements) {
    os << "- trajectories.csv: the movements of ";
    for (std::size_t k = 0; k < c.trajectories.size(); ++k) os << (k ? ", " : "") << '`' << c.trajectories[k] << '`';
    os << " at every usable target";
    if (r.movements_missing) os << " (" << r.movements_missing << " usable targets without one)";
    os << "\n";
  }
  os
     << "- wristlab " << WRISTLAB_VERSION << "\n\n";

  os << "## Experiment\n\n"
     << e.subjects.size() << " subjects (`" << std::filesystem::path(c.fits_path).filename().string()
     << "`): amplitude " << fixed(e.amplitude_deg.mean, 2) << " +- " << fixed(e.amplitude_deg.sd, 2)
     << " deg, frequency " << fixed(e.frequency_cycles_per_rev.mean, 3) << " +- "
     << fixed(e.frequency_cycles_per_rev.sd, 3) << " cycles/rev, phase " << fixed(e.phase_deg.mean, 1)
     << " +- " << fixed(e.phase_deg.sd, 1) << " deg (mean +- SD).\n\n"
     << "Verdict rules (docs/study.md): frequency within " << fixed(o.frequency_sd_factor, 2)
     << " SD of the mean; peak |dPS| within a factor " << fixed(o.amplitude_ratio, 2)
     << " of the mean amplitude; phase within " << fixed(o.phase_sd_factor, 2)
     << " SD of the mean phase, only for a sinusoid (R^2 >= " << fixed(o.phase_min_r_squared, 2)
     << ") whose frequency matches.\n\n";

  // A sensitivity study's perturbed points differ from the base by 1 %: only the base is shown.
  const std::size_t shown = c.sensitivity ? 1 : r.points.size();
  for (std::size_t p = 0; p < shown; ++p) {
    const PointResult& pr = r.points[p];
    os << "## " << (shown > 1 ? "Sweep point " + std::to_string(p) + ": " : "Results: ")
       << c.sweep[p].label() << "\n\n";
    os << "| Hypothesis | A [deg] | B [cycles/rev] | C [deg] | D [deg] | RMS [deg] | R^2 | peak abs dPS [deg] "
          "| thesis A / B / C | pointing error mean / max [deg] | warned | failed |\n"
       << "|---|--:|--:|--:|--:|--:|--:|--:|:-:|--:|--:|--:|\n";
    std::vector<VerdictRow> rows;
    for (const HypothesisResult& h : pr.hypotheses) {
      const ThesisHypothesis* t = nullptr;
      if (c.thesis) {
        const auto it = c.thesis->hypotheses.find(h.name);
        if (it != c.thesis->hypotheses.end()) t = &it->second;
      }
      const bool fitted = h.fit.ok();
      os << "| `" << h.name << "` | " << (fitted ? fixed(h.fit.amplitude, 3) : "-") << " | "
         << (fitted ? fixed(h.fit.frequency, 3) : "-") << " | " << (fitted ? fixed(h.fit.phase * kRadToDeg, 1) : "-")
         << " | " << (fitted ? fixed(h.fit.offset, 3) : "-") << " | " << (fitted ? fixed(h.fit.rms_residual, 3) : "-")
         << " | " << (fitted ? fixed(h.fit.r_squared, 4) : "-") << " | "
         << (fitted_targets(h, c.checks) ? fixed(h.peak_abs_delta_ps_deg, 3) : "-") << " | "
         << (t ? thesis_value(t->amplitude_deg, 1) + " / " + thesis_value(t->frequency_cycles_per_rev, 0) + " / " +
                     thesis_value(t->phase_deg, 0)
               : std::string())
         << " | "
         << (h.usable_targets ? fixed(h.pointing_error_mean_deg, 3) + " / " + fixed(h.pointing_error_max_deg, 3) : "-")
         << " | " << h.warning_targets << " | " << h.failed_targets << " |\n";
      rows.push_back({h.name, h.verdict, t, fit_note(h, c.checks)});
    }
    os << "\nComparison with the experiment (like Table 3-2; X = matches):\n\n" << render_verdict_table(rows) << '\n';
    os << "Reasons:\n\n";
    for (const HypothesisResult& h : pr.hypotheses)
      os << "- `" << h.name << "`: " << h.verdict.frequency_reason << "; " << h.verdict.amplitude_reason << "; "
         << h.verdict.phase_reason << '\n';
    os << '\n';
    if (!pr.start.stable()) os << "Every prediction of this point failed: " << describe_static_stability(pr.start) << ".\n\n";
    for (const HypothesisResult& h : pr.hypotheses) {
      if (h.failed_targets > 0 && pr.start.stable())
        os << first_not_ok(h, PredictionStatus::kFailed, "failed") << " (" << h.failed_targets << " failed in all)\n";
      if (h.warning_targets > 0)
        os << first_not_ok(h, PredictionStatus::kWarning, "warned") << " (" << h.warning_targets << " warned in all; "
           << (c.checks.fit_warnings ? "in" : "not in") << " the fit)\n";
    }
    if (std::any_of(pr.hypotheses.begin(), pr.hypotheses.end(),
                    [&](const HypothesisResult& h) { return h.warning_targets > 0 || (h.failed_targets > 0 && pr.start.stable()); }))
      os << '\n';
  }

  os << path_comparison_markdown(c, r);
  if (r.analyses && r.analyses->sensitivity) os << sensitivity_markdown(c, *r.analyses->sensitivity);
  if (r.analyses && r.analyses->estimate) os << estimate_markdown(c, *r.analyses->estimate);
  os << variability_markdown(c, r);

  if (shown > 1) {
    os << "## Amplitude against the sweep\n\nPeak |dPS| [deg] (sine amplitude A in parentheses):\n\n| Point |";
    for (const HypothesisRun& h : c.hypotheses) os << " `" << h.name << "` |";
    os << "\n|---|";
    for (std::size_t h = 0; h < c.hypotheses.size(); ++h) os << "--:|";
    os << '\n';
    for (std::size_t p = 0; p < r.points.size(); ++p) {
      os << "| " << c.sweep[p].label() << " |";
      for (const HypothesisResult& h : r.points[p].hypotheses)
        os << ' ' << (fitted_targets(h, c.checks) ? fixed(h.peak_abs_delta_ps_deg, 3) : "-") << " ("
           << (h.fit.ok() ? fixed(h.fit.amplitude, 3) : "-")
           << ")" << status_counts(h) << " |";
      os << '\n';
    }
    os << "\nwarned / failed: targets whose prediction is a warning or failed (reasons under each point and in "
          "summary.json).\n\n";
    if (c.sweep_kind == SweepKind::kMonteCarlo) os << population_markdown(c, r);
  }

  if (c.thesis && !c.thesis->numbers.empty()) {
    os << "## Other numbers the thesis reports\n\n" << "From " << c.thesis->citation << ":\n\n";
    for (const auto& [k, v] : c.thesis->numbers)
      os << "- `" << k << "` = " << v << ": " << c.thesis->number_notes.at(k) << '\n';
    os << '\n';
  }
  return os.str();
}

std::vector<ReportFigure> report_figures(const StudyConfig& c, const StudyResult& r) {
  std::vector<ReportFigure> figures;
  // The points report_markdown() shows, each under its own heading.
  const std::size_t shown = c.sensitivity ? 1 : r.points.size();
  const std::size_t drawn = shown > kHtmlFigurePoints ? 1 : shown;
  const ExperimentalFits& e = c.experiment;
  SineFit experiment;
  experiment.amplitude = e.amplitude_deg.mean;
  experiment.frequency = e.frequency_cycles_per_rev.mean;
  experiment.phase = e.phase_deg.mean / kRadToDeg;
  std::vector<double> curve_deg;
  for (int k = 0; k <= 360; k += 2) curve_deg.push_back(k);
  const auto curve = [&](const SineFit& f) {
    std::vector<double> y;
    for (const double t : curve_deg) y.push_back(f(t / kRadToDeg));
    return y;
  };
  for (std::size_t p = 0; p < drawn && p < r.points.size(); ++p) {
    const std::string section = shown > 1 ? "Sweep point " + std::to_string(p) + ":" : "Results:";
    for (const HypothesisResult& h : r.points[p].hypotheses) {
      ReportFigure f;
      f.section = section;
      f.plot.title = h.name + (shown > 1 ? " (point " + std::to_string(p) + ")" : "");
      f.plot.x_label = "target angle theta [deg]";
      f.plot.y_label = "Delta-PS [deg]";
      f.plot.x_step = 60.0;
      PlotSeries points{"prediction", {}, {}, PlotSeries::Style::kPoints};
      for (const TargetResult& t : h.targets)
        if (t.prediction.status != PredictionStatus::kFailed) {
          points.x.push_back(t.target.angle_deg);
          points.y.push_back(t.prediction.delta_ps * kRadToDeg);
        }
      f.plot.series.push_back(points);
      if (h.fit.ok()) f.plot.series.push_back({"its sine fit", curve_deg, curve(h.fit), PlotSeries::Style::kLine});
      f.plot.series.push_back({"experiment (mean fit)", curve_deg, curve(experiment), PlotSeries::Style::kDashed});
      f.caption = "`" + h.name + "`: Delta-PS at the " + std::to_string(points.x.size()) +
                  " usable targets, its sine fit, and the experiment's mean fit A sin(B theta + C) with A = " +
                  fixed(experiment.amplitude, 2) + " deg, B = " + fixed(experiment.frequency, 3) +
                  " cycles/rev, C = " + fixed(e.phase_deg.mean, 1) + " deg.";
      figures.push_back(std::move(f));
    }
  }
  for (ReportFigure& f : variability_figures(c, r)) figures.push_back(std::move(f));
  return figures;
}

void write_study_outputs(const StudyConfig& c, const StudyResult& r, const std::string& dir) {
  // Render everything first, so that an error leaves the folder as it was.
  const std::string csv = predictions_csv(c, r);
  const std::string json = summary_json_text(c, r) + "\n";
  const std::string md = report_markdown(c, r);
  const std::string toml = c.resolved_toml();
  const std::filesystem::path d(dir);
  const std::string* texts[] = {&csv, &json, &md, &toml};
  // The analyses' tables, when the config asks for them.
  std::vector<std::pair<std::string, std::string>> extra;
  if (r.analyses && r.analyses->sensitivity) extra.emplace_back("elasticities.csv", elasticities_csv(*r.analyses->sensitivity));
  if (r.analyses && r.analyses->estimate) extra.emplace_back("estimate.csv", estimate_csv(c, *r.analyses->estimate));
  if (c.trials) {
    extra.emplace_back("variability.csv", variability_csv(c, r));
    extra.emplace_back("variability-end.csv", variability_end_csv(c, r));
  }
  if (c.html) extra.emplace_back(kReportHtmlFile, report_html(md, report_figures(c, r)));
  for (std::size_t k = 0; k < 4; ++k)
    write_file_atomically((d / kStudyOutputFiles[k]).string(), [&](std::ostream& os) { os << *texts[k]; });
  if (r.movements) extra.emplace_back("trajectories.csv", trajectories_csv(c, r));
  for (const auto& [name, text] : extra)
    write_file_atomically((d / name).string(), [&](std::ostream& os) { os << text; });
  // predictions.csv's columns as MATLAB variables (text columns as cellstr, NaN where "nan").
  if (c.mat) {
    std::istringstream in(csv);
    write_mat_summary_table((d / "predictions.mat").string(), read_csv(in, "predictions.csv"));
  }
}

}  // namespace wristlab
