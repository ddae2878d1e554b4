#include "wristlab/model/kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "test_support.hpp"

#include "wristlab/common/units.hpp"

namespace wristlab {
namespace {

using test::random_posture;
using test::random_velocity;
// Closed-form expressions evaluated two ways agree to a few ulps of O(1) numbers.
constexpr double kRoundoff = 1e-13;
// Central differences with step h: truncation ~h^2 * |third derivative| ~ 1e-10 here, plus
// roundoff eps/h ~ 1e-11.
constexpr double kKinematicsFdStep = 1e-5;
constexpr double kKinematicsFdTol = 1e-8;

TEST(Kinematics, HandOrientationIsTransposedProductOfEq227) {
  for (unsigned s = 0; s < 50; ++s) {
    const Eigen::Vector3d q = random_posture(s);
    const Eigen::Matrix3d R =
        (rotation_gamma(q[2]) * rotation_beta(q[1]) * rotation_alpha(q[0])).transpose();
    EXPECT_LT((hand_orientation(q) - R).cwiseAbs().maxCoeff(), kRoundoff);
    // The same as the intrinsic y, z', x'' sequence a multibody engine composes.
    const Eigen::Matrix3d chain = (Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
    EXPECT_LT((hand_orientation(q) - chain).cwiseAbs().maxCoeff(), kRoundoff);
  }
}

TEST(Kinematics, JointAnglesInvertHandOrientation) {
  for (unsigned s = 0; s < 200; ++s) {
    const Eigen::Vector3d q = random_posture(s);
    EXPECT_LT((joint_angles(hand_orientation(q)) - q).cwiseAbs().maxCoeff(), 1e-12) << q.transpose();
  }
}

TEST(Kinematics, PointingDirectionIsMinusHandYAxis) {
  for (unsigned s = 0; s < 50; ++s) {
    const Eigen::Vector3d q = random_posture(s);
    const Eigen::Vector3d p = hand_orientation(q) * Eigen::Vector3d(0, -1, 0);
    EXPECT_LT((pointing_direction(q) - p).cwiseAbs().maxCoeff(), kRoundoff);
    EXPECT_NEAR(pointing_direction(q).norm(), 1.0, kRoundoff);
  }
}

TEST(Kinematics, ScreenCoordinatesAreEq31And32) {
  for (unsigned s = 0; s < 50; ++s) {
    const Eigen::Vector3d q = random_posture(s);
    const double a = q[0], b = q[1], g = q[2];
    const Eigen::Vector2d xy = screen_coordinates(q);
    EXPECT_NEAR(xy[0], -std::cos(a) * std::sin(b) * std::cos(g) + std::sin(a) * std::sin(g), kRoundoff);
    EXPECT_NEAR(xy[1], -std::sin(a) * std::sin(b) * std::cos(g) - std::cos(a) * std::sin(g), kRoundoff);
  }
  // Linearised: x_s ~ -beta, y_s ~ -gamma (DESIGN.md).
  const Eigen::Vector2d small = screen_coordinates({0.0, 1e-4, -2e-4});
  EXPECT_NEAR(small[0], -1e-4, 1e-11);
  EXPECT_NEAR(small[1], 2e-4, 1e-11);
}

TEST(Kinematics, InverseScreenCoordinatesRoundTrip) {
  for (unsigned s = 0; s < 200; ++s) {
    const Eigen::Vector3d q = random_posture(s);
    const auto back = posture_for_screen_point(q[0], screen_coordinates(q));
    ASSERT_TRUE(back.has_value()) << q.transpose();
    EXPECT_LT((*back - q).cwiseAbs().maxCoeff(), 1e-11) << q.transpose();
    // And the direction from screen coordinates is the pointing direction.
    EXPECT_LT((direction_from_screen(screen_coordinates(q)) - pointing_direction(q)).norm(), 1e-12);
  }
}

TEST(Kinematics, InverseScreenCoordinatesRefuseOutsideTheDomain) {
  EXPECT_FALSE(posture_for_screen_point(0.0, {0.0, 1.5}).has_value());   // |sin gamma| > 1
  EXPECT_FALSE(posture_for_screen_point(std::numbers::pi / 2, {0.3, 0.0}).has_value());  // cos a = 0
  EXPECT_FALSE(posture_for_screen_point(0.0, {0.99, 0.5}).has_value());  // |sin beta| > 1
}

TEST(Kinematics, AngularVelocityMatchesRotationMatrixDerivative) {
  // Eq. 2-29 against [w]x = R^T dR/dt by central differences of hand_orientation().
  for (unsigned s = 0; s < 30; ++s) {
    const Eigen::Vector3d q = random_posture(s), qd = random_velocity(s);
    const Eigen::Matrix3d Rdot =
        (hand_orientation(q + kKinematicsFdStep * qd) - hand_orientation(q - kKinematicsFdStep * qd)) / (2 * kKinematicsFdStep);
    const Eigen::Matrix3d W = hand_orientation(q).transpose() * Rdot;
    const Eigen::Vector3d w_fd(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((hand_angular_velocity(q, qd) - w_fd).norm(), kKinematicsFdTol * (1 + qd.norm()));
  }
}

TEST(Kinematics, WorldAngularVelocityIsCorrectedEq212) {
  // Erratum (DESIGN.md): Eq. 2-11 swaps the alpha-dot and gamma-dot factors and Eq. 2-12's k
  // component is bdot cos a - gdot sin a cos b. The corrected form equals R w.
  for (unsigned s = 0; s < 30; ++s) {
    const Eigen::Vector3d q = random_posture(s), qd = random_velocity(s);
    const double a = q[0], b = q[1];
    const Eigen::Vector3d eq212(qd[2] * std::cos(a) * std::cos(b) + qd[1] * std::sin(a),
                                qd[0] + qd[2] * std::sin(b),
                                qd[1] * std::cos(a) - qd[2] * std::sin(a) * std::cos(b));
    EXPECT_LT((hand_orientation(q) * hand_angular_velocity(q, qd) - eq212).norm(), 1e-13);
  }
}

TEST(Kinematics, JacobianDerivativeMatchesFiniteDifferences) {
  for (unsigned s = 0; s < 30; ++s) {
    const Eigen::Vector3d q = random_posture(s), qd = random_velocity(s);
    const Eigen::Matrix3d fd = (angular_velocity_jacobian(q + kKinematicsFdStep * qd) -
                                angular_velocity_jacobian(q - kKinematicsFdStep * qd)) / (2 * kKinematicsFdStep);
    EXPECT_LT((angular_velocity_jacobian_dot(q, qd) - fd).cwiseAbs().maxCoeff(), kKinematicsFdTol * (1 + qd.norm()));
  }
}

TEST(Kinematics, Eq21SpeedIsTheNormOfTheAngularVelocity) {
  for (unsigned s = 0; s < 100; ++s) {
    const Eigen::Vector3d q = random_posture(s), qd = random_velocity(s);
    EXPECT_NEAR(angular_speed(q, qd), hand_angular_velocity(q, qd).norm(), 1e-12);
  }
}

TEST(Kinematics, RotationAngleIsEq39) {
  for (unsigned s = 0; s < 100; ++s) {
    const Eigen::Vector3d q = random_posture(s);
    const double a = q[0], b = q[1], g = q[2];
    const double eq39 = std::acos(std::cos(a) * std::cos(b) / 2 + std::cos(a) * std::cos(g) / 2 +
                                  std::cos(b) * std::cos(g) / 2 -
                                  std::sin(a) * std::sin(b) * std::sin(g) / 2 - 0.5);
    EXPECT_NEAR(rotation_angle_from_neutral(q), eq39, 1e-9);  // acos loses digits near 0
  }
  // Single-axis rotations: the angle is the joint angle.
  EXPECT_NEAR(rotation_angle_from_neutral({0.0, 15 * kDeg, 0.0}), 15 * kDeg, 1e-14);
  EXPECT_NEAR(rotation_angle_from_neutral({-1e-7, 0.0, 0.0}), 1e-7, 1e-20);
}

TEST(Kinematics, TorqueMagnitudeIsTheNormOfTheTorqueVector) {
  // Torques act about j (alpha), k' (beta) and i'' (gamma); in the hand frame those axes are the
  // columns of J, so |J^-T ... |: the world torque vector is the sum M_a j + M_b k' + M_g i''.
  for (unsigned s = 0; s < 50; ++s) {
    const Eigen::Vector3d q = random_posture(s), M = random_velocity(s, 1.0);
    const Eigen::Matrix3d R = hand_orientation(q);
    const Eigen::Vector3d j = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d k1 = Eigen::AngleAxisd(q[0], j) * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d i2 = R.col(0);
    const Eigen::Vector3d world = M[0] * j + M[1] * k1 + M[2] * i2;
    EXPECT_NEAR(joint_torque_magnitude(M, q[1]), world.norm(), 1e-13);
  }
}

}  // namespace
}  // namespace wristlab
