#pragma once
/// \file model/trajectory.hpp
/// Planned movements: minimum-jerk joint-space movements and the minimum-distance pointing
/// path of the Appendix.

#include <Eigen/Core>

namespace wristlab {

/// Joint position, velocity and acceleration at one instant [rad, rad/s, rad/s^2].
struct JointSample {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector3d qd = Eigen::Vector3d::Zero();
  Eigen::Vector3d qdd = Eigen::Vector3d::Zero();
};

/// Minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau = t / T, and its first
/// two derivatives with respect to t. Before 0 it is 0, after T it is 1 (at rest).
struct MinimumJerkProfile {
  double s = 0.0, sd = 0.0, sdd = 0.0;
};
MinimumJerkProfile minimum_jerk_profile(double t, double duration);

/// Minimum-jerk movement in each joint from q0 to q1 over `duration` seconds (Section 3.2.2),
/// at rest before t = 0 and after t = duration.
class MinimumJerkMovement {
 public:
  /// duration must be positive (throws InputError otherwise).
  MinimumJerkMovement(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, double duration);
  JointSample sample(double t) const;
  double duration() const { return duration_; }
  const Eigen::Vector3d& start() const { return q0_; }
  const Eigen::Vector3d& end() const { return end_; }

 private:
  Eigen::Vector3d q0_, dq_, end_;
  double duration_;
};

/// The Appendix's minimum-distance pointing path: the pointing direction moves along the
/// great-circle arc from its start to a target direction with a minimum-jerk profile on the arc
/// angle. Done as a rotation of the whole hand frame about one fixed axis, n = p0 x p1 / |.|,
/// so R(t) = Rot(n, phi(t)) R(q0) and q(t) follows by inverse kinematics; this replaces the
/// Appendix's eight-case search for the arc's coordinates. PS changes along the way as the
/// fixed-axis rotation requires.
class GeodesicPointingMovement {
 public:
  /// target_direction need not be normalised; it must not be (anti)parallel-opposite to the
  /// start direction. duration must be positive. Throws InputError otherwise.
  GeodesicPointingMovement(const Eigen::Vector3d& q0, const Eigen::Vector3d& target_direction,
                           double duration);
  JointSample sample(double t) const;
  double arc_angle() const { return arc_; }  ///< [rad]
  double duration() const { return duration_; }

 private:
  Eigen::Matrix3d R0_;
  Eigen::Vector3d axis_;
  double arc_, duration_;
};

}  // namespace wristlab
