#pragma once
/// \file model/pointing_kernel.hpp
/// The pointing direction and screen coordinates of model/kinematics.hpp (Eq. 3-12, 3-1/3-2)
/// written once for any scalar type, so that a pointing constraint has exact derivatives by
/// automatic differentiation (Eigen's AutoDiffScalar). Written here only: pointing_direction()
/// and screen_coordinates() evaluate these for double.

#include <Eigen/Core>
#include <cmath>

namespace wristlab {

/// Unit pointing direction R(q) (0, -1, 0) in the world, Eq. 3-12.
template <class S>
Eigen::Matrix<S, 3, 1> pointing_direction_of(const Eigen::Matrix<S, 3, 1>& q) {
  using std::cos;
  using std::sin;
  const S ca = cos(q[0]), sa = sin(q[0]), sb = sin(q[1]), cb = cos(q[1]), cg = cos(q[2]),
          sg = sin(q[2]);
  return Eigen::Matrix<S, 3, 1>(-sa * sg + ca * sb * cg, -cb * cg, -ca * sg - sa * sb * cg);
}

/// Screen coordinates (x_s, y_s) = (-p_x, p_z) of the pointing direction, Eq. 3-1/3-2, C = 1.
/// On the front hemisphere (p_y < 0) they determine the direction.
template <class S>
Eigen::Matrix<S, 2, 1> screen_point_of(const Eigen::Matrix<S, 3, 1>& q) {
  const Eigen::Matrix<S, 3, 1> p = pointing_direction_of(q);
  return Eigen::Matrix<S, 2, 1>(-p[0], p[2]);
}

}  // namespace wristlab
