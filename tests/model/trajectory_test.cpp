#include "wristlab/model/trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;
// Central differences in time with h = 1e-6 s on signals of ~1 rad over 0.5 s.
constexpr double kH = 1e-6;
constexpr double kTrajectoryFdTol = 1e-6;

TEST(MinimumJerk, BoundaryConditionsAndDerivatives) {
  const Vec q0(0.1, -0.2, 0.05), q1(-0.3, 0.25, 0.2);
  const MinimumJerkMovement m(q0, q1, 0.5);
  EXPECT_EQ(m.sample(0.0).q, q0);
  EXPECT_EQ(m.sample(0.5).q, q1);
  EXPECT_EQ(m.sample(-1.0).qd, Vec::Zero());
  EXPECT_EQ(m.sample(2.0).qdd, Vec::Zero());
  EXPECT_EQ(m.sample(2.0).q, q1);
  // Peak speed of minimum jerk is 15/8 of the mean speed, at mid-movement.
  EXPECT_NEAR(m.sample(0.25).qd.norm(), 1.875 * (q1 - q0).norm() / 0.5, 1e-12);
  for (double t : {0.05, 0.2, 0.33, 0.49}) {
    const JointSample s = m.sample(t);
    EXPECT_LT(((m.sample(t + kH).q - m.sample(t - kH).q) / (2 * kH) - s.qd).norm(), kTrajectoryFdTol);
    EXPECT_LT(((m.sample(t + kH).qd - m.sample(t - kH).qd) / (2 * kH) - s.qdd).norm(), 1e-5);
  }
  EXPECT_THROW(MinimumJerkMovement(q0, q1, 0.0), InputError);
}

TEST(GeodesicPointing, StaysOnTheGreatCircleAndReachesTheTarget) {
  const Vec q0(0.2, 0.1, -0.05);
  const Target target = make_target(130.0, 22.5);
  const GeodesicPointingMovement m(q0, target.direction, 0.4);
  const Vec p0 = pointing_direction(q0);
  const Vec n = p0.cross(target.direction).normalized();
  for (double t = 0.0; t <= 0.4 + 1e-12; t += 0.02) {
    const Vec p = pointing_direction(m.sample(t).q);
    EXPECT_NEAR(p.dot(n), 0.0, 1e-12) << "off the great-circle plane at t = " << t;
    EXPECT_NEAR(angle_between(p0, p), m.arc_angle() * minimum_jerk_profile(t, 0.4).s, 1e-12);
  }
  EXPECT_LT(angle_between(pointing_direction(m.sample(0.4).q), target.direction), 1e-12);
}

TEST(GeodesicPointing, HandRotatesAboutOneFixedAxis) {
  const Vec q0 = Vec::Zero();
  const GeodesicPointingMovement m(q0, make_target(45.0, 15.0).direction, 0.5);
  const Eigen::Matrix3d R0 = hand_orientation(q0);
  const Eigen::AngleAxisd first(hand_orientation(m.sample(0.1).q) * R0.transpose());
  for (double t : {0.2, 0.3, 0.5}) {
    const Eigen::AngleAxisd aa(hand_orientation(m.sample(t).q) * R0.transpose());
    EXPECT_LT((aa.axis() - first.axis()).norm(), 1e-10);
  }
  EXPECT_NEAR(Eigen::AngleAxisd(hand_orientation(m.sample(0.5).q) * R0.transpose()).angle(),
              15.0 * kDeg, 1e-12);
}

TEST(GeodesicPointing, VelocitiesMatchFiniteDifferences) {
  const GeodesicPointingMovement m(Vec(0.3, -0.1, 0.1), make_target(250.0, 15.0).direction, 0.5);
  for (double t : {0.05, 0.17, 0.25, 0.41}) {
    const JointSample s = m.sample(t);
    EXPECT_LT(((m.sample(t + kH).q - m.sample(t - kH).q) / (2 * kH) - s.qd).norm(), kTrajectoryFdTol);
    EXPECT_LT(((m.sample(t + kH).qd - m.sample(t - kH).qd) / (2 * kH) - s.qdd).norm(), 1e-4);
  }
}

}  // namespace
}  // namespace wristlab
