#pragma once
/// \file model/linearization.hpp
/// The model linearised about a rest posture q0 held by its static torque (Eq. 3-6):
///
///     M(q0) x'' + B x' + Kt x = u,    Kt = K(q0) + dg/dq(q0),
///
/// x = q - q0 and u the torque beyond the holding torque. The velocity-product term is
/// quadratic in qdot and vanishes from the linearisation at rest. K(q0) is the posture-dependent
/// stiffness, K + K_o without stiffness limits (model/dynamics.hpp's stiffness_matrix()). The
/// basis of the modes and
/// the frequency response (tremor), docs/tremor.md.

#include <Eigen/Core>
#include <string>

#include "wristlab/model/dynamics_kernel.hpp"

namespace wristlab {

/// The linear model at a rest posture, with the tool and orthosis of the model.
struct LinearizedModel {
  Eigen::Vector3d posture = Eigen::Vector3d::Zero();         ///< q0 [rad]
  Eigen::Vector3d holding_torque = Eigen::Vector3d::Zero();  ///< tau_K(q0) + g(q0) [N m]
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  ///< mass matrix at q0 [kg m^2]
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  ///< damping, B + B_o [N m s/rad]
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();  ///< total stiffness K(q0) + dg/dq [N m/rad]
  Eigen::Matrix3d pointing = Eigen::Matrix3d::Zero();  ///< dp/dq at q0, pointing_jacobian()
};

/// "" when q0 is a posture the model can rest at: finite, |alpha| <= 180 deg, |beta| and
/// |gamma| <= 90 deg; else the rule it breaks.
std::string validate_rest_posture(const Eigen::Vector3d& q0);

/// Linearises the model about q0. Throws InputError for a posture validate_rest_posture()
/// refuses.
LinearizedModel linearize_at_rest(const DynamicsModel& m, const Eigen::Vector3d& q0);

}  // namespace wristlab
