#pragma once
/// \file model/frequency_response.hpp
/// Frequency response of the model linearised at rest (tremor propagation): from a sinusoidal
/// torque u = Re(U e^{i w t}) at the joints to the joint angles, X = H(w) U with
///
///     H(w) = (Kt - w^2 M + i w B)^-1,
///
/// and to the pointing direction, whose first-order excursion dp/dq H U traces an ellipse.

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "wristlab/model/linearization.hpp"

namespace wristlab {

/// The response at one frequency.
struct FrequencyResponsePoint {
  double frequency_hz = 0.0;
  Eigen::Matrix3cd joint = Eigen::Matrix3cd::Zero();  ///< H(w): angle per torque [rad/(N m)]
  /// Peak angular excursion of the pointing direction from rest over a cycle, per N m of
  /// torque at each joint (column): the ellipse's semi-major axis [rad/(N m)].
  Eigen::Vector3d pointing = Eigen::Vector3d::Zero();
};

/// H(w) at one frequency [Hz]; w = 0 is the static compliance Kt^-1.
Eigen::Matrix3cd joint_receptance(const LinearizedModel& lin, double frequency_hz);

/// The semi-major axis of the ellipse Re(z e^{i theta}) traced by a complex 3-vector:
/// max over theta of |Re(z e^{i theta})|.
double peak_excursion(const Eigen::Vector3cd& z);

/// The response at each frequency [Hz].
std::vector<FrequencyResponsePoint> frequency_response(const LinearizedModel& lin,
                                                       const std::vector<double>& frequencies_hz);

/// `points` frequencies spaced evenly in log between from_hz and to_hz, both included.
/// Throws InputError unless 0 < from_hz < to_hz (finite) and points >= 2.
std::vector<double> log_spaced_frequencies(double from_hz, double to_hz, int points);

}  // namespace wristlab
