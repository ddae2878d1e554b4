#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "wristlab/numerics/anderson_mixing.hpp"

namespace wristlab {
namespace {

// g(v) = M v + b with M symmetric, eigenvalues in [-0.9, 0.9]: a contraction whose fixed point
// v* = (I - M)^-1 b is known in closed form.
struct LinearMap {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  Eigen::VectorXd fixed_point() const {
    return (Eigen::MatrixXd::Identity(M.rows(), M.cols()) - M).partialPivLu().solve(b);
  }
};

LinearMap contraction(int n) {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) Q(i, j) = std::sin(1.0 + i + 3.0 * j);
  const Eigen::MatrixXd U = Q.householderQr().householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig[i] = -0.9 + 1.8 * i / (n - 1);
  LinearMap g;
  g.M = U * eig.asDiagonal() * U.transpose();
  g.b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  return g;
}

// Iterations until |v - v*| <= 1e-10 |v*|, or `limit` when not reached.
int iterations_to_fixed_point(const LinearMap& g, int memory, int limit) {
  AndersonMixing mixing(memory, 1.0);
  const Eigen::VectorXd star = g.fixed_point();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(g.b.size());
  for (int k = 0; k < limit; ++k) {
    if ((v - star).norm() <= 1e-10 * star.norm()) return k;
    v = mixing.next(v, g.M * v + g.b);
  }
  return limit;
}

TEST(AndersonMixing, ReachesTheFixedPointOfALinearMapFarSoonerThanThePlainIteration) {
  // On a linear map, Anderson mixing with memory >= n spans the Krylov space like GMRES, which
  // ends in n + 1 steps in exact arithmetic (Walker & Ni 2011); 3 n leaves room for rounding and
  // for the restarts on a growing residual. The plain iteration contracts by 0.9 a step: 1e-10
  // takes log(1e-10) / log(0.9) = 219 steps, so it cannot pass the same bound.
  const int n = 6;
  const LinearMap g = contraction(n);
  EXPECT_LE(iterations_to_fixed_point(g, n, 500), 3 * n);
  EXPECT_GT(iterations_to_fixed_point(g, 0, 500), 200);
}

TEST(AndersonMixing, WithoutMemoryItIsTheDampedIteration) {
  // memory 0: v + beta (g(v) - v), exactly.
  AndersonMixing mixing(0, 0.5);
  const Eigen::Vector3d v(1.0, -2.0, 0.5), gv(3.0, 0.0, -1.5);
  EXPECT_EQ(mixing.next(v, gv), Eigen::VectorXd(v + 0.5 * (gv - v)));
}

}  // namespace
}  // namespace wristlab
