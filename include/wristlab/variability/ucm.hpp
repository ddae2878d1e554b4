#pragma once
/// \file variability/ucm.hpp
/// The uncontrolled-manifold analysis (Scholz & Schoner 1999) of repeated movements to one
/// target: the joint deviations from the mean posture split into the null space of the task
/// Jacobian (the postures that keep the task variable, here the screen point) and its range.
///
/// Task variable: the screen coordinates (x_s, y_s) of Eq. 3-1/3-2 (C = 1) of the pointing
/// direction, J = d(x_s, y_s)/d(alpha, beta, gamma) (2x3) at the mean posture. The split
/// depends on that choice of task variable and of joint coordinates (Sternad et al. 2010).
/// With N trials, deviations d_i = q_i - mean q, the unit null vector e of J and ddof (0 or 1):
///   V_UCM = sum_i (e . d_i)^2 / ((N - ddof) * 1)
///   V_ORT = sum_i |d_i - (e . d_i) e|^2 / ((N - ddof) * 2)
///   V_TOT = sum_i |d_i|^2 / ((N - ddof) * 3)
///   dV = (V_UCM - V_ORT) / V_TOT  in [-1.5, 3],
///   dVz = 0.5 ln((dV + 1.5) / (3 - dV)), computed as 0.5 ln(V_UCM / (2 V_ORT)) (equal, and
///   it cannot leave its domain by rounding: +-inf at the bounds). Where all trials coincide
///   (V_TOT = 0) the V's are 0 and dV, dVz NaN. dVz = 0 at dV = 0.75, not at dV = 0.
/// Pooled over targets: each subspace's sums of squares are added and divided by its dimension
/// times sum_k (N_k - ddof); dV and dVz come from the pooled V's. Angles in radians.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"

namespace wristlab {

/// Options of the UCM analysis.
struct UcmOptions {
  int points = 101;       ///< samples of normalised time [0, 1]; >= 2
  int ddof = 0;           ///< 0: divide by N (the issue's definition); 1: by N - 1
  int bootstrap = 1000;   ///< bootstrap resamples of the trials for the CI of dV at the end; 0: none
  double confidence = 0.95;   ///< two-sided level of the percentile CI
  std::uint64_t seed = 1;     ///< seed of the bootstrap

  template <class Fields>
  void fields(Fields& f) {
    f("points", points, Range{2, 100000}, "", "samples of normalised time [0, 1]");
    f("ddof", ddof, Range{0, 1}, "", "0: variances divide by N; 1: by N - 1");
    f("bootstrap", bootstrap, Range{0, 1000000}, "", "bootstrap resamples for the CI of dV at the end (0: none)");
    f("confidence", confidence, Range{0.5, 0.999}, "", "level of the bootstrap percentile CI");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "seed of the bootstrap");
  }
};

/// The task Jacobian: d(x_s, y_s)/dq of screen_coordinates() at q [1/rad].
Eigen::Matrix<double, 2, 3> screen_jacobian(const Eigen::Vector3d& q);

/// The unit null vector of a 2x3 Jacobian of rank 2 (the normalised cross product of its rows;
/// its sign is arbitrary and does not matter to the analysis).
Eigen::Vector3d null_direction(const Eigen::Matrix<double, 2, 3>& J);

/// The sums of squares of one set of postures and what follows from them.
struct UcmSums {
  double ss_ucm = 0.0;   ///< sum_i (e . d_i)^2 [rad^2]
  double ss_ort = 0.0;   ///< sum_i |d_i - (e . d_i) e|^2 [rad^2]
  double ss_tot = 0.0;   ///< sum_i |d_i|^2 [rad^2]
  double dof = 0.0;      ///< N - ddof (pooled: sum_k (N_k - ddof))
};

/// The variances of the UCM analysis (per degree of freedom of each subspace) [rad^2].
struct UcmValues {
  double v_ucm = 0.0, v_ort = 0.0, v_tot = 0.0;
  double dv = std::numeric_limits<double>::quiet_NaN();
  double dvz = std::numeric_limits<double>::quiet_NaN();
};

/// The V's, dV and dVz of the sums (the file comment's formulas).
UcmValues ucm_values(const UcmSums& s);

/// The sums of squares of postures about their mean, split by the unit null vector `e`.
UcmSums ucm_sums(const std::vector<Eigen::Vector3d>& postures, const Eigen::Vector3d& e, int ddof);
/// The same with e the null vector of screen_jacobian() at the postures' mean.
UcmSums ucm_sums(const std::vector<Eigen::Vector3d>& postures, int ddof);

/// `a` plus `b`: the pooled sums of two targets.
UcmSums operator+(const UcmSums& a, const UcmSums& b);

/// A percentile confidence interval.
struct ConfidenceInterval {
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
};

/// Trials to one target sampled on a common grid of normalised time: samples[i][k] is trial i
/// at time k / (T - 1) [rad].
using NormalisedTrials = std::vector<std::vector<Eigen::Vector3d>>;

/// The UCM analysis of one target's trials.
struct TargetUcm {
  int trials = 0;
  std::vector<double> time;     ///< normalised time of each sample, 0 .. 1
  std::vector<UcmSums> series;  ///< at each time
  UcmSums end;                  ///< of the final postures (equals series.back())
  ConfidenceInterval dv_end_ci; ///< bootstrap CI of dV at the end (NaN without a bootstrap)
};

/// The analysis of `trials` (N >= 2 trials of equal length T >= 2, finite). Throws InputError
/// otherwise. `stream` selects the bootstrap's sub-stream (e.g. the target's index).
TargetUcm analyse_ucm(const NormalisedTrials& trials, const UcmOptions& options, std::uint64_t stream = 0);

/// The pooled analysis of several targets: the sums added per time and at the end; the CI of
/// pooled dV at the end by resampling each target's trials (its final postures) with the seed.
struct PooledUcm {
  std::vector<double> time;
  std::vector<UcmSums> series;
  UcmSums end;
  ConfidenceInterval dv_end_ci;
};
/// `targets` all on one time grid; final postures per target for the bootstrap (empty: none).
PooledUcm pool_ucm(const std::vector<TargetUcm>& targets,
                   const std::vector<std::vector<Eigen::Vector3d>>& final_postures, const UcmOptions& options);

/// The bootstrap CI of dV of one target's final postures (options.bootstrap resamples).
ConfidenceInterval bootstrap_dv(const std::vector<Eigen::Vector3d>& finals, const UcmOptions& options,
                                std::uint64_t stream);

}  // namespace wristlab
