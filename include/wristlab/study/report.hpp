#pragma once
/// \file study/report.hpp
/// The outputs of a study, all computed in memory first and then written atomically into the
/// study's folder: predictions.csv (long form), summary.json (every fit, verdict and target,
/// plus what produced them), report.md (fits and verdicts beside the thesis's numbers) and
/// config.toml (the resolved config). docs/study.md describes each file.

#include <string>
#include <nlohmann/json.hpp>

#include "wristlab/io/html_report.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {

/// A number for JSON: null when it is not finite (JSON has no NaN or infinity).
nlohmann::json json_number(double v);

/// The columns of predictions.csv, in order.
inline constexpr const char* kPredictionColumns =
    "sweep_point,hypothesis,target_angle_deg,delta_ps_deg,alpha_deg,beta_deg,gamma_deg,cost,"
    "pointing_error_deg,status";

/// predictions.csv: one row per (sweep point, hypothesis, target); sweep_point is the index into
/// summary.json's "sweep"; angles in degrees with 17 significant digits; a cost that is not
/// defined is "nan".
std::string predictions_csv(const StudyConfig& config, const StudyResult& result);

/// The columns of trajectories.csv, in order.
inline constexpr const char* kTrajectoryColumns =
    "sweep_point,hypothesis,path,target_angle_deg,time_s,alpha_deg,beta_deg,gamma_deg,"
    "alpha_dot_deg_s,beta_dot_deg_s,gamma_dot_deg_s,tau_alpha_nm,tau_beta_nm,tau_gamma_nm,"
    "screen_x,screen_y";

/// trajectories.csv ([output] trajectories): one row per sample of each predicted movement
/// (result.movements); path is "free" or "minimum_jerk"; (screen_x, screen_y) the pointing
/// direction on the screen (Eq. 3-7/3-8, targets at C = 1, as Target::screen).
std::string trajectories_csv(const StudyConfig& config, const StudyResult& result);

/// summary.json's text (without the final newline), written as it goes rather than built as a
/// tree: {"study", "sweep": [{"point", "parameters", "hypotheses": [{"name", "fit",
/// "peak_abs_delta_ps_deg", "verdict", "targets": [...]}]}], "experiment", "config", "run", ...},
/// laid out as nlohmann's dump(1). With config.summary compact, each hypothesis has
/// "targets_not_ok" (the targets whose status is not ok) instead of "targets", and the top level
/// says "summary": "compact" (docs/study.md). Everything but the "run" object (threads, timing)
/// is independent of the thread count.
std::string summary_json_text(const StudyConfig& config, const StudyResult& result);
/// The same as a tree (parsed from summary_json_text()), for front ends that hand it on.
nlohmann::json summary_json(const StudyConfig& config, const StudyResult& result);

/// report.md: the experiment, the verdict rules, which summary.json was written (full or compact),
/// per sweep point the fits beside the thesis's numbers and a Table 3-2 style table, free paths
/// beside minimum-jerk paths (study/path_comparison.hpp), and for a sweep the amplitudes
/// against the swept keys.
std::string report_markdown(const StudyConfig& config, const StudyResult& result);

/// The sweep points that get figures in report.html: every point shown in report.md up to this
/// many, only the first beyond (a figure per hypothesis and point).
inline constexpr std::size_t kHtmlFigurePoints = 4;

/// report.html's figures: for each hypothesis at each sweep point with figures, its Delta-PS at
/// every usable target and its sine fit against the experiment's fit (the subjects' mean A, B
/// and C), placed in the point's section.
std::vector<ReportFigure> report_figures(const StudyConfig& config, const StudyResult& result);

/// The files write_study_outputs() writes, in order (and report.html after report.md unless
/// [output] html is false).
inline constexpr const char* kStudyOutputFiles[] = {"predictions.csv", "summary.json", "report.md",
                                                    "config.toml"};

/// Renders every output (and trajectories.csv when result.movements is set; report.html, which is
/// report_markdown() rendered by report_html() with report_figures(), unless config.html is
/// false), then writes each atomically into `dir` (created if missing).
void write_study_outputs(const StudyConfig& config, const StudyResult& result, const std::string& dir);

}  // namespace wristlab
