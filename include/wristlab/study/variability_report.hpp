#pragma once
/// \file study/variability_report.hpp
/// The outputs of a study's trials ([trials]; study/trials.hpp): the UCM analysis per
/// hypothesis, target and normalised time, at the movement's end per target and pooled over
/// targets (variability.csv, variability-end.csv, summary.json's "variability", the report's
/// variability section). Variances in rad^2.

#include <nlohmann/json.hpp>
#include <string>

#include "wristlab/study/runner.hpp"

namespace wristlab {

/// Header of variability.csv: one row per (point, hypothesis, target or pooled, normalised time).
inline constexpr const char* kVariabilityColumns =
    "point,hypothesis,target_angle_deg,time,trials,v_ucm,v_ort,v_tot,dv,dvz";
/// Header of variability-end.csv: one row per (point, hypothesis, target or pooled), at the end.
inline constexpr const char* kVariabilityEndColumns =
    "point,hypothesis,target_angle_deg,trials,v_ucm,v_ort,v_tot,dv,dvz,dv_ci_low,dv_ci_high";

/// variability.csv (pooled rows have target_angle_deg "pooled"); header only without trials.
std::string variability_csv(const StudyConfig& config, const StudyResult& result);
/// variability-end.csv.
std::string variability_end_csv(const StudyConfig& config, const StudyResult& result);
/// summary.json's "variability": per point and hypothesis the pooled values at the end with the
/// CI of dV, dV at the end per target, and the pooled values at every normalised time.
nlohmann::json variability_json(const StudyConfig& config, const StudyResult& result);
/// The report's variability section ("" without trials).
std::string variability_markdown(const StudyConfig& config, const StudyResult& result);

}  // namespace wristlab
