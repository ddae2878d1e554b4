#pragma once
/// \file recordings/torque_report.hpp
/// The Chapter 2 study's outputs, written from its typed result (recordings/torque_study.hpp):
/// movements.csv (a row per movement), summary.json (the aggregates,
/// docs/validation-torques.md), report.md (the thesis's numbers, from data/thesis-chapter2.toml,
/// beside the study's) and config.toml (the resolved config).

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wristlab/io/html_report.hpp"
#include "wristlab/recordings/torque_study.hpp"

namespace wristlab {

/// summary.json: the aggregates with the study's provenance (name, version, config, signal
/// options, protocol, subjects).
nlohmann::json torque_summary_json(const TorqueStudyConfig& c, const TorqueStudyResult& r);

/// movements.csv (one row per movement).
void write_movements_csv(std::ostream& out, const std::vector<MovementRecord>& movements);

/// report.md: the thesis's numbers beside the study's.
std::string torque_report_markdown(const TorqueStudyConfig& c, const TorqueStudyResult& r);

/// report.html's figure: each element's mean magnitude per duration bin (Figure 2-2), in the
/// elements' section; none when no movement was found.
std::vector<ReportFigure> torque_report_figures(const TorqueStudyResult& r);

/// Writes movements.csv, summary.json, report.md, config.toml and (unless c.html is false)
/// report.html into `dir`, each atomically,
/// after every one of them is formatted.
void write_torque_study(const TorqueStudyConfig& c, const TorqueStudyResult& r,
                        const std::string& dir);

}  // namespace wristlab
