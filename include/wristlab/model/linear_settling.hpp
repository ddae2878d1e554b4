#pragma once
/// \file model/linear_settling.hpp
/// The end of a settling under a held (constant) torque, in closed form. Near the static
/// equilibrium q* of the held torque, K q* + g(q*) = tau, the state x = (q - q*, qdot) moves as
/// the model linearised at q* (model/linearization.hpp),
///
///     x' = A x,   A = [0, I; -M^-1 Kt, -M^-1 B],
///
/// up to terms quadratic in the distance from q* (gravity's and the mass matrix's curvature,
/// the velocity products). Its solution on a sample grid of spacing dt is exact:
/// x_{k+1} = expm(A dt) x_k, one 6 x 6 product per sample instead of integrator steps.
///
/// How far the linear motion from a state can still go: its energy
/// V = 1/2 e^T Kt e + 1/2 qdot^T M qdot (e = q - q*) does not grow (dV/dt = -qdot^T B qdot with
/// B positive semi-definite), so |e| <= sqrt(2 V / lambda_min(Kt)) from then on: reach().

#include <Eigen/Core>
#include <optional>

#include "wristlab/model/dynamics_kernel.hpp"

namespace wristlab {

/// The linear motion about the equilibrium of a held torque, sampled every dt.
struct LinearSettling {
  Eigen::Vector3d equilibrium = Eigen::Vector3d::Zero();  ///< q* [rad]
  Eigen::Matrix3d mass = Eigen::Matrix3d::Zero();         ///< M(q*) [kg m^2]
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();    ///< Kt = K(q*) + dg/dq(q*) [N m/rad]
  double min_stiffness = 0.0;                             ///< lambda_min(Kt) > 0 [N m/rad]
  Eigen::Matrix<double, 6, 6> system;                     ///< A, on x = (q - q*, qdot)
  Eigen::Matrix<double, 6, 6> sample_step;                ///< expm(A dt)
  double dt = 0.0;                                        ///< [s]

  /// Bound on |q - q*| (2-norm) over the linear motion from (q, qd) on [rad].
  double reach(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) const;
  /// Advances (q, qd) by h along the linear motion (dt: sample_step; otherwise expm(A h)).
  void advance(Eigen::Vector3d& q, Eigen::Vector3d& qd, double h) const;
};

/// The linear settling to the equilibrium of `held_torque` nearest `q_guess` (Newton from it).
/// Empty when there is none to trust: Newton does not converge, the equilibrium is not a rest
/// posture (validate_rest_posture()), Kt is not positive definite or B + B_o not positive
/// semi-definite (then the energy need not fall and reach() would not bound anything).
std::optional<LinearSettling> linear_settling(const DynamicsModel& m, const Eigen::Vector3d& held_torque,
                                              const Eigen::Vector3d& q_guess, double dt);

}  // namespace wristlab
