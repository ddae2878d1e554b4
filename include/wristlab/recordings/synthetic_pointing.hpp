#pragma once
/// \file recordings/synthetic_pointing.hpp
/// A synthetic stand-in for the pointing experiment of Section 3.2.1 (no recordings ship with
/// the project): the 16-target center-out task of Figure 3-1 at 15 and 22.5 deg, each at a
/// comfortable and a fast speed, with 15 and 10 repetitions per target, sampled at 300 Hz.
///
/// Each subject follows a hypothesis (study/hypothesis.hpp) in its own frame: a movement that starts
/// at the centre with the forearm drifted to PS angle alpha_0 and goes to the screen target at
/// angle phi is the hypothesis's movement to the intrinsic target angle theta = phi + alpha_0
/// (Figure 3-2), i.e. final alpha = alpha_0 + Delta-PS_hyp(theta) + e, e ~ N(0,
/// ps_variability_deg) the movement-to-movement variability, and (beta, gamma) those that put
/// the cursor on the target (Eq. 3-7/3-8) up to a seeded endpoint scatter. This is exact: for
/// beta = gamma = 0 the hand's frame Ry(alpha_0) turns screen angle phi into phi + alpha_0.
/// A recording starts at neutral (the calibration pose), then turns PS to the initial drift.
/// The inbound movement returns the cursor to the centre with PS at the drift of the next
/// onset, alpha_0(t) = d0 + (d1 - d0) t / T + w sin(2 pi t / P + psi): a slow drift, seeded per
/// recording. Paths are minimum jerk in joint space (model/trajectory.hpp) between these postures;
/// sensor noise is white Gaussian on each angle (or on each sensor axis for orientations).
/// Delta-PS_hyp is predicted on prediction_points target angles per radius and interpolated
/// linearly (periodic) in between.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/numerics/sine_fit.hpp"
#include "wristlab/recordings/pointing_analysis.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// Settings of the synthetic experiment; defaults are the ones configs/pointing-experiment.toml uses.
struct SyntheticPointingOptions {
  double sample_rate_hz = 300.0;        ///< Section 3.2.1: about 300 Hz, (0, 10000]
  int target_count = 16;                ///< Figure 3-1: 16 peripheral targets, [3, 360]
  std::vector<double> radii_deg = {15.0, 22.5};  ///< Section 3.2.1's two sessions, each (0, 45]
  std::vector<int> repetitions = {15, 10};       ///< per target and speed, one per radius, >= 1
  double comfortable_duration_s = 0.8;  ///< nominal minimum-jerk duration at comfortable speed [s]
  double fast_duration_s = 0.3;         ///< nominal duration "as fast as possible" [s]
  double duration_jitter = 0.2;         ///< each duration scaled by U(1-j, 1+j), [0, 0.9]
  double still_s = 0.35;                ///< still period before every movement [s], > 0
  double still_jitter = 0.25;           ///< still periods scaled by U(1-j, 1+j), [0, 0.9]
  double ps_variability_deg = 2.0;      ///< SD of the final PS about the prediction [deg], >= 0
                                        ///< (Table 3-1 residuals ~ 2000-5000 deg^2 over ~760 points: 1.6-2.6 deg)
  double endpoint_scatter_deg = 0.3;    ///< SD of the cursor's end point on each screen axis [deg], >= 0
  double drift_start_sd_deg = 8.0;      ///< SD of the PS offset at a recording's start [deg], >= 0
  double drift_sd_deg = 15.0;           ///< SD of the PS change from start to end of a recording [deg], >= 0
  double drift_wobble_deg = 4.0;        ///< amplitude of the slow oscillation of the drift [deg], >= 0
  double drift_period_s = 180.0;        ///< its period [s], > 0
  double noise_deg = 0.1;               ///< SD of white sensor noise per angle [deg], >= 0
                                        ///< (Section 3.2.1: resolution 0.1 deg)
  int prediction_points = 72;           ///< hypothesis predictions per radius, [8, 3600] (Section 3.2.2: 72)
  std::uint64_t seed = 1;               ///< random seed of the whole experiment

  template <class Fields>
  void fields(Fields& f) {
    f("sample_rate_hz", sample_rate_hz, Range{1e-6, 10000.0}, "Hz", "tracker sample rate (Section 3.2.1: about 300 Hz)");
    f("target_count", target_count, Range{3, 360}, "", "peripheral targets (Figure 3-1: 16)");
    f("radii_deg", radii_deg, Range{1e-6, 45.0}, "deg", "target radius of each session (Section 3.2.1: 15, 22.5)");
    f("repetitions", repetitions, Range{1, 1e6}, "", "movements per target and speed, one number per radius");
    f("comfortable_duration_s", comfortable_duration_s, Range{1e-3, 10.0}, "s", "nominal minimum-jerk duration at comfortable speed");
    f("fast_duration_s", fast_duration_s, Range{1e-3, 10.0}, "s", "nominal duration \"as fast as possible\"");
    f("duration_jitter", duration_jitter, Range{0.0, 0.9}, "", "each duration scaled by U(1-j, 1+j)");
    f("still_s", still_s, Range{1e-3, 10.0}, "s", "still period before every movement");
    f("still_jitter", still_jitter, Range{0.0, 0.9}, "", "still periods scaled by U(1-j, 1+j)");
    f("ps_variability_deg", ps_variability_deg, Range{0.0, 30.0}, "deg", "SD of the final PS about the prediction");
    f("endpoint_scatter_deg", endpoint_scatter_deg, Range{0.0, 5.0}, "deg", "SD of the cursor's end point on each screen axis");
    f("drift_start_sd_deg", drift_start_sd_deg, Range{0.0, 45.0}, "deg", "SD of the PS offset at a recording's start");
    f("drift_sd_deg", drift_sd_deg, Range{0.0, 45.0}, "deg", "SD of the PS change from start to end of a recording");
    f("drift_wobble_deg", drift_wobble_deg, Range{0.0, 45.0}, "deg", "amplitude of the slow oscillation of the drift");
    f("drift_period_s", drift_period_s, Range{1e-3, 1e5}, "s", "period of that oscillation");
    f("noise_deg", noise_deg, Range{0.0, 5.0}, "deg", "SD of white sensor noise per angle (Section 3.2.1: resolution 0.1 deg)");
    f("prediction_points", prediction_points, Range{8, 3600}, "", "hypothesis predictions per radius (Section 3.2.2: 72)");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "random seed of the whole experiment");
  }
  /// Empty when valid, else names the option, its value and the rule.
  std::string validate() const;
};

/// A hypothesis's Delta-PS against target angle at one radius, on an even grid from 0.
struct PredictedCurve {
  double radius_deg = 0.0;
  std::vector<double> delta_ps;  ///< [rad] at angles 2 pi k / size()
  SineFit fit;                   ///< of delta_ps [deg] against angle [rad]
  int failed = 0;                ///< predictions with status failed (NumericalError if any)
  /// Periodic linear interpolation at theta [rad] -> [rad].
  double operator()(double theta) const;
};

/// Predicts the curves of one subject at every radius of the options. Throws NumericalError
/// naming the target when a prediction fails.
std::vector<PredictedCurve> predict_curves(const Hypothesis& hypothesis, const Parameters& p,
                                           const SyntheticPointingOptions& options);

/// Ground truth of one outbound movement.
struct SyntheticPointingTruth {
  std::size_t target = 0;          ///< index into the session's targets
  double start_s = 0.0, duration_s = 0.0;
  double drift = 0.0;              ///< PS at the start (alpha_0) [rad]
  double intrinsic_angle = 0.0;    ///< phi + alpha_0, wrapped to [0, 2 pi) [rad]
  double predicted_delta_ps = 0.0; ///< Delta-PS_hyp(intrinsic_angle) [rad]
  double delta_ps = 0.0;           ///< with variability [rad]
};

/// One synthetic recording (one radius at one speed) and its ground truth.
struct SyntheticPointingSession {
  PointingSession session;         ///< label "<radius>deg-<speed>", targets, trials, noisy recording
  std::vector<SyntheticPointingTruth> truth;  ///< outbound movements in time order
  std::array<std::vector<double>, 3> q_true;  ///< noise-free joint angles [rad]
  double radius_deg = 0.0;
};

/// The sessions of one subject: for each radius, comfortable then fast. `seed` varies per
/// subject (synthetic_subject_seed()). Throws InputError for invalid options.
std::vector<SyntheticPointingSession> synthesize_pointing_subject(
    const std::vector<PredictedCurve>& curves, const SyntheticPointingOptions& options,
    std::uint64_t seed);

/// Seed of subject `index` from the experiment's seed (a SplitMix64 step; distinct per index).
std::uint64_t synthetic_subject_seed(std::uint64_t seed, std::size_t index);

/// The 16 (target_count) targets at one radius, labelled "T00".."T15" clockwise from 0 deg.
std::vector<PointingTarget> pointing_task_targets(int count, double radius_deg);

}  // namespace wristlab
