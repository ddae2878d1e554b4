#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "wristlab/numerics/newton_krylov.hpp"

namespace wristlab {
namespace {

// A map g(v) = v* + M (v - v*) + 0.05 (v - v*)^2 (elementwise) with the fixed point v* by
// construction. M = U diag-block U^T has the eigenvalues the minimum-variance plans' map showed
// (docs/hypotheses.md): a real -4, a complex pair -1.25 +- 1.28i, and a cluster in [0, 0.7].
struct ExpansiveMap {
  Eigen::MatrixXd M;
  Eigen::VectorXd star;
  Eigen::VectorXd operator()(const Eigen::VectorXd& v) const {
    const Eigen::VectorXd e = v - star;
    return star + M * e + 0.05 * e.cwiseAbs2();
  }
};

ExpansiveMap expansive_map(int n) {
  Eigen::MatrixXd Q(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) Q(i, j) = std::sin(1.0 + i + 3.0 * j);
  const Eigen::MatrixXd U = Q.householderQr().householderQ();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  D(0, 0) = -4.0;
  D.block<2, 2>(1, 1) << -1.25, 1.28, -1.28, -1.25;
  for (int i = 3; i < n; ++i) D(i, i) = 0.7 * (i - 3) / (n - 4);
  ExpansiveMap g;
  g.M = U * D * U.transpose();
  g.star = Eigen::VectorXd::LinSpaced(n, 1.0, 3.0);
  return g;
}

TEST(NewtonKrylov, FindsTheFixedPointOfAMapWhoseIterationDiverges) {
  const int n = 12;
  const ExpansiveMap g = expansive_map(n);
  const Eigen::VectorXd v0 = g.star + 0.1 * Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  // The plain iteration moves away: the error's component along the eigenvalue -4 grows.
  Eigen::VectorXd v = v0;
  for (int k = 0; k < 10; ++k) v = g(v);
  EXPECT_GT((v - g.star).norm(), 100.0 * (v0 - g.star).norm());

  int calls = 0;
  const ResidualFunction F = [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    ++calls;
    f = g(x) - x;
    return true;
  };
  NewtonKrylovOptions o;
  o.relative_tolerance = 1e-12;
  const NewtonKrylovResult r = newton_krylov(F, v0, o);
  ASSERT_TRUE(r.converged) << r.message;
  // |F| <= 3e-12 and I - M has singular values >= 0.3, so |v - v*| <= 1e-11; 1e-10 leaves room
  // for the rounding of the differences.
  EXPECT_LT((r.x - g.star).cwiseAbs().maxCoeff(), 1e-10);
  // Inexact Newton from 0.1 away: error 0.1 -> ~1e-3 -> ~1e-7 -> ~1e-13 at the quadratic rate
  // (the forcing 1e-4 caps a step's gain at 1e-4): 3-4 steps, 6 allows for a backtrack.
  EXPECT_LE(r.newton_steps, 6);
  EXPECT_EQ(r.evaluations, calls);
}

TEST(NewtonKrylov, SolvesALinearSystemInTwoNewtonSteps) {
  // F(x) = A x - b: the difference products carry only rounding, eps |b| / h ~ 2e-9 of |b| with
  // h = 1e-7, so each Newton step (GMRES to 1e-12, at most n iterations) cuts the error by about
  // that factor: 1e-12 of |x| after the second step. A nonlinear F could not do it in 2.
  const int n = 8;
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = (i == j ? 4.0 : 0.0) + std::cos(2.0 * i + j);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const ResidualFunction F = [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    f = A * x - b;
    return true;
  };
  NewtonKrylovOptions o;
  o.forcing = 1e-12;
  o.relative_tolerance = 1e-12;
  const NewtonKrylovResult r = newton_krylov(F, Eigen::VectorXd::Zero(n), o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.newton_steps, 2);
  const Eigen::VectorXd exact = A.partialPivLu().solve(b);
  // The error is at most |A^-1|_2 times the residual, which the tolerance bounds (x2 rounding).
  const double inverse_norm = 1.0 / Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues().minCoeff();
  EXPECT_LT((r.x - exact).norm(), 2.0 * inverse_norm * std::sqrt(n) * 1e-12 * exact.cwiseAbs().maxCoeff());
}

TEST(NewtonKrylov, ReportsAStallAndAnUndefinedStartWithoutThrowing) {
  // x^2 + 1 = 0 has no real root: Newton's step cannot decrease |F| at x = 0 (F' = 0 there)
  // and the solve must say so rather than loop.
  const ResidualFunction no_root = [](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    f = x.cwiseAbs2().array() + 1.0;
    return true;
  };
  const NewtonKrylovResult stall = newton_krylov(no_root, Eigen::VectorXd::Zero(1));
  EXPECT_FALSE(stall.converged);
  EXPECT_FALSE(stall.message.empty());

  const ResidualFunction undefined = [](const Eigen::VectorXd&, Eigen::VectorXd&) { return false; };
  const NewtonKrylovResult r = newton_krylov(undefined, Eigen::VectorXd::Ones(3));
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("not defined at the first point"), std::string::npos);

  const ResidualFunction wrong_size = [](const Eigen::VectorXd&, Eigen::VectorXd& f) {
    f = Eigen::VectorXd::Zero(2);
    return true;
  };
  const NewtonKrylovResult sized = newton_krylov(wrong_size, Eigen::VectorXd::Ones(3));
  EXPECT_FALSE(sized.converged);
  EXPECT_NE(sized.message.find("2 elements for 3 unknowns"), std::string::npos);

  NewtonKrylovOptions one_step;
  one_step.max_newton_steps = 1;
  const ExpansiveMap g = expansive_map(12);
  const ResidualFunction F = [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    f = g(x) - x;
    return true;
  };
  const NewtonKrylovResult limited = newton_krylov(F, g.star + Eigen::VectorXd::Constant(12, 0.1), one_step);
  EXPECT_FALSE(limited.converged);
  EXPECT_NE(limited.message.find("max_newton_steps = 1"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
