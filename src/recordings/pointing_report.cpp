/// \file recordings/pointing_report.cpp
/// The pointing study's outputs, from its typed result.

#include "wristlab/recordings/pointing_report.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/io/atomic_file.hpp"
#include "wristlab/io/share_dir.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/study/experiment.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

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

nlohmann::json fit_statistics_json(const FitStatistics& s) {
  return {{"amplitude_deg", {{"mean", s.amplitude_deg.mean}, {"sd", s.amplitude_deg.sd}}},
          {"frequency_cycles_per_rev", {{"mean", s.frequency_cycles_per_rev.mean}, {"sd", s.frequency_cycles_per_rev.sd}}},
          {"phase_deg", {{"mean", s.phase_deg.mean}, {"sd", s.phase_deg.sd}}}};
}

std::string fit_cells(const SineFit& f) {
  if (!f.ok()) return "| " + std::string(to_string(f.status)) + " | | |";
  return "| " + fixed(f.amplitude, 2) + " | " + fixed(f.frequency, 3) + " | " + fixed(f.phase / kDeg, 0) + " |";
}

}  // namespace

nlohmann::json pointing_summary_json(const PointingStudyConfig& c, const PointingStudyResult& r) {
  nlohmann::json s;
  const PointingAnalysis& a = r.analysis;
  s["study"] = c.header.name;
  s["description"] = c.header.description;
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
  s["mean_of_subject_fits"] = fit_statistics_json(r.subject_fits);
  s["mean_of_subject_fits_without_drift_correction"] = fit_statistics_json(r.subject_fits_uncorrected);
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
  return s;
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

std::string pointing_report_markdown(const PointingStudyConfig& c, const PointingStudyResult& r) {
  const PointingAnalysis& a = r.analysis;
  const PointingReference ref = pointing_reference();
  std::ostringstream o;
  o << "# Pointing experiment: " << c.header.name << "\n\n";
  if (!c.header.description.empty()) o << c.header.description << "\n\n";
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
  const FitStatistics& m = r.subject_fits;
  const FitStatistics& mu = r.subject_fits_uncorrected;
  o << "\n| | A (deg) | B (cyc/rev) | C (deg) |\n|---|---|---|---|\n"
    << "| mean of subject fits | " << fixed(m.amplitude_deg.mean, 2) << " +- " << fixed(m.amplitude_deg.sd, 2)
    << " | " << fixed(m.frequency_cycles_per_rev.mean, 3) << " +- " << fixed(m.frequency_cycles_per_rev.sd, 3)
    << " | " << fixed(m.phase_deg.mean, 0) << " +- " << fixed(m.phase_deg.sd, 0) << " |\n"
    << "| same without drift correction | " << fixed(mu.amplitude_deg.mean, 2) << " | "
    << fixed(mu.frequency_cycles_per_rev.mean, 3) << " | " << fixed(mu.phase_deg.mean, 0) << " |\n"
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

std::vector<ReportFigure> pointing_report_figures(const PointingStudyResult& r) {
  const PointingAnalysis& a = r.analysis;
  ReportFigure f;
  f.section = "Subject fits";
  f.plot.title = "Delta-PS against the drift-corrected target angle";
  f.plot.x_label = "target angle theta [deg]";
  f.plot.y_label = "Delta-PS [deg]";
  f.plot.x_step = 60.0;
  f.plot.series.push_back({"mean over subjects", a.mean.angle_deg, a.mean.mean_deg, PlotSeries::Style::kPoints});
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (const SubjectPointingFit& s : a.fits) {
    if (!s.fit.ok()) continue;
    PlotSeries curve{"fit " + s.subject, {}, {}, PlotSeries::Style::kLine};
    for (int k = 0; k <= 360; k += 3) {
      curve.x.push_back(k);
      curve.y.push_back(s.fit(k * kDeg));
    }
    f.plot.series.push_back(std::move(curve));
  }
  f.caption = "The mean Delta-PS of the subjects at each target angle (mean_curve.csv) and each subject's sine fit "
              "(subject_fits.csv; of Delta-PS less the bias when [analysis] removes it).";
  return {f};
}

void write_pointing_study(const PointingStudyConfig& c, const PointingStudyResult& r, const std::string& dir) {
  const PointingAnalysis& a = r.analysis;
  const auto rows = [](const std::vector<SubjectPointingFit>& fits) {
    std::vector<SubjectFit> out;
    for (const SubjectPointingFit& f : fits)
      if (f.fit.ok()) out.push_back(f.row());
    return out;
  };
  const std::string comment =
      "Sine fits Delta-PS = A sin(B*theta + C) of each subject's outbound movements (Section 3.2.1),\n"
      "study " + c.header.name + ", wristlab " + WRISTLAB_VERSION + "; residual = sum of squared residuals [deg^2].";
  // Everything is formatted before the first file is replaced.
  std::vector<std::pair<const char*, std::string>> files;
  const auto add = [&files](const char* name, const auto& write) {
    std::ostringstream o;
    write(o);
    files.emplace_back(name, o.str());
  };
  add("movements.csv", [&](std::ostream& o) { write_pointing_movements_csv(o, a.movements); });
  add("subject_fits.csv", [&](std::ostream& o) {
    write_subject_fits_csv(o, rows(a.fits), comment + "\ntheta: drift-corrected target angle (Figure 3-2).");
  });
  add("subject_fits_uncorrected.csv", [&](std::ostream& o) {
    write_subject_fits_csv(o, rows(a.fits_uncorrected), comment + "\ntheta: screen angle (no drift correction).");
  });
  add("mean_curve.csv", [&](std::ostream& o) {
    o << "angle_deg,mean_delta_ps_deg,subjects,correction\n";
    for (std::size_t i = 0; i < a.mean.angle_deg.size(); ++i)
      o << format_double(a.mean.angle_deg[i]) << ',' << format_double(a.mean.mean_deg[i]) << ','
        << a.mean.subjects[i] << ",drift\n";
    for (std::size_t i = 0; i < a.mean_uncorrected.angle_deg.size(); ++i)
      o << format_double(a.mean_uncorrected.angle_deg[i]) << ',' << format_double(a.mean_uncorrected.mean_deg[i])
        << ',' << a.mean_uncorrected.subjects[i] << ",none\n";
  });
  add("summary.json", [&](std::ostream& o) { o << pointing_summary_json(c, r).dump(2) << '\n'; });
  const std::string report = pointing_report_markdown(c, r);
  add("report.md", [&](std::ostream& o) { o << report; });
  if (c.html) add(kReportHtmlFile, [&](std::ostream& o) { o << report_html(report, pointing_report_figures(r)); });
  add("config.toml", [&](std::ostream& o) { o << c.resolved_toml(); });
  for (const auto& [name, text] : files)
    write_file_atomically((fs::path(dir) / name).string(), [&](std::ostream& o) { o << text; });
}

}  // namespace wristlab
