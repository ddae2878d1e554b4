#pragma once
/// \file study/prediction_checks.hpp
/// When a study's prediction stops meaning anything (the [checks] table; docs/study.md, "Checks"):
/// the start posture (neutral) must be a stable equilibrium of the passive model at its sweep
/// point, or every prediction there is failed; a final posture that is not stable, or only
/// marginally (model/static_stability.hpp), and a final pointing direction that misses the
/// target by more than a set angle make a prediction a warning, with the reason. The numbers of
/// the prediction are kept either way.

#include <string>

#include "wristlab/common/options.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/static_stability.hpp"
#include "wristlab/study/hypothesis.hpp"

namespace wristlab {

/// The [checks] table of a study.
struct PredictionCheckOptions {
  /// Twice the thesis's target radius (1.5 deg, Section 3.2.2) and above the largest miss of the
  /// interaction hypothesis for the mean subject (2.7 deg): a posture farther off does not point
  /// at the target [deg].
  double max_pointing_error_deg = 3.0;
  /// About twice what the rounding of Table 2-3 (stiffnesses to 3 significant digits, m and l)
  /// can move an eigenvalue of Kt (Weyl's bound, 5.6e-3 N m/rad): a smallest eigenvalue below it
  /// cannot be told from zero with the thesis's parameters [N m/rad].
  double min_static_stiffness_nm_per_rad = 0.01;
  /// The sine fit and the peak |Delta-PS| include the targets whose status is warning.
  bool fit_warnings = true;

  template <class Fields>
  void fields(Fields& f) {
    f("max_pointing_error_deg", max_pointing_error_deg, Range{0.0, 180.0}, "deg",
      "a prediction that misses its target by more is a warning");
    f("min_static_stiffness_nm_per_rad", min_static_stiffness_nm_per_rad, Range{0.0, 1e6}, "N m/rad",
      "a start posture below it makes a sweep point's predictions warnings, a final posture below it the prediction "
      "(smallest eigenvalue of Kt = K + K_o + dg/dq; a start posture at or below 0 fails the sweep point)");
    f("fit_warnings", fit_warnings,
      "the sine fit and the peak |dPS| include targets whose status is warning (false: ok targets only)");
  }
};

/// Diagnostics keys the checks add to a prediction.
inline constexpr const char* kFinalStiffnessKey = "static_stiffness_min_nm_per_rad";
inline constexpr const char* kAlongCurveStiffnessKey = "static_stiffness_along_curve_nm_per_rad";

/// The static stability of a study's start posture (neutral) for a model.
StaticStability start_posture_stability(const DynamicsModel& model);

/// Checks a prediction of a sweep point whose model is `model` and whose start posture has
/// `start` (start_posture_stability()): adds the final posture's smallest stiffness and its
/// stiffness along the pointing curve to the diagnostics, and makes the status failed (an
/// unstable start) or warning (a marginal start, a final posture below the threshold, a
/// pointing miss above max_pointing_error_deg), each with its reason appended to any the
/// hypothesis gave. A prediction that failed already is left as it is.
void check_prediction(Prediction& prediction, const DynamicsModel& model, const StaticStability& start,
                      const PredictionCheckOptions& options);

}  // namespace wristlab
