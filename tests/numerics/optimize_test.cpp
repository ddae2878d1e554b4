#include "wristlab/numerics/optimize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wristlab {
namespace {

// Brent resolves a minimum from function values to about sqrt(eps) relative in x.
constexpr double kMinimumTolerance = 1e-7;
// Roots are resolved to the requested x tolerance (1e-12) plus a few ulps.
constexpr double kRootTolerance = 1e-11;
// SQP and interior-point solutions of smooth convex problems: KKT tolerances near 1e-10.
constexpr double kNlpTolerance = 1e-7;

TEST(BrentMinimize, FindsTheMinimumOfAParabola) {
  int calls = 0;
  const auto f = [&](double x) {
    ++calls;
    return (x - 0.3) * (x - 0.3) + 2.0;
  };
  const ScalarMinimum m = brent_minimize(f, -1.0, 2.0, 1e-12, 100);
  EXPECT_TRUE(m.summary.ok()) << m.summary.message;
  EXPECT_NEAR(m.x, 0.3, kMinimumTolerance);
  EXPECT_NEAR(m.value, 2.0, 1e-14);
  EXPECT_EQ(m.summary.evaluations, calls);
}

TEST(MinimizeScalarGlobal, PicksTheLowerOfTwoWells) {
  // (x^2 - 1)^2 + 0.2 x: wells near -1 (lower) and +1. The exact minimiser solves
  // 4 x (x^2 - 1) + 0.2 = 0; Newton from -1 gives it independently.
  const auto f = [](double x) { return (x * x - 1.0) * (x * x - 1.0) + 0.2 * x; };
  double xs = -1.0;
  for (int i = 0; i < 50; ++i) xs -= (4 * xs * (xs * xs - 1) + 0.2) / (12 * xs * xs - 4);
  const ScalarMinimum m = minimize_scalar_global(f, -2.0, 2.0);
  EXPECT_TRUE(m.summary.ok()) << m.summary.message;
  EXPECT_EQ(m.local_minima, 2);
  EXPECT_NEAR(m.x, xs, kMinimumTolerance);
}

TEST(MinimizeScalarGlobal, HandlesAMinimumAtTheEndAndUndefinedRegions) {
  // Undefined (NaN) left of -0.5; decreasing towards the right end.
  const auto f = [](double x) { return x < -0.5 ? std::nan("") : -x; };
  const ScalarMinimum m = minimize_scalar_global(f, -1.0, 1.0);
  EXPECT_NEAR(m.x, 1.0, kMinimumTolerance);
  const ScalarMinimum none = minimize_scalar_global([](double) { return std::nan(""); }, 0, 1);
  EXPECT_EQ(none.summary.status, SolverStatus::kFailed);
  EXPECT_NE(none.summary.message.find("not finite"), std::string::npos);
}

TEST(MinimizeScalarGlobal, RefusesBadOptions) {
  ScanOptions o;
  o.scan_points = 2;
  const ScalarMinimum m = minimize_scalar_global([](double x) { return x * x; }, -1, 1, o);
  EXPECT_EQ(m.summary.status, SolverStatus::kFailed);
  EXPECT_NE(m.summary.message.find("scan_points (2)"), std::string::npos);
}

TEST(FindRoots, FindsEveryRootOfTheCosine) {
  const ScalarRoots r = find_roots([](double x) { return std::cos(x); }, 0.0, 10.0);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  ASSERT_EQ(r.roots.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.roots[k], (k + 0.5) * std::numbers::pi, kRootTolerance);
}

TEST(FindRoots, ReportsNoSignChange) {
  const ScalarRoots r = find_roots([](double x) { return 1.0 + x * x; }, -1.0, 1.0);
  EXPECT_EQ(r.summary.status, SolverStatus::kFailed);
  EXPECT_TRUE(r.roots.empty());
}

// min (x - 1)^2 + (y - 2)^2 + (z + 1)^2  s.t.  x + y + z = 1 (a projection onto a plane).
NlpProblem equality_problem(bool analytic) {
  NlpProblem p;
  p.lower = NlpVector::Constant(3, -10.0);
  p.upper = NlpVector::Constant(3, 10.0);
  p.objective.value = [](const NlpVector& x) {
    return (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2) + (x[2] + 1) * (x[2] + 1);
  };
  NlpFunction h;
  h.value = [](const NlpVector& x) { return x[0] + x[1] + x[2] - 1.0; };
  if (analytic) {
    p.objective.gradient = [](const NlpVector& x, NlpVector& g) {
      g.resize(3);
      g << 2 * (x[0] - 1), 2 * (x[1] - 2), 2 * (x[2] + 1);
    };
    h.gradient = [](const NlpVector&, NlpVector& g) { g = NlpVector::Ones(3); };
  }
  p.equalities.push_back(h);
  return p;
}

TEST(Nlp, BothSolversSolveAnEqualityConstrainedQuadraticExactly) {
  // Projection of (1, 2, -1) onto x + y + z = 1: (1, 2, -1) + (1 - 2)/3 (1, 1, 1).
  const Eigen::Vector3d expected(1 - 1.0 / 3, 2 - 1.0 / 3, -1 - 1.0 / 3);
  for (bool analytic : {true, false}) {
    for (NlpSolver s : {NlpSolver::kSlsqp, NlpSolver::kIpopt}) {
      const NlpResult r = solve_nlp(s, equality_problem(analytic), NlpVector::Zero(3));
      SCOPED_TRACE(std::string(to_string(s)) + (analytic ? " analytic" : " central differences"));
      EXPECT_TRUE(r.summary.ok()) << r.summary.message;
      EXPECT_GT(r.summary.iterations, 0);
      EXPECT_GT(r.summary.evaluations, 0);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], expected[i], kNlpTolerance);
    }
  }
}

TEST(Nlp, ActiveInequalityAndBound) {
  // min (x - 2)^2 + (y - 2)^2 s.t. x^2 + y^2 <= 1, y <= 0.5: the disc's boundary point with
  // y = 0.5 (both active, by symmetry of the objective x = sqrt(1 - 0.25)).
  NlpProblem p;
  p.lower = NlpVector::Constant(2, -5.0);
  p.upper = NlpVector(2);
  p.upper << 5.0, 0.5;
  p.objective.value = [](const NlpVector& x) {
    return (x[0] - 2) * (x[0] - 2) + (x[1] - 2) * (x[1] - 2);
  };
  NlpFunction c;
  c.value = [](const NlpVector& x) { return x.squaredNorm() - 1.0; };
  p.inequalities.push_back(c);
  for (NlpSolver s : {NlpSolver::kSlsqp, NlpSolver::kIpopt}) {
    const NlpResult r = solve_nlp(s, p, NlpVector::Zero(2));
    SCOPED_TRACE(to_string(s));
    EXPECT_TRUE(r.summary.ok()) << r.summary.message;
    EXPECT_NEAR(r.x[0], std::sqrt(0.75), kNlpTolerance);
    EXPECT_NEAR(r.x[1], 0.5, kNlpTolerance);
    EXPECT_LE(r.max_violation, 1e-8);
  }
}

TEST(Nlp, RosenbrockFromTheUsualStart) {
  NlpProblem p;
  p.lower = NlpVector::Constant(2, -5.0);
  p.upper = NlpVector::Constant(2, 5.0);
  p.objective.value = [](const NlpVector& x) {
    return 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1 - x[0]) * (1 - x[0]);
  };
  NlpVector x0(2);
  x0 << -1.2, 1.0;
  for (NlpSolver s : {NlpSolver::kSlsqp, NlpSolver::kIpopt}) {
    const NlpResult r = solve_nlp(s, p, x0);
    SCOPED_TRACE(to_string(s));
    EXPECT_TRUE(r.summary.ok()) << r.summary.message;
    EXPECT_NEAR(r.x[0], 1.0, 1e-5);  // ill-conditioned valley: looser
    EXPECT_NEAR(r.x[1], 1.0, 1e-5);
  }
}

TEST(Nlp, IpoptIsQuiet) {
  testing::internal::CaptureStdout();
  const NlpResult r = solve_ipopt(equality_problem(true), NlpVector::Zero(3));
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(r.summary.ok());
  EXPECT_EQ(out, "");
}

TEST(Nlp, ReportsInfeasibleProblems) {
  // x >= 2 by bounds but x <= 1 by a constraint.
  NlpProblem p;
  p.lower = NlpVector::Constant(1, 2.0);
  p.upper = NlpVector::Constant(1, 5.0);
  p.objective.value = [](const NlpVector& x) { return x[0]; };
  NlpFunction c;
  c.value = [](const NlpVector& x) { return x[0] - 1.0; };
  p.inequalities.push_back(c);
  for (NlpSolver s : {NlpSolver::kSlsqp, NlpSolver::kIpopt}) {
    const NlpResult r = solve_nlp(s, p, NlpVector::Constant(1, 3.0));
    SCOPED_TRACE(to_string(s));
    EXPECT_FALSE(r.summary.ok());
    EXPECT_GT(r.max_violation, 0.5);
  }
}

TEST(Nlp, RefusesMismatchedBounds) {
  NlpProblem p = equality_problem(true);
  p.lower = NlpVector::Zero(2);
  const NlpResult r = solve_slsqp(p, NlpVector::Zero(3));
  EXPECT_EQ(r.summary.status, SolverStatus::kFailed);
  EXPECT_NE(r.summary.message.find("bounds"), std::string::npos);
}

TEST(NlpGradient, CentralDifferencesMatchTheAnalyticGradient) {
  NlpFunction f;
  f.value = [](const NlpVector& x) { return std::sin(x[0]) * std::exp(x[1]); };
  NlpVector x(2), g;
  x << 0.7, -0.3;
  int evals = 0;
  nlp_gradient(f, x, 1e-6, g, &evals);
  EXPECT_EQ(evals, 4);
  EXPECT_NEAR(g[0], std::cos(0.7) * std::exp(-0.3), 1e-9);  // O(h^2) + roundoff eps/h
  EXPECT_NEAR(g[1], std::sin(0.7) * std::exp(-0.3), 1e-9);
}

}  // namespace
}  // namespace wristlab
