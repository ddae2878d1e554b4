#include "wristlab/recordings/torque_report.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/html_report.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/share_dir.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/study/experiment.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

nlohmann::json stats_json(const Descriptive& d) {
  return {{"n", d.n}, {"mean", d.mean}, {"sd", d.sd}, {"se", d.se},
          {"ci95_low", d.ci95_low}, {"ci95_high", d.ci95_high}};
}

nlohmann::json group_json(const MovementGroup& g) {
  nlohmann::json j;
  j["count"] = g.count;
  for (int e = 0; e < 4; ++e) j["elements"][element_name(e)] = stats_json(g.elements[static_cast<std::size_t>(e)]);
  for (int k = 0; k < kRatioCount; ++k) j["ratios"][ratio_name(k)] = stats_json(g.ratios[static_cast<std::size_t>(k)]);
  for (int a = 0; a < kApproximationCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    j["approximations"][approximation_name(a)] = {{"mean_error_pct", stats_json(g.mean_error_pct[i])},
                                                  {"max_error_pct", stats_json(g.max_error_pct[i])}};
  }
  return j;
}

nlohmann::json anova_json(const MixedAnovaResult& r) {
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
}

nlohmann::json ordering_json(const OrderingTest& t) {
  nlohmann::json out = anova_json(t.anova);
  out["levels"] = t.levels;
  out["pairwise"] = nlohmann::json::array();
  for (const PairwiseTest& p : t.pairwise) {
    nlohmann::json pj = anova_json(p.anova);
    pj["greater"] = p.greater;
    pj["smaller"] = p.smaller;
    pj["mean_difference"] = p.mean_difference;
    pj["holds"] = p.holds;
    out["pairwise"].push_back(pj);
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

// The key of an approximation in data/thesis-chapter2.toml: its name in snake_case.
std::string approximation_key(int a) {
  std::string k = approximation_name(a);
  for (char& ch : k)
    if (ch == '-') ch = '_';
  return k;
}

}  // namespace

nlohmann::json torque_summary_json(const TorqueStudyConfig& c, const TorqueStudyResult& r) {
  const TorqueSummary& s = r.summary;
  nlohmann::json j;
  j["movement_count"] = s.movement_count;
  // The shape the issue names: elements -> mean, ratios -> {mean, sd}, approximations ->
  // {mean_error_pct, max_error_pct} (means over movements of each movement's mean and max).
  for (int e = 0; e < 4; ++e) j["elements"][element_name(e)] = s.all.elements[static_cast<std::size_t>(e)].mean;
  for (int k = 0; k < kRatioCount; ++k) {
    const Descriptive& d = s.all.ratios[static_cast<std::size_t>(k)];
    j["ratios"][ratio_name(k)] = {{"mean", d.mean}, {"sd", d.sd}};
  }
  for (int a = 0; a < kApproximationCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    j["approximations"][approximation_name(a)] = {{"mean_error_pct", s.all.mean_error_pct[i].mean},
                                                  {"max_error_pct", s.all.max_error_pct[i].mean},
                                                  {"largest_max_error_pct", s.largest_max_error_pct[i]}};
  }
  j["categories"]["all"] = group_json(s.all);
  for (const auto& [name, g] : s.categories) j["categories"][name] = group_json(g);
  for (const auto& [name, g] : s.speeds) j["speeds"][name] = group_json(g);
  j["durations"] = nlohmann::json::array();
  for (const DurationBin& b : s.durations) {
    nlohmann::json bj = group_json(b.movements);
    bj["from_s"] = b.from_s;
    bj["to_s"] = b.to_s;
    j["durations"].push_back(bj);
  }
  j["fast_movements"] = {{"duration_below_s", s.fast.duration_below_s},
                         {"count", s.fast.count},
                         {"inertia_share_pct", {{"mean", s.fast.inertia_mean_pct}, {"max", s.fast.inertia_max_pct}}},
                         {"damping_share_pct", {{"mean", s.fast.damping_mean_pct}, {"max", s.fast.damping_max_pct}}}};
  j["anova"]["elements"] = ordering_json(s.element_order);
  j["anova"]["ratios"] = ordering_json(s.ratio_order);
  if (s.element_order_pure_ps) j["anova"]["elements_pure_ps"] = ordering_json(*s.element_order_pure_ps);
  j["study"] = c.header.name;
  j["version"] = WRISTLAB_VERSION;
  j["config"] = fs::path(c.source).filename().string();
  j["synthetic"] = c.synthetic;
  j["signal"] = nlohmann::json::parse(json_text(options_table(c.signal)));
  if (c.synthetic) j["protocol"] = nlohmann::json::parse(json_text(options_table(c.protocol)));
  nlohmann::json subjects = nlohmann::json::array();
  for (const SubjectSpec& sub : c.subjects)
    subjects.push_back({{"name", sub.name}, {"sex", sub.sex}, {"parameters_source", sub.parameters_source},
                        {"parameters", describe_parameters(sub.parameters)}});
  j["subjects"] = subjects;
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

std::string torque_report_markdown(const TorqueStudyConfig& c, const TorqueStudyResult& result) {
  const TorqueSummary& s = result.summary;
  const ThesisReference thesis = load_thesis_reference(share_dir() + "/data/thesis-chapter2.toml");
  const auto number = [&](const std::string& key) {
    const auto it = thesis.numbers.find(key);
    if (it == thesis.numbers.end()) throw InputError(thesis.source + ": missing number '" + key + "'");
    return it->second;
  };
  const auto note = [&](const std::string& key) {
    number(key);
    return thesis.number_notes.at(key);
  };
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
  auto orderings = [&](const OrderingTest& t) {
    for (const PairwiseTest& pw : t.pairwise)
      r << " " << pw.greater << ">" << pw.smaller << " " << (pw.holds ? "holds" : "FAILS")
        << (pw.anova.ok ? " (p = " + f(pw.anova.fixed.p) + ")" : "") << ";";
  };
  r << "# " << c.header.name << ": torques of wrist and forearm movements (Chapter 2)\n\n";
  r << "Config `" << fs::path(c.source).filename().string() << "`, wristlab " << WRISTLAB_VERSION << ", "
    << s.movement_count << " movements of " << c.subjects.size() << " subjects"
    << (c.synthetic ? " (synthetic protocol; see docs/validation-torques.md)" : "") << ".\n\n";
  r << "## Mean torque-vector magnitude per element (Eq. 2-3) [N m]\n\n"
    << "| element | this study (mean +- SD) | thesis |\n|---|---|---|\n";
  for (int e = 3; e >= 0; --e) {
    const Descriptive& st = s.all.elements[static_cast<std::size_t>(e)];
    r << "| " << element_name(e) << " | " << f(st.mean, "%.4f") << " +- " << f(st.sd, "%.4f") << " | "
      << note(std::string("element_rank_") + element_name(e)) << " |\n";
  }
  r << "\nOrdering gravity > stiffness > damping > inertia (thesis: all pairwise p < 0.0001):";
  orderings(s.element_order);
  r << "\n\nFastest movements (< 250 ms, " << s.fast.count << "): inertia share of the summed element torques max "
    << f(s.fast.inertia_max_pct, "%.1f") << " % (thesis at most ~15 %), damping max "
    << f(s.fast.damping_max_pct, "%.1f") << " % (thesis ~25 %).\n\n";
  r << "## Interaction-to-main torque ratios (Eq. 2-4, 2-5) [%]\n\n"
    << "| ratio | this study (mean +- SD) | thesis |\n|---|---|---|\n";
  for (int k = 0; k < kRatioCount; ++k) {
    const Descriptive& st = s.all.ratios[static_cast<std::size_t>(k)];
    const std::string key = std::string("ratio_") + ratio_name(k);
    r << "| " << (k ? "R_" : "R ") << (k ? ratio_name(k) : "(all)") << " | " << pct(st.mean) << " +- " << pct(st.sd)
      << " | " << f(number(key + "_mean_pct"), "%g") << " +- " << f(number(key + "_sd_pct"), "%g") << " |\n";
  }
  r << "\nOrdering R_stiffness > R_damping > R_inertia (thesis p < 0.001):";
  orderings(s.ratio_order);
  r << "\n\n## Approximation errors [% of the movement's peak torque]\n\n"
    << "| approximation | mean error (this / thesis) | max error (this / thesis) | largest max |\n|---|---|---|---|\n";
  for (int a = 0; a < kApproximationCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const std::string key = approximation_key(a);
    r << "| " << a + 1 << ". " << approximation_name(a) << " | " << f(s.all.mean_error_pct[i].mean) << " / "
      << f(number(key + "_mean_error_pct"), "%g") << " | " << f(s.all.max_error_pct[i].mean) << " / "
      << f(number(key + "_max_error_pct"), "%g") << " | " << f(s.largest_max_error_pct[i]) << " |\n";
  }
  r << "\nMean and max error: means over movements of each movement's time-averaged and largest "
       "error.\n\n## By target category (Figure 2-3) [N m]\n\n"
    << "| category | n | inertia | damping | stiffness | gravity | R [%] |\n|---|---|---|---|---|---|---|\n";
  std::map<std::string, const MovementGroup*> categories{{"all", &s.all}};  // in the order of summary.json
  for (const auto& [name, g] : s.categories) categories[name] = &g;
  for (const auto& [name, g] : categories) {
    r << "| " << name << " | " << g->count;
    for (std::size_t e = 0; e < 4; ++e) r << " | " << f(g->elements[e].mean, "%.4f");
    r << " | " << pct(g->ratios[kRatioAll].mean) << " |\n";
  }
  if (!s.speeds.empty()) {
    r << "\n## By session\n\n| speed | n | mean duration [s] | no-velocity | linearized | decoupled (mean error %) |\n|---|---|---|---|---|---|\n";
    for (const auto& [name, g] : s.speeds) {
      r << "| " << name << " | " << g.count << " | - ";
      for (std::size_t a = 0; a < kApproximationCount; ++a) r << " | " << f(g.mean_error_pct[a].mean);
      r << " |\n";
    }
  }
  r << "\nPlots: fig2-2-elements.png, fig2-3-categories.png, fig2-4-ratios.png, "
       "fig2-5-approximations.png (scripts/plot_torques.py).\n";
  return r.str();
}

std::vector<ReportFigure> torque_report_figures(const TorqueStudyResult& r) {
  const TorqueSummary& s = r.summary;
  ReportFigure f;
  f.section = "Mean torque-vector magnitude";
  f.plot.title = "Element torques against movement duration (Figure 2-2)";
  f.plot.x_label = "movement duration [s] (bins of 0.1 s)";
  f.plot.y_label = "mean torque-vector magnitude [N m]";
  for (int e = 3; e >= 0; --e) {
    PlotSeries line{element_name(e), {}, {}, PlotSeries::Style::kLine};
    for (const DurationBin& b : s.durations)
      if (b.movements.count > 0) {
        line.x.push_back(0.5 * (b.from_s + b.to_s));
        line.y.push_back(b.movements.elements[static_cast<std::size_t>(e)].mean);
      }
    f.plot.series.push_back(std::move(line));
  }
  f.caption = "Each element's mean Eq. 2-3 magnitude over the movements of each duration bin (summary.json's "
              "`durations`).";
  if (f.plot.series.empty() || f.plot.series.front().x.empty()) return {};
  return {f};
}

void write_torque_study(const TorqueStudyConfig& c, const TorqueStudyResult& r, const std::string& dir) {
  const fs::path d(dir);
  // Everything is formatted before the first file is replaced.
  std::ostringstream csv;
  write_movements_csv(csv, r.movements);
  const std::string json = torque_summary_json(c, r).dump(2) + "\n";
  const std::string report = torque_report_markdown(c, r);
  const std::string config = c.resolved_toml();
  const std::string html = c.html ? report_html(report, torque_report_figures(r)) : std::string();
  write_file_atomically((d / "movements.csv").string(), [&](std::ostream& o) { o << csv.str(); });
  write_file_atomically((d / "summary.json").string(), [&](std::ostream& o) { o << json; });
  write_file_atomically((d / "report.md").string(), [&](std::ostream& o) { o << report; });
  write_file_atomically((d / "config.toml").string(), [&](std::ostream& o) { o << config; });
  if (c.html) write_file_atomically((d / kReportHtmlFile).string(), [&](std::ostream& o) { o << html; });
}

}  // namespace wristlab
