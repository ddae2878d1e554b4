#pragma once
/// \file model/modes.hpp
/// Modes of the model linearised at rest (model/linearization.hpp): the eigenvalues of the
/// first-order system d/dt (x, x') = A (x, x'), A = [0 1; -M^-1 Kt, -M^-1 B], and the undamped
/// modes of (Kt, M).

#include <Eigen/Core>
#include <complex>
#include <string_view>
#include <vector>

#include "wristlab/model/linearization.hpp"

namespace wristlab {

/// What an eigenvalue of A describes.
enum class ModeKind {
  kUnderdamped,  ///< a complex-conjugate pair (one row for the pair, Im > 0)
  kOverdamped,   ///< a real negative eigenvalue
  kUnstable,     ///< Re > 0: the rest posture is not stable (Kt not positive definite)
};
/// "underdamped", "overdamped", "unstable".
std::string_view to_string(ModeKind k);

/// One mode of the damped system, with the undamped mode it resembles most.
struct Mode {
  ModeKind kind = ModeKind::kUnderdamped;
  std::complex<double> eigenvalue;      ///< lambda [1/s], Im >= 0
  double natural_frequency_hz = 0.0;    ///< |lambda| / 2 pi
  double damping_ratio = 0.0;           ///< -Re(lambda) / |lambda|
  double damped_frequency_hz = 0.0;     ///< |Im lambda| / 2 pi (0 when real)
  double undamped_frequency_hz = 0.0;   ///< sqrt(omega^2) / 2 pi of the matched undamped mode
  Eigen::Vector3d shape = Eigen::Vector3d::Zero();  ///< its M-normalised shape (phi^T M phi = 1)
};

/// The modal analysis of a linearised model.
struct ModalAnalysis {
  std::vector<Mode> modes;              ///< sorted by natural frequency
  Eigen::Vector3d undamped_omega_squared = Eigen::Vector3d::Zero();  ///< of (Kt, M), ascending [1/s^2]
  Eigen::Matrix3d undamped_shapes = Eigen::Matrix3d::Zero();  ///< columns, M-normalised
  double damped_residual = 0.0;    ///< max ||A v - lambda v|| / ||v|| over eigenpairs
  double undamped_residual = 0.0;  ///< max ||Kt phi - omega^2 M phi|| / ||Kt|| over modes
};

/// Modes of the linear model. An undamped mode with omega^2 <= 0 (an unstable posture) has
/// undamped_frequency_hz 0; its damped eigenvalue is reported kUnstable.
ModalAnalysis modal_analysis(const LinearizedModel& lin);

}  // namespace wristlab
