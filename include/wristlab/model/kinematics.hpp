#pragma once
/// \file model/kinematics.hpp
/// Kinematics of the wrist and forearm as a universal joint (Sections 2.5, 3.5).
///
/// Frames: the stationary frame has x normal to the palm, y along the forearm towards the
/// elbow, z towards the thumb (thumb up at neutral, so z is vertical, gravity along -z).
/// The hand's orientation in the world is R = Ry(alpha) Rz(beta) Rx(gamma), an intrinsic
/// y, z', x'' sequence; the Eq. 2-27 matrices are its factors' transposes (they map world
/// components into the rotated frame). The hand points along its -y axis.

#include <Eigen/Core>
#include <cmath>
#include <optional>

namespace wristlab {

/// Eq. 2-27: R_alpha, which maps stationary components into the frame rotated by alpha (PS).
Eigen::Matrix3d rotation_alpha(double alpha);
/// Eq. 2-27: R_beta, rotated frame after alpha into the frame rotated by beta (FE).
Eigen::Matrix3d rotation_beta(double beta);
/// Eq. 2-27: R_gamma, into the frame rotated by gamma (RUD).
Eigen::Matrix3d rotation_gamma(double gamma);

/// Hand orientation in the world, Eq. 3-11: (R_gamma R_beta R_alpha)^T = Ry(a) Rz(b) Rx(g).
/// Columns are the hand axes i''', j''', k''' in stationary components.
Eigen::Matrix3d hand_orientation(const Eigen::Vector3d& q);

/// Joint angles of a hand orientation (inverse of hand_orientation), with beta in
/// [-pi/2, pi/2] and alpha, gamma in (-pi, pi]. Near beta = +-pi/2 (gimbal lock, far outside
/// the wrist's range) alpha and gamma are not unique; then gamma = 0 is chosen.
Eigen::Vector3d joint_angles(const Eigen::Matrix3d& R);

/// Unit pointing direction of the hand in the world, Eq. 3-12: R (0, -1, 0).
Eigen::Vector3d pointing_direction(const Eigen::Vector3d& q);

/// Jacobian of pointing_direction() with respect to q: column k is dp/dq_k [1/rad].
Eigen::Matrix3d pointing_jacobian(const Eigen::Vector3d& q);

/// Screen coordinates of the pointing direction, Eq. 3-1/3-2 with C = 1:
/// x_s = -p_x, y_s = p_z. Linearised, x_s ~ -beta and y_s ~ -gamma.
Eigen::Vector2d screen_coordinates(const Eigen::Vector3d& q);

/// Inverse screen coordinates, Eq. 3-7/3-8: the (beta, gamma) that point at (x_s, y_s) for a
/// given alpha. Returns nothing where the arcsines leave their domain or cos(alpha) cos(gamma)
/// vanishes (no posture with that alpha reaches the point with |beta|, |gamma| <= pi/2).
std::optional<Eigen::Vector3d> posture_for_screen_point(double alpha, const Eigen::Vector2d& xy);

/// The unit pointing direction whose screen coordinates are (x_s, y_s), on the front
/// hemisphere (p_y < 0). Requires x_s^2 + y_s^2 <= 1.
Eigen::Vector3d direction_from_screen(const Eigen::Vector2d& xy);

/// An angle wrapped into [0, 2 pi) [rad].
double wrap_to_two_pi(double angle);

/// Angle between two directions [rad], accurate also for tiny angles (atan2 of |a x b|, a.b).
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Jacobian of the hand angular velocity in the hand frame, Eq. 2-29: w = J(q) qdot with
/// w = (gdot + adot sin b, bdot sin g + adot cos b cos g, bdot cos g - adot cos b sin g).
Eigen::Matrix3d angular_velocity_jacobian(const Eigen::Vector3d& q);
/// Time derivative of angular_velocity_jacobian(q) along qdot.
Eigen::Matrix3d angular_velocity_jacobian_dot(const Eigen::Vector3d& q, const Eigen::Vector3d& qd);

/// Hand angular velocity in hand components, Eq. 2-29 [rad/s].
Eigen::Vector3d hand_angular_velocity(const Eigen::Vector3d& q, const Eigen::Vector3d& qd);

/// Movement speed, Eq. 2-1: sqrt(adot^2 + bdot^2 + gdot^2 + 2 adot gdot sin b) [rad/s].
double angular_speed(const Eigen::Vector3d& q, const Eigen::Vector3d& qd);

/// Rotation angle of the hand frame from neutral (equivalent angle-axis, Eq. 3-9):
/// acos((trace R - 1) / 2) in [0, pi] [rad].
double rotation_angle_from_neutral(const Eigen::Vector3d& q);

/// Magnitude of a joint-torque vector whose components act about the non-orthogonal joint axes
/// j, k', i'' (Eq. 2-3, 3-4, 3-5): sqrt(Ma^2 + Mb^2 + Mg^2 + 2 Ma Mg sin b). For any scalar
/// type (double, or dual numbers for exact derivatives).
template <class S>
S joint_torque_magnitude(const Eigen::Matrix<S, 3, 1>& M, const S& beta) {
  using std::sin;
  using std::sqrt;
  const S s = M.squaredNorm() + 2.0 * M[0] * M[2] * sin(beta);
  return s > 0.0 ? S(sqrt(s)) : S(0.0);  // roundoff can take s below zero
}

}  // namespace wristlab
