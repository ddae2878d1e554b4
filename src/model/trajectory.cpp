#include "wristlab/model/trajectory.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {

MinimumJerkProfile minimum_jerk_profile(double t, double T) {
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  if (t >= T) return {1.0, 0.0, 0.0};
  const double x = t / T, x2 = x * x, x3 = x2 * x;
  return {x3 * (10.0 - 15.0 * x + 6.0 * x2), 30.0 * x2 * (1.0 - 2.0 * x + x2) / T,
          60.0 * x * (1.0 - 3.0 * x + 2.0 * x2) / (T * T)};
}

MinimumJerkMovement::MinimumJerkMovement(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1,
                                         double duration)
    : q0_(q0), dq_(q1 - q0), end_(q1), duration_(duration) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw InputError("minimum-jerk movement: duration must be positive and finite");
}

JointSample MinimumJerkMovement::sample(double t) const {
  if (t >= duration_) return {end_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const MinimumJerkProfile s = minimum_jerk_profile(t, duration_);
  return {q0_ + s.s * dq_, s.sd * dq_, s.sdd * dq_};
}

GeodesicPointingMovement::GeodesicPointingMovement(const Eigen::Vector3d& q0,
                                                   const Eigen::Vector3d& target_direction,
                                                   double duration)
    : R0_(hand_orientation(q0)), duration_(duration) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw InputError("pointing movement: duration must be positive and finite");
  const Eigen::Vector3d p0 = pointing_direction(q0);
  const Eigen::Vector3d p1 = target_direction.normalized();
  const Eigen::Vector3d n = p0.cross(p1);
  arc_ = angle_between(p0, p1);
  if (n.norm() < 1e-12) {
    if (arc_ > 1.0) throw InputError("pointing movement: target is opposite the start direction");
    axis_ = Eigen::Vector3d::UnitZ();  // no movement: any axis
    arc_ = 0.0;
  } else {
    axis_ = n.normalized();
  }
}

JointSample GeodesicPointingMovement::sample(double t) const {
  const MinimumJerkProfile s = minimum_jerk_profile(t, duration_);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(arc_ * s.s, axis_).toRotationMatrix() * R0_;
  JointSample out;
  out.q = joint_angles(R);
  // The hand turns about a fixed world axis: w (hand frame) = R^T n phidot, and since R^T n is
  // constant in the hand frame along this rotation, wdot = R^T n phiddot.
  const Eigen::Vector3d n_hand = R.transpose() * axis_;
  const Eigen::Matrix3d J = angular_velocity_jacobian(out.q);
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(J);
  out.qd = lu.solve(n_hand * (arc_ * s.sd));
  out.qdd = lu.solve(n_hand * (arc_ * s.sdd) - angular_velocity_jacobian_dot(out.q, out.qd) * out.qd);
  return out;
}

}  // namespace wristlab
