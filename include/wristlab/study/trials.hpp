#pragma once
/// \file study/trials.hpp
/// Repeated noisy movements per target in a redundancy study ([trials], docs/variability.md).
///
/// With [trials] count = N > 0, every work item (sweep point x hypothesis x target) gets N
/// trials to its target, seeded from the item's index, so that any split of the items over
/// threads, worker processes or MPI ranks gives the same trial sets:
///   1. The runner asks the hypothesis for its prediction with PredictionRequest::trials set
///      (a TrialRequest: the count, this item's seed, the noise, the integrator settings).
///   2. A hypothesis that makes its own trials (a closed-loop controller) returns them in
///      Prediction::trials: N trials, each from rest at neutral to its own end, trial k drawing
///      its noise from TrialRequest::trial_seed(k).
///   3. Otherwise the runner makes open-loop trials (open_loop_trials()): the planned torque of
///      Prediction::movement (or, for a hypothesis that predicts a final posture only, of the
///      minimum-jerk movement of duration_s to it), plus the motor noise, integrated forward by
///      CVODE from rest at neutral without any correction.
///   4. The trials are reduced to the item's TrialSummary (Prediction::variability: the UCM
///      sums of squares at normalised time and the final postures), which travels with the
///      prediction through journals, workers and ranks; the trials themselves are dropped.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/model/motor_noise.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/study/predicted_movement.hpp"
#include "wristlab/variability/trial_set.hpp"
#include "wristlab/variability/ucm.hpp"

namespace wristlab {

/// The trial integrator's defaults: Adams with the model's exact Newton matrix (the noisy torque
/// is a function of time alone), relative tolerance 1e-5, absolute 1e-9, samples every 5 ms (101
/// over a 0.5 s movement).
SimulatorOptions default_trial_simulator();

/// The [trials] table of a study.
struct TrialOptions {
  int count = 0;            ///< trials per target; 0: none (no variability analysis); 1 is refused
  std::uint64_t seed = 1;   ///< every trial set and bootstrap follows from it
  MotorNoise noise;         ///< c_sdn, sigma_nm, noise_dt_s
  /// Duration of the minimum-jerk movement to the predicted posture of a hypothesis that
  /// predicts a final posture only [s]; Section 3.2.2: 0.5 s.
  double duration_s = 0.5;
  UcmOptions ucm;           ///< points, ddof, bootstrap, confidence (its seed: derived from `seed`)
  SimulatorOptions simulator = default_trial_simulator();

  template <class Fields>
  void fields(Fields& f) {
    f("count", count, Range{0, 100000}, "", "trials per target (0: none; at least 2 otherwise)");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "every trial set and bootstrap follows from it");
    f("", noise, "");
    f("duration_s", duration_s, Range{1e-3, 100.0}, "s",
      "minimum-jerk movement to the posture of a hypothesis that predicts a final posture only");
    f("points", ucm.points, Range{2, 100000}, "", "samples of normalised time [0, 1] of the UCM analysis");
    f("ddof", ucm.ddof, Range{0, 1}, "", "0: variances divide by N; 1: by N - 1");
    f("bootstrap", ucm.bootstrap, Range{0, 1000000}, "", "bootstrap resamples for the CI of dV at the end (0: none)");
    f("confidence", ucm.confidence, Range{0.5, 0.999}, "", "level of the bootstrap percentile CI");
    f("", simulator, "");
  }
  /// "" when valid, else what is wrong.
  std::string validate() const;
  /// The UCM options with the bootstrap's seed derived from `seed`.
  UcmOptions ucm_options() const;
};

/// What the study asks of a hypothesis's trials for one item.
struct TrialRequest {
  int count = 0;            ///< trials to make
  std::uint64_t seed = 0;   ///< this item's seed: derive_seed(TrialOptions::seed, item index)
  MotorNoise noise;
  double duration_s = 0.5;  ///< see TrialOptions::duration_s
  SimulatorOptions simulator = default_trial_simulator();
  /// The seed of trial k's noise.
  std::uint64_t trial_seed(int k) const;
};

/// The request of work item `item` under `options`.
TrialRequest trial_request(const TrialOptions& options, std::size_t item);

/// The open-loop trials of a planned movement (from rest at movement.q[0] to its last time):
/// its torques plus the request's noise, no correction. Trials whose integration fails are left
/// out and counted in `failed` (when given).
TrialSet open_loop_trials(const Parameters& p, const PredictedMovement& movement, const TrialRequest& request,
                          int* failed = nullptr);

/// What a work item keeps of its trials: enough for the per-target, pooled and bootstrap analyses.
struct TrialSummary {
  int trials = 0;                       ///< trials analysed
  int failed = 0;                       ///< trials whose integration failed (left out)
  std::vector<UcmSums> series;          ///< UCM sums at each normalised time (TrialOptions points)
  std::vector<Eigen::Vector3d> finals;  ///< every trial's final posture [rad]
};

/// The summary of a trial set (at least 2 trials; throws InputError otherwise).
TrialSummary summarise_trials(const TrialSet& trials, const UcmOptions& ucm);

/// One target's trial summary, for the analysis of a hypothesis's targets.
struct TargetTrialsRef {
  double angle_deg = 0.0;
  const TrialSummary* trials = nullptr;
};

/// The UCM analysis of a hypothesis's targets at one sweep point.
struct HypothesisVariability {
  std::vector<double> angle_deg;   ///< the targets with trials
  std::vector<TargetUcm> targets;  ///< per target: sums at normalised time, at the end, CI of dV
  PooledUcm pooled;                ///< over those targets
};

/// The per-target (bootstrap stream: the target's position in `targets`) and pooled analyses.
HypothesisVariability analyse_study_trials(const std::vector<TargetTrialsRef>& targets, const UcmOptions& ucm);

}  // namespace wristlab
