#include "wristlab/model/static_stability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cstdio>
#include <numbers>

namespace wristlab {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// A direction's sign is arbitrary: make its largest component positive, so that messages and
// outputs do not depend on the eigensolver's choice.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  return v[largest] < 0.0 ? Eigen::Vector3d(-v) : v;
}

}  // namespace

StaticStability static_stability(const LinearizedModel& lin) {
  const Eigen::Matrix3d symmetric = 0.5 * (lin.K + lin.K.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(symmetric);
  StaticStability s;
  s.posture = lin.posture;
  s.min_stiffness_nm_per_rad = eigen.eigenvalues()[0];  // ascending
  s.softest_direction = canonical_sign(eigen.eigenvectors().col(0).normalized());
  return s;
}

double stiffness_along_pointing_curve(const LinearizedModel& lin) {
  // dp/dq has rank 2 (p is a unit vector; the hand can turn about it): its right singular
  // vector of the zero singular value is the curve's tangent.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(lin.pointing, Eigen::ComputeFullV);
  const Eigen::Vector3d t = svd.matrixV().col(2).normalized();
  return t.dot(lin.K * t);
}

std::string describe_static_stability(const StaticStability& s) {
  // + 0.0 turns a -0 into 0 for the message.
  const Eigen::Vector3d q = (s.posture * kRadToDeg).array() + 0.0;
  const Eigen::Vector3d d = s.softest_direction;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "the rest posture (%.2f, %.2f, %.2f) deg is %s: the smallest eigenvalue of the stiffness at rest "
                "Kt = K + K_o + dg/dq is %.4g N m/rad, along (alpha, beta, gamma) = (%.3f, %.3f, %.3f)",
                q[0], q[1], q[2], s.stable() ? "a stable equilibrium" : "not a stable equilibrium",
                s.min_stiffness_nm_per_rad, d[0], d[1], d[2]);
  return buf;
}

}  // namespace wristlab
