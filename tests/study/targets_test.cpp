#include "wristlab/study/targets.hpp"

#include <gtest/gtest.h>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

TEST(Targets, AngleConventionOfFigure34) {
  // 0: radial deviation (gamma < 0), 90: extension (beta < 0), 180: ulnar, 270: flexion.
  const auto posture = [](double angle) {
    return *posture_for_screen_point(0.0, make_target(angle, 15.0).screen);
  };
  EXPECT_NEAR(posture(0)[2], -15 * kDeg, 1e-12);
  EXPECT_NEAR(posture(0)[1], 0.0, 1e-12);
  EXPECT_NEAR(posture(90)[1], -15 * kDeg, 1e-12);
  EXPECT_NEAR(posture(180)[2], 15 * kDeg, 1e-12);
  EXPECT_NEAR(posture(270)[1], 15 * kDeg, 1e-12);
}

TEST(Targets, EveryTargetIsRadiusAwayFromNeutral) {
  const auto targets = make_targets(72, 22.5);
  ASSERT_EQ(targets.size(), 72u);
  EXPECT_DOUBLE_EQ(targets[1].angle_deg, 5.0);
  for (const Target& t : targets) {
    EXPECT_NEAR(angle_between(t.direction, pointing_direction(Eigen::Vector3d::Zero())), 22.5 * kDeg, 1e-12);
    EXPECT_NEAR(t.direction.norm(), 1.0, 1e-15);
  }
  EXPECT_THROW(make_target(0, 95), InputError);
  EXPECT_THROW(make_targets(0, 15), InputError);
}

}  // namespace
}  // namespace wristlab
