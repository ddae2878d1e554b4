// The scalar-generic pointing direction (model/pointing_kernel.hpp) against kinematics.hpp.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "test_support.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/pointing_kernel.hpp"

namespace wristlab {
namespace {

TEST(PointingKernel, EqualsTheKinematicsForDouble) {
  for (unsigned seed = 0; seed < 50; ++seed) {
    const Eigen::Vector3d q = test::random_posture(seed);
    // The same expressions in the same order: equal to the last bit or within roundoff.
    EXPECT_LT((pointing_direction_of(q) - pointing_direction(q)).norm(), 1e-15);
    EXPECT_LT((screen_point_of(q) - screen_coordinates(q)).norm(), 1e-15);
  }
}

TEST(PointingKernel, AutoDiffJacobianIsThePointingJacobian) {
  using A = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Eigen::Vector3d q = test::random_posture(seed);
    Eigen::Matrix<A, 3, 1> qa;
    for (int i = 0; i < 3; ++i) qa[i] = A(q[i], 3, i);
    const Eigen::Matrix<A, 3, 1> p = pointing_direction_of(qa);
    Eigen::Matrix3d J;
    for (int r = 0; r < 3; ++r) J.row(r) = p[r].derivatives().transpose();
    // pointing_jacobian() is hand-derived; AD and it agree to roundoff.
    EXPECT_LT((J - pointing_jacobian(q)).cwiseAbs().maxCoeff(), 1e-14) << seed;
  }
}

}  // namespace
}  // namespace wristlab
