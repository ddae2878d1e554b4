#include "wristlab/numerics/nlp.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <string>

namespace wristlab {
namespace {

using test::equality_problem;

// SQP and interior-point solutions of smooth convex problems: KKT tolerances near 1e-10.
constexpr double kNlpTolerance = 1e-7;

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
