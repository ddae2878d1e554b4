#include "wristlab/model/kinematics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/pointing_kernel.hpp"

namespace wristlab {

Eigen::Matrix3d rotation_alpha(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, 0, -s, 0, 1, 0, s, 0, c;
  return R;
}

Eigen::Matrix3d rotation_beta(double b) {
  const double c = std::cos(b), s = std::sin(b);
  Eigen::Matrix3d R;
  R << c, s, 0, -s, c, 0, 0, 0, 1;
  return R;
}

Eigen::Matrix3d rotation_gamma(double g) {
  const double c = std::cos(g), s = std::sin(g);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, s, 0, -s, c;
  return R;
}

Eigen::Matrix3d hand_orientation(const Eigen::Vector3d& q) {
  const double ca = std::cos(q[0]), sa = std::sin(q[0]);
  const double cb = std::cos(q[1]), sb = std::sin(q[1]);
  const double cg = std::cos(q[2]), sg = std::sin(q[2]);
  Eigen::Matrix3d R;  // Eq. 3-11
  R << cb * ca, sg * sa - sb * cg * ca, sb * sg * ca + cg * sa,  //
      sb, cb * cg, -cb * sg,                                      //
      -cb * sa, sb * sa * cg + sg * ca, cg * ca - sb * sg * sa;
  return R;
}

Eigen::Vector3d joint_angles(const Eigen::Matrix3d& R) {
  // R(1,0) = sin b, R(1,1) = cos b cos g, R(1,2) = -cos b sin g,
  // R(0,0) = cos b cos a, R(2,0) = -cos b sin a.
  const double beta = std::asin(std::clamp(R(1, 0), -1.0, 1.0));
  const double cb = std::hypot(R(1, 1), R(1, 2));
  if (cb < 1e-12) {
    // Gimbal lock: only alpha + gamma (or alpha - gamma) is defined; put all of it in alpha.
    const double alpha = std::atan2(R(0, 2), R(2, 2));
    return {alpha, beta, 0.0};
  }
  return {std::atan2(-R(2, 0), R(0, 0)), beta, std::atan2(-R(1, 2), R(1, 1))};
}

Eigen::Vector3d pointing_direction(const Eigen::Vector3d& q) {
  return pointing_direction_of(q);  // Eq. 3-12, model/pointing_kernel.hpp
}

Eigen::Matrix3d pointing_jacobian(const Eigen::Vector3d& q) {
  const double ca = std::cos(q[0]), sa = std::sin(q[0]);
  const double sb = std::sin(q[1]), cb = std::cos(q[1]);
  const double cg = std::cos(q[2]), sg = std::sin(q[2]);
  Eigen::Matrix3d D;  // derivatives of Eq. 3-12 term by term
  D << -ca * sg - sa * sb * cg, ca * cb * cg, -sa * cg - ca * sb * sg,  //
      0.0, sb * cg, cb * sg,                                            //
      sa * sg - ca * sb * cg, -sa * cb * cg, -ca * cg + sa * sb * sg;
  return D;
}

Eigen::Vector2d screen_coordinates(const Eigen::Vector3d& q) {
  return screen_point_of(q);  // Eq. 3-1, 3-2 (C = 1), model/pointing_kernel.hpp
}

std::optional<Eigen::Vector3d> posture_for_screen_point(double alpha, const Eigen::Vector2d& xy) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double sin_gamma = -(ca * xy[1] - sa * xy[0]);  // Eq. 3-7
  if (std::abs(sin_gamma) > 1.0) return std::nullopt;
  const double gamma = std::asin(sin_gamma);
  const double denom = ca * std::cos(gamma);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double sin_beta = (sa * sin_gamma - xy[0]) / denom;  // Eq. 3-8
  if (std::abs(sin_beta) > 1.0) return std::nullopt;
  return Eigen::Vector3d(alpha, std::asin(sin_beta), gamma);
}

Eigen::Vector3d direction_from_screen(const Eigen::Vector2d& xy) {
  const double r2 = xy.squaredNorm();
  return {-xy[0], -std::sqrt(std::max(0.0, 1.0 - r2)), xy[1]};
}

double wrap_to_two_pi(double a) {
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  double w = std::fmod(a, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  if (w >= kTwoPi) w = 0.0;  // fmod of a value just below 0 can round up to 2 pi
  return w;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Eq. 2-29 and its time derivative are written once, in model/dynamics_kernel.hpp.
Eigen::Matrix3d angular_velocity_jacobian(const Eigen::Vector3d& q) {
  return dynamics_kernel::jacobian(dynamics_kernel::Trig<double>(q));
}

Eigen::Matrix3d angular_velocity_jacobian_dot(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  return dynamics_kernel::jacobian_dot(dynamics_kernel::Trig<double>(q), qd);
}

Eigen::Vector3d hand_angular_velocity(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  return angular_velocity_jacobian(q) * qd;
}

double angular_speed(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  const double s = qd.squaredNorm() + 2.0 * qd[0] * qd[2] * std::sin(q[1]);  // Eq. 2-1
  return std::sqrt(std::max(0.0, s));
}

double rotation_angle_from_neutral(const Eigen::Vector3d& q) {
  // Equal to acos((trace R - 1) / 2), but through the quaternion, which keeps its precision
  // for small rotations where acos does not.
  return Eigen::AngleAxisd(hand_orientation(q)).angle();
}


}  // namespace wristlab
