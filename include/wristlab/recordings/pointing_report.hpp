#pragma once
/// \file recordings/pointing_report.hpp
/// The pointing study's outputs in results/<study>/, written from its typed result
/// (recordings/pointing_study.hpp): movements.csv, subject_fits.csv (the columns of
/// table-3-1-experimental-fits.csv, so `wristlab run` can compare predictions with it),
/// subject_fits_uncorrected.csv, mean_curve.csv, summary.json, report.md (the thesis's numbers
/// from data/ beside the study's) and config.toml (every value used).

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wristlab/io/html_report.hpp"
#include "wristlab/recordings/pointing_study.hpp"

namespace wristlab {

/// summary.json: the fits, statistics, dependences, sessions, closed loop (synthetic), the
/// thesis's numbers and the timing.
nlohmann::json pointing_summary_json(const PointingStudyConfig& c, const PointingStudyResult& r);

/// movements.csv: subject, session, speed, radius_deg, target, screen_angle_deg,
/// target_angle_deg (drift-corrected), delta_ps_deg, kept.
void write_pointing_movements_csv(std::ostream& out, const std::vector<PointingMovement>& m);

/// report.md.
std::string pointing_report_markdown(const PointingStudyConfig& c, const PointingStudyResult& r);

/// report.html's figure: the mean curve and each subject's fit, in the subject fits' section.
std::vector<ReportFigure> pointing_report_figures(const PointingStudyResult& r);

/// Writes every output (report.html too, unless c.html is false) into `dir`, each atomically, after every one of them is formatted.
void write_pointing_study(const PointingStudyConfig& c, const PointingStudyResult& r,
                          const std::string& dir);

}  // namespace wristlab
