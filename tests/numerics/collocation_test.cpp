// Direct collocation (numerics/collocation.hpp) and the sparse Ipopt wrapper
// (numerics/sparse_nlp.hpp) on problems with known answers.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "wristlab/numerics/collocation.hpp"
#include "wristlab/numerics/local_function.hpp"
#include "wristlab/numerics/sparse_nlp.hpp"

namespace wristlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <int NIn, int NOut, class F>
std::shared_ptr<const LocalFunction> local(F f, bool affine = false) {
  return std::make_shared<AutoDiffFunction<NIn, NOut, F>>(std::move(f), affine);
}

// Rest to rest in a double integrator, x'' = u, x: 0 -> 1 in T = 1, min integral u^2.
// Solution x = 3 t^2 - 2 t^3, u = 6 - 12 t, cost 12.
OptimalControlProblem double_integrator() {
  OptimalControlProblem p;
  p.states = 2;
  p.controls = 1;
  p.duration = 1.0;
  p.dynamics = local<3, 2>([](const auto& z, auto& y) { y << z[1], z[2]; }, true);
  p.running_cost = local<3, 1>([](const auto& z, auto& y) { y[0] = z[2] * z[2]; });
  p.lower = Eigen::Vector3d::Constant(-kInf);
  p.upper = Eigen::Vector3d::Constant(kInf);
  p.initial_lower = Eigen::Vector3d(0, 0, -kInf);
  p.initial_upper = Eigen::Vector3d(0, 0, kInf);
  p.final_lower = Eigen::Vector3d(1, 0, -kInf);
  p.final_upper = Eigen::Vector3d(1, 0, kInf);
  return p;
}

Eigen::VectorXd zero_guess(double) { return Eigen::Vector3d::Zero(); }

TEST(Collocation, DoubleIntegratorIsExactWithHermiteSimpson) {
  for (HessianMode hm : {HessianMode::kExact, HessianMode::kLimitedMemory}) {
    SparseNlpOptions so;
    so.hessian = hm;
    const OptimalControlResult r = solve_optimal_control(double_integrator(), zero_guess, {8}, so);
    ASSERT_TRUE(r.summary.ok()) << r.summary.message;
    // The optimal state is a cubic and the control linear: Hermite-Simpson represents both
    // exactly and Simpson integrates u^2 (a quadratic) exactly, so only the solver's
    // tolerance (1e-10) remains.
    for (double t : {0.1, 0.37, 0.5, 0.81}) {
      EXPECT_NEAR(r.trajectory.state(t)[0], 3 * t * t - 2 * t * t * t, 1e-8) << t;
      EXPECT_NEAR(r.trajectory.control(t)[0], 6 - 12 * t, 1e-7) << t;
    }
    EXPECT_NEAR(r.cost, 12.0, 1e-8);
  }
}

TEST(Collocation, GradedGridKeepsTheExactAnswer) {
  // Unequal intervals change nothing for a cubic state and a linear control.
  CollocationOptions o;
  o.intervals = 7;
  o.grading = 0.8;
  const OptimalControlResult r = solve_optimal_control(double_integrator(), zero_guess, o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  EXPECT_LT(r.trajectory.nodes[1], 0.5 / 7);  // finer at the ends than equal steps
  for (double t : {0.03, 0.37, 0.5, 0.97}) {
    EXPECT_NEAR(r.trajectory.state(t)[0], 3 * t * t - 2 * t * t * t, 1e-8) << t;  // solver tolerance
    EXPECT_NEAR(r.trajectory.control(t)[0], 6 - 12 * t, 1e-7) << t;
  }
}

TEST(Collocation, TrapezoidalConvergesAtSecondOrder) {
  // The trapezoidal rule's piecewise-linear control misses u = 6 - 12 t by O(h^2) in the cost.
  double previous = 0.0;
  for (int n : {10, 20, 40}) {
    CollocationOptions o;
    o.intervals = n;
    o.transcription = Transcription::kTrapezoidal;
    const OptimalControlResult r = solve_optimal_control(double_integrator(), zero_guess, o);
    ASSERT_TRUE(r.summary.ok()) << r.summary.message;
    const double err = std::abs(r.cost - 12.0);
    if (previous > 0) {
      EXPECT_NEAR(previous / err, 4.0, 0.2) << n;  // 2^2 within 5 %
    }
    previous = err;
  }
}

// Two coupled nonlinear oscillators to a free end on the line x1 + x2 = 1; the quantity
// compared is x1(T), like Delta-PS is the free PS angle at the end.
OptimalControlProblem coupled() {
  OptimalControlProblem p;
  p.states = 4;
  p.controls = 2;
  p.duration = 1.0;
  p.dynamics = local<6, 4>([](const auto& z, auto& y) {
    using std::sin;
    y << z[1], z[4] - 30.0 * sin(z[0]) - 0.5 * z[1], z[3], z[5] - 10.0 * z[0] * z[2];
  });
  p.running_cost = local<6, 1>([](const auto& z, auto& y) {
    y[0] = z[4] * z[4] + 2.0 * z[5] * z[5] + 10.0 * z[0] * z[0] * z[2] * z[2];
  });
  p.final_constraint = local<6, 1>([](const auto& z, auto& y) { y[0] = z[0] + z[2] + 0.2 * z[0] * z[2] - 1.0; });
  using V = Eigen::Matrix<double, 6, 1>;
  p.lower = V::Constant(-kInf);
  p.upper = V::Constant(kInf);
  p.initial_lower = p.lower;
  p.initial_upper = p.upper;
  p.initial_lower.head(4).setZero();
  p.initial_upper.head(4).setZero();
  p.final_lower = p.lower;
  p.final_upper = p.upper;
  p.final_lower[1] = p.final_upper[1] = 0.0;
  p.final_lower[3] = p.final_upper[3] = 0.0;
  return p;
}

Eigen::VectorXd coupled_guess(double t) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  z[0] = z[2] = 0.5 * t * t * (3 - 2 * t);
  return z;
}

double coupled_end(Transcription tr, int n) {
  CollocationOptions o;
  o.intervals = n;
  o.transcription = tr;
  const OptimalControlResult r = solve_optimal_control(coupled(), coupled_guess, o);
  EXPECT_TRUE(r.summary.ok()) << r.summary.message;
  return r.trajectory.final_point()[0];
}

TEST(Collocation, ErrorFallsAtTheTranscriptionsOrder) {
  // Successive differences d(N) = y(N) - y(2N) of a quantity with error C h^p shrink by 2^p.
  struct Case {
    Transcription tr;
    double order;
    int n0;
  };
  for (const Case& c : {Case{Transcription::kHermiteSimpson, 4.0, 8}, Case{Transcription::kTrapezoidal, 2.0, 16}}) {
    const double y1 = coupled_end(c.tr, c.n0), y2 = coupled_end(c.tr, 2 * c.n0),
                 y3 = coupled_end(c.tr, 4 * c.n0), y4 = coupled_end(c.tr, 8 * c.n0);
    const double r1 = (y1 - y2) / (y2 - y3), r2 = (y2 - y3) / (y3 - y4);
    SCOPED_TRACE(to_string(c.tr));
    // The observed order log2(ratio) approaches p as h falls; within 0.3 of it on the finer pair.
    EXPECT_NEAR(std::log2(std::abs(r2)), c.order, 0.3) << r1 << " " << r2;
  }
}

TEST(Collocation, HermiteSimpsonAndTrapezoidalAgree) {
  // Two transcriptions of the same problem converge to the same answer; at these grids their
  // errors (C h^4 and C h^2, measured above) are below 1e-5.
  EXPECT_NEAR(coupled_end(Transcription::kHermiteSimpson, 32), coupled_end(Transcription::kTrapezoidal, 1024), 1e-5);
}

TEST(SparseNlp, DerivativesMatchFiniteDifferences) {
  CollocationOptions o;
  o.intervals = 5;
  for (Transcription tr : {Transcription::kHermiteSimpson, Transcription::kTrapezoidal}) {
    o.transcription = tr;
    CollocationNlp nlp(coupled(), o);
    // A point off the solution, with arbitrary multipliers.
    Eigen::VectorXd x = nlp.variables_of(coupled_guess);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += 0.1 * std::sin(1.7 * i);
    Eigen::VectorXd lambda(nlp.constraints());
    for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] = std::cos(0.9 * i);
    ASSERT_TRUE(nlp.has_hessian());
    const DerivativeCheck c = check_derivatives(nlp, x, lambda, 1e-6);
    // Central differences with h = 1e-6 are accurate to ~h^2 f''' + eps f / h ~ 1e-9 relative
    // to the derivatives' scale (~30 here); 1e-6 leaves room and still catches a wrong entry.
    EXPECT_LT(c.gradient, 1e-6);
    EXPECT_LT(c.jacobian, 1e-6 * std::max(1.0, c.jacobian_scale));
    EXPECT_LT(c.hessian, 1e-6 * std::max(1.0, c.hessian_scale));
    EXPECT_GT(c.hessian_scale, 1.0);  // the check looked at something
  }
}

TEST(SparseNlp, ReportsAnInfeasibleProblem) {
  // x(T) = 1 and x(T) = 2 at once: Ipopt must say it failed, not return a number as a success.
  OptimalControlProblem p = double_integrator();
  p.final_constraint = local<3, 1>([](const auto& z, auto& y) { y[0] = z[0] - 2.0; });
  const OptimalControlResult r = solve_optimal_control(p, zero_guess, {8});
  EXPECT_FALSE(r.summary.ok());
  EXPECT_NE(r.summary.message.find("Ipopt"), std::string::npos) << r.summary.message;
}

TEST(LocalFunction, AutoDiffMatchesTheAnalyticDerivatives) {
  const auto f = local<2, 1>([](const auto& z, auto& y) {
    using std::exp;
    using std::sin;
    y[0] = exp(z[0]) * sin(z[1]);
  });
  const double z[2] = {0.3, -1.1}, w = 2.0;
  double y, J[2], H[4];
  f->evaluate(z, &y, J);
  ASSERT_TRUE(f->weighted_hessian(z, &w, H));
  const double e = std::exp(z[0]), s = std::sin(z[1]), c = std::cos(z[1]);
  // Forward-mode AD is exact up to roundoff.
  EXPECT_NEAR(y, e * s, 1e-15);
  EXPECT_NEAR(J[0], e * s, 1e-15);
  EXPECT_NEAR(J[1], e * c, 1e-15);
  EXPECT_NEAR(H[0], w * e * s, 1e-14);
  EXPECT_NEAR(H[1], w * e * c, 1e-14);
  EXPECT_NEAR(H[2], w * e * c, 1e-14);
  EXPECT_NEAR(H[3], -w * e * s, 1e-14);
}

TEST(LocalFunction, SquaredResidualEqualsTheFullNestedHessian) {
  // r affine in its last two inputs; |r|^2 by both adapters: the same value, gradient and
  // Hessian to roundoff (the squared-residual form takes second derivatives over the first two
  // inputs alone and the mixed block from the affine inputs' coefficient; a wrong mixed or
  // affine block would differ by O(1)).
  const auto r = [](const auto& z, auto& y) {
    using std::cos;
    using std::sin;
    y[0] = sin(z[0]) * z[2] + z[1] * z[1] * z[3] + 0.5;
    y[1] = cos(z[1]) * z[3] - z[0] * z[2] + z[0] * z[1];
  };
  const auto sq = [r](const auto& z, auto& y) {
    using S = typename std::decay_t<decltype(z)>::Scalar;
    Eigen::Matrix<S, 2, 1> v;
    r(z, v);
    y[0] = v.squaredNorm();
  };
  // dr/d(z2, z3), the coefficient of the affine inputs.
  const auto coefficient = [](const auto& x, auto& A) {
    using std::cos;
    using std::sin;
    A(0, 0) = sin(x[0]);
    A(0, 1) = x[1] * x[1];
    A(1, 0) = -x[0];
    A(1, 1) = cos(x[1]);
  };
  const SquaredResidualFunction<4, 2, 2, decltype(r), decltype(coefficient)> a(r, coefficient);
  const AutoDiffFunction<4, 1, decltype(sq)> b(sq);
  const double z[4] = {0.3, -0.7, 1.1, 0.4}, w = 1.7;
  double ya, yb, ga[4], gb[4], Ha[16], Hb[16];
  a.evaluate(z, &ya, ga);
  b.evaluate(z, &yb, gb);
  ASSERT_TRUE(a.weighted_hessian(z, &w, Ha));
  ASSERT_TRUE(b.weighted_hessian(z, &w, Hb));
  EXPECT_NEAR(ya, yb, 1e-14);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ga[i], gb[i], 1e-13) << i;
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(Ha[i], Hb[i], 1e-13) << i;
}

TEST(LocalFunction, AffineTailEqualsTheFullSecondOrderDuals) {
  // f affine in its last two inputs, by AffineTailFunction (second derivatives over the first
  // two, the mixed block from the coefficient) and by AutoDiffFunction (over all four): the
  // same values, Jacobian and weighted Hessian to roundoff (1e-13 on entries of order 1).
  const auto f = [](const auto& z, auto& y) {
    using std::cos;
    using std::exp;
    using std::sin;
    y[0] = sin(z[0]) * z[2] + z[1] * z[1] * z[3] + exp(z[0] * z[1]);
    y[1] = cos(z[1]) * z[3] - z[0] * z[2] + z[0] * z[1];
    y[2] = z[0] * z[0] * z[1] * z[3] - z[2];
  };
  const auto coefficient = [](const auto& x, auto& A) {
    using std::cos;
    using std::sin;
    A(0, 0) = sin(x[0]);
    A(0, 1) = x[1] * x[1];
    A(1, 0) = -x[0];
    A(1, 1) = cos(x[1]);
    A(2, 0) = -1.0 + 0.0 * x[0];
    A(2, 1) = x[0] * x[0] * x[1];
  };
  const AffineTailFunction<4, 3, 2, decltype(f), decltype(coefficient)> a(f, coefficient);
  const AutoDiffFunction<4, 3, decltype(f)> b(f);
  const double z[4] = {0.3, -0.7, 1.1, 0.4}, w[3] = {1.7, -0.6, 2.3};
  double ya[3], yb[3], Ja[12], Jb[12], Ha[16], Hb[16];
  a.evaluate(z, ya, Ja);
  b.evaluate(z, yb, Jb);
  ASSERT_TRUE(a.weighted_hessian(z, w, Ha));
  ASSERT_TRUE(b.weighted_hessian(z, w, Hb));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ya[i], yb[i], 1e-14) << i;
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(Ja[i], Jb[i], 1e-13) << i;
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(Ha[i], Hb[i], 1e-13) << i;
}

TEST(LocalFunction, InputSquaresHasTheClosedFormDerivatives) {
  // z1^2 + z3^2: gradient 2 z on those inputs, Hessian 2 w on their diagonal, zero elsewhere
  // (exact in floating point).
  const InputSquaresFunction<4> f({1, 3});
  const double z[4] = {0.5, -0.75, 1.25, 0.25}, w = 1.5;  // binary fractions: exact arithmetic
  double y, g[4], H[16];
  f.evaluate(z, &y, g);
  ASSERT_TRUE(f.weighted_hessian(z, &w, H));
  EXPECT_EQ(y, 0.625);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], -1.5);
  EXPECT_EQ(g[3], 0.5);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(H[i], i == 5 || i == 15 ? 3.0 : 0.0) << i;
}

}  // namespace
}  // namespace wristlab
