#pragma once
/// \file model/static_stability.hpp
/// Whether a rest posture is a stable equilibrium of the passive model: a posture q0 held by a
/// constant torque is stable when the stiffness at rest Kt (model/linearization.hpp:
/// K + K_o + dg/dq at q0) is positive definite, marginal when its smallest eigenvalue is near
/// zero, and falls away along that eigenvalue's eigenvector when it is negative. Used by the
/// study (a start or final posture that is not stable) and by the analyses at rest (modes,
/// frequency response, tremor), docs/model.md#static-stability.

#include <Eigen/Core>
#include <string>

#include "wristlab/model/linearization.hpp"

namespace wristlab {

/// The static stability of a rest posture.
struct StaticStability {
  Eigen::Vector3d posture = Eigen::Vector3d::Zero();  ///< q0 [rad]
  /// The smallest eigenvalue of Kt's symmetric part (Kt itself when the elastic torque has a
  /// potential): the stiffness along the softest direction [N m/rad].
  double min_stiffness_nm_per_rad = 0.0;
  /// Its unit eigenvector in joint space (alpha, beta, gamma), largest component positive.
  Eigen::Vector3d softest_direction = Eigen::Vector3d::Zero();
  /// The equilibrium is stable (Kt positive definite).
  bool stable() const { return min_stiffness_nm_per_rad > 0.0; }
};

/// The static stability of the linearised model's rest posture.
StaticStability static_stability(const LinearizedModel& lin);

/// The stiffness along the curve of postures that keep the pointing direction of lin.posture:
/// t^T Kt t for the unit tangent t of that curve (the null vector of dp/dq) [N m/rad]. At a
/// posture held by its static torque it is the second derivative of the potential along the
/// curve per radian of posture, so a posture can be stable along the curve (a subject who keeps
/// the pointing direction) while Kt is not positive definite.
double stiffness_along_pointing_curve(const LinearizedModel& lin);

/// "the rest posture (a, b, g) deg is not a stable equilibrium: the smallest eigenvalue of
/// Kt = K + K_o + dg/dq is x N m/rad, along (..)" and the like: the eigenvalue, the posture and
/// the softest direction, for errors and reasons.
std::string describe_static_stability(const StaticStability& s);

}  // namespace wristlab
