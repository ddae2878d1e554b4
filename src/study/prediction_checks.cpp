#include "wristlab/study/prediction_checks.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace wristlab {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void add_reason(Prediction& pr, PredictionStatus status, const std::string& reason) {
  if (status == PredictionStatus::kFailed || pr.status == PredictionStatus::kOk) pr.status = status;
  pr.reason = pr.reason.empty() ? reason : reason + "; " + pr.reason;
}

std::string number(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

StaticStability start_posture_stability(const DynamicsModel& model) {
  return static_stability(linearize_at_rest(model, Eigen::Vector3d::Zero()));
}

void check_prediction(Prediction& pr, const DynamicsModel& model, const StaticStability& start,
                      const PredictionCheckOptions& o) {
  if (pr.status == PredictionStatus::kFailed) return;
  const double threshold = o.min_static_stiffness_nm_per_rad;
  const auto marginal = [&] { return ", marginal (min_static_stiffness_nm_per_rad = " + number(threshold, "%g") + ")"; };
  // Reasons are prepended, so add them from the least to the most important.
  if (pr.pointing_error * kRadToDeg > o.max_pointing_error_deg)
    add_reason(pr, PredictionStatus::kWarning,
               "misses the target by " + number(pr.pointing_error * kRadToDeg, "%.3f") +
                   " deg (max_pointing_error_deg = " + number(o.max_pointing_error_deg, "%g") + ")");
  if (const std::string problem = validate_rest_posture(pr.posture); !problem.empty()) {
    add_reason(pr, PredictionStatus::kWarning, "final posture: " + problem + ", its stability is not checked");
  } else {
    const LinearizedModel lin = linearize_at_rest(model, pr.posture);
    const StaticStability end = static_stability(lin);
    pr.diagnostics[kFinalStiffnessKey] = end.min_stiffness_nm_per_rad;
    pr.diagnostics[kAlongCurveStiffnessKey] = stiffness_along_pointing_curve(lin);
    if (!end.stable() || !(end.min_stiffness_nm_per_rad >= threshold))
      add_reason(pr, PredictionStatus::kWarning,
                 "final posture: " + describe_static_stability(end) + (end.stable() ? marginal() : std::string()));
  }
  if (!start.stable())
    add_reason(pr, PredictionStatus::kFailed, "start posture: " + describe_static_stability(start));
  else if (!(start.min_stiffness_nm_per_rad >= threshold))
    add_reason(pr, PredictionStatus::kWarning,
               "start posture: " + describe_static_stability(start) + marginal());
}

}  // namespace wristlab
