#pragma once
/// \file study/targets.hpp
/// Virtual pointing targets of the redundancy study (Section 3.2.2, Figure 3-4).
///
/// A target at angle theta and radius R is the pointing direction rotated by R from the neutral
/// pointing direction (0, -1, 0). On the screen (Eq. 3-1/3-2, C = 1) it sits at
/// (x_s, y_s) = sin(R) (sin theta, cos theta): theta = 0 is pure radial deviation (up),
/// increasing clockwise through extension (90 deg, right), ulnar deviation (180 deg, down) and
/// flexion (270 deg, left).

#include <Eigen/Core>
#include <vector>

namespace wristlab {

/// One virtual target.
struct Target {
  double angle_deg = 0.0;    ///< target angle theta [deg], 0 = radial deviation, clockwise
  double radius_deg = 15.0;  ///< rotation of the pointing direction from neutral [deg]
  Eigen::Vector2d screen = Eigen::Vector2d::Zero();     ///< (x_s, y_s), Eq. 3-1/3-2 with C = 1
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitY();  ///< unit pointing direction (world)
};

/// The target at angle theta and radius R (both in degrees; 0 < R < 90).
Target make_target(double angle_deg, double radius_deg);

/// `count` targets evenly spaced from angle 0 (count 72: every 5 deg, Section 3.2.2).
std::vector<Target> make_targets(int count, double radius_deg);

}  // namespace wristlab
