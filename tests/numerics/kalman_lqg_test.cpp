#include "wristlab/numerics/kalman_lqg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The Riccati recursion and the Kalman filter below are the same mathematics as the solver's
// passes in other algebraic forms (Joseph forms, covariance form of the filter): they agree to
// rounding, ~1e-13 relative on these well-conditioned problems.
constexpr double kLqrTol = 1e-10;

// A test problem: two damped masses coupled by a spring, positions observed, both pushed
// (nx = 4, nu = 2, ny = 2), Euler-discretised with dt = 0.02, T = 40, the position of mass 1
// penalised at the end and a small running penalty on all states.
struct LqgProblem {
  MatrixXd A, B, C0, H, D0, E0, R, S1;
  std::vector<MatrixXd> C, D, Q;
  VectorXd X1;
};

LqgProblem coupled_masses(int T = 40) {
  const double dt = 0.02;
  MatrixXd Ac = MatrixXd::Zero(4, 4);
  Ac(0, 2) = Ac(1, 3) = 1.0;
  Ac(2, 0) = -20.0, Ac(2, 1) = 10.0, Ac(3, 0) = 10.0, Ac(3, 1) = -30.0;
  Ac(2, 2) = -1.0, Ac(3, 3) = -2.0;
  LqgProblem p;
  p.A = MatrixXd::Identity(4, 4) + dt * Ac;
  p.B = MatrixXd::Zero(4, 2);
  p.B(2, 0) = dt, p.B(3, 1) = dt, p.B(2, 1) = 0.3 * dt;
  p.C0 = 0.01 * MatrixXd::Identity(4, 4);
  p.C0(0, 1) = 0.004;
  p.H = MatrixXd::Zero(2, 4);
  p.H(0, 0) = p.H(1, 1) = 1.0;
  p.H(1, 2) = 0.1;
  p.D0 = 0.05 * MatrixXd::Identity(2, 2);
  p.E0 = MatrixXd::Zero(4, 4);
  p.R = 1e-4 * MatrixXd::Identity(2, 2);
  p.R(0, 1) = p.R(1, 0) = 2e-5;
  p.S1 = 1e-3 * MatrixXd::Identity(4, 4);
  p.X1 = VectorXd::Zero(4);
  p.X1 << 0.5, -0.2, 0.0, 0.1;
  MatrixXd running = 1e-3 * MatrixXd::Identity(4, 4);
  MatrixXd final = running;
  final(0, 0) += 10.0, final(2, 2) += 1.0;
  p.Q.assign(static_cast<std::size_t>(T), running);
  p.Q.back() = final;
  return p;
}

// Every kind of noise: control-dependent (two C_i), state-dependent sensory (one D_j) and internal.
LqgProblem noisy_masses(bool internal) {
  LqgProblem p = coupled_masses();
  MatrixXd C1 = MatrixXd::Zero(4, 2), C2 = MatrixXd::Zero(4, 2);
  C1(2, 0) = 0.5 * 0.02;  // 50 % signal-dependent noise on command 1 (B C_ref with C_ref = 0.5 e1 e1')
  C2(3, 1) = 0.3 * 0.02;
  p.C = {C1, C2};
  MatrixXd D1 = MatrixXd::Zero(2, 4);
  D1(0, 0) = 0.2, D1(1, 1) = 0.1;
  p.D = {D1};
  if (internal) p.E0 = 0.005 * MatrixXd::Identity(4, 4);
  return p;
}

KalmanLqgResult solve_lqg(const LqgProblem& p, const KalmanLqgOptions& o = {}) {
  return kalman_lqg(p.A, p.B, p.C, p.C0, p.H, p.D, p.D0, p.E0, p.Q, p.R, p.X1, p.S1, o);
}

double relative_difference(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(KalmanLqg, WithoutMultiplicativeOrInternalNoiseIsLqrAndTheKalmanFilter) {
  const LqgProblem p = coupled_masses();
  const KalmanLqgResult r = solve_lqg(p);
  ASSERT_TRUE(r.converged);
  const std::size_t T = p.Q.size();
  // Finite-horizon LQR, Joseph form: S_t = Q_t + L'RL + (A-BL)' S (A-BL).
  MatrixXd S = p.Q.back();
  for (std::size_t t = T - 1; t-- > 0;) {
    const MatrixXd L = (p.R + p.B.transpose() * S * p.B).inverse() * p.B.transpose() * S * p.A;
    EXPECT_LT(relative_difference(r.L[t], L), kLqrTol) << "L at t = " << t + 1;
    const MatrixXd Acl = p.A - p.B * L;
    S = p.Q[t] + L.transpose() * p.R * L + Acl.transpose() * S * Acl;
  }
  // Time-varying Kalman filter in predictor form, covariance form: measurement update of the
  // prior P_{t|t-1}, then the time update; K_t = A P H' (H P H' + V)^-1.
  MatrixXd Pk = p.S1;
  const MatrixXd V = p.D0 * p.D0.transpose(), W = p.C0 * p.C0.transpose();
  for (std::size_t t = 0; t + 1 < T; ++t) {
    const MatrixXd Sinn = p.H * Pk * p.H.transpose() + V;
    const MatrixXd Kf = Pk * p.H.transpose() * Sinn.inverse();  // filter gain of x_{t|t}
    EXPECT_LT(relative_difference(r.K[t], p.A * Kf), kLqrTol) << "K at t = " << t + 1;
    const MatrixXd posterior = (MatrixXd::Identity(4, 4) - Kf * p.H) * Pk;
    Pk = p.A * posterior * p.A.transpose() + W;
  }
}

TEST(KalmanLqg, ExpectedCostIsTheMonteCarloCostWithEveryNoise) {
  for (bool internal : {false, true}) {
    const LqgProblem p = noisy_masses(internal);
    KalmanLqgOptions o;
    o.simulate = 4000;
    o.seed = 7;
    const KalmanLqgResult r = solve_lqg(p, o);
    ASSERT_TRUE(r.converged) << "internal noise " << internal;
    // 3 standard errors of the trials' mean: a correct expected cost fails this 0.3 % of the time
    // for a given seed (the seed is fixed, so the test is deterministic).
    EXPECT_NEAR(r.simulated_cost, r.cost, 3.0 * r.simulated_cost_se) << "internal noise " << internal;
    EXPECT_GT(r.simulated_cost_se, 0.0);
    // The trials' mean movement is the closed loop's mean, within a few standard errors of the
    // final position (rough bound from the sample spread).
    MatrixXd final(4, o.simulate);
    for (int n = 0; n < o.simulate; ++n) final.col(n) = r.x[static_cast<std::size_t>(n)].col(p.Q.size() - 1);
    const VectorXd m = final.rowwise().mean();
    const double sd0 = std::sqrt((final.row(0).array() - m[0]).square().mean());
    EXPECT_NEAR(m[0], r.mean(0, r.mean.cols() - 1), 4.0 * sd0 / std::sqrt(o.simulate));
  }
}

TEST(KalmanLqg, CostDoesNotIncreaseWithoutInternalNoise) {
  const LqgProblem p = noisy_masses(false);
  const KalmanLqgResult r = solve_lqg(p);
  ASSERT_GE(r.cost_history.size(), 3u);  // the noise couples filter and controller: several passes
  for (std::size_t i = 1; i < r.cost_history.size(); ++i)
    // Rounding of the cost: ~1e-15 relative; allow 1e-12.
    EXPECT_LE(r.cost_history[i], r.cost_history[i - 1] * (1.0 + 1e-12)) << "pass " << i + 1;
}

TEST(KalmanLqg, MaxIterationsReturnsTheLastIterateFlagged) {
  KalmanLqgOptions o;
  o.max_iterations = 1;
  const KalmanLqgResult r = solve_lqg(noisy_masses(true), o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.L.size(), 39u);
}

TEST(KalmanLqg, AWarmStartReachesTheSamePairInFewerPasses) {
  const LqgProblem p = noisy_masses(true);
  const KalmanLqgResult cold = solve_lqg(p);
  KalmanLqgOptions o;
  o.initial_L = cold.L;
  const KalmanLqgResult warm = solve_lqg(p, o);
  EXPECT_LT(warm.iterations, cold.iterations);
  // Both stop within the default tolerance of the same fixed point: costs to ~1e-13 relative.
  EXPECT_NEAR(warm.cost, cold.cost, 1e-12 * cold.cost);
  o.initial_L.pop_back();
  EXPECT_THROW(solve_lqg(p, o), InputError);
}

TEST(KalmanLqg, TrialsDoNotDependOnTheThreadCount) {
  const LqgProblem p = noisy_masses(true);
  KalmanLqgOptions o;
  o.simulate = 50;
  o.threads = 1;
  const KalmanLqgResult one = solve_lqg(p, o);
  o.threads = 2;
  const KalmanLqgResult two = solve_lqg(p, o);
  EXPECT_EQ(one.simulated_cost, two.simulated_cost);
  for (std::size_t n = 0; n < one.x.size(); ++n) EXPECT_TRUE(one.x[n] == two.x[n]) << "trial " << n;
}

std::string lqg_error(const LqgProblem& p) {
  try {
    solve_lqg(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(KalmanLqg, RefusesBadArgumentsNamingThem) {
  LqgProblem p = coupled_masses(10);
  p.A = MatrixXd::Zero(4, 3);
  EXPECT_NE(lqg_error(p).find("A must be square"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.B = MatrixXd::Zero(3, 2);
  EXPECT_NE(lqg_error(p).find(": B must be"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.R(0, 0) = -1.0;
  EXPECT_NE(lqg_error(p).find("R must be positive definite"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.R(0, 1) = 1.0;
  EXPECT_NE(lqg_error(p).find("R must be symmetric"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.S1(1, 1) = -1.0;
  EXPECT_NE(lqg_error(p).find("S1 must be positive semidefinite"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.Q[3](0, 0) = -1.0;
  EXPECT_NE(lqg_error(p).find("Q[:, :, 3] must be positive semidefinite"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.C = {MatrixXd::Zero(4, 3)};
  EXPECT_NE(lqg_error(p).find("C[:, :, 0] must be 4 x 2"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.D = {MatrixXd::Zero(2, 3)};
  EXPECT_NE(lqg_error(p).find("D[:, :, 0] must be 2 x 4"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.D0 = MatrixXd::Zero(2, 3);
  EXPECT_NE(lqg_error(p).find("D0 must be 2 x 2"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.X1 = VectorXd::Zero(3);
  EXPECT_NE(lqg_error(p).find("X1 must have"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.Q.resize(1);
  EXPECT_NE(lqg_error(p).find("Q must hold T >= 2"), std::string::npos) << lqg_error(p);
  p = coupled_masses(10);
  p.E0(0, 0) = std::nan("");
  EXPECT_NE(lqg_error(p).find("E0 has a non-finite"), std::string::npos) << lqg_error(p);
}

// A time-varying problem: the coupled masses with a spring that stiffens and a second input
// that turns over the horizon (A_t, B_t and the control noise C_t all change with t).
struct VaryingLqgProblem {
  LqgProblem base;
  std::vector<MatrixXd> A, B;
  std::vector<std::vector<MatrixXd>> C;
};

VaryingLqgProblem varying_masses(bool noisy, int T = 40) {
  VaryingLqgProblem v;
  v.base = noisy ? noisy_masses(true) : coupled_masses(T);
  const double dt = 0.02;
  for (int t = 0; t + 1 < T; ++t) {
    const double s = static_cast<double>(t) / (T - 2);
    MatrixXd Ac = MatrixXd::Zero(4, 4);
    Ac(0, 2) = Ac(1, 3) = 1.0;
    Ac(2, 0) = -20.0 - 30.0 * s, Ac(2, 1) = 10.0 + 5.0 * s, Ac(3, 0) = 10.0, Ac(3, 1) = -30.0 + 10.0 * s * s;
    Ac(2, 2) = -1.0, Ac(3, 3) = -2.0 - s;
    v.A.push_back(MatrixXd::Identity(4, 4) + dt * Ac);
    MatrixXd B = MatrixXd::Zero(4, 2);
    B(2, 0) = dt * (1.0 + 0.5 * s), B(3, 1) = dt * std::cos(s), B(2, 1) = dt * std::sin(s);
    v.B.push_back(B);
    if (noisy) {
      MatrixXd C1 = MatrixXd::Zero(4, 2), C2 = MatrixXd::Zero(4, 2);
      C1.col(0) = 0.5 * B.col(0);  // signal-dependent noise on each command through B_t
      C2.col(1) = (0.2 + 0.2 * s) * B.col(1);
      v.C.push_back({C1, C2});
    }
  }
  return v;
}

KalmanLqgResult solve_varying(const VaryingLqgProblem& v, const KalmanLqgOptions& o = {}) {
  const LqgProblem& p = v.base;
  return kalman_lqg(v.A, v.B, v.C, p.C0, p.H, p.D, p.D0, p.E0, p.Q, p.R, p.X1, p.S1, o);
}

TEST(KalmanLqg, TimeVaryingWithoutMultiplicativeNoiseIsTimeVaryingLqrAndKalmanFilter) {
  const VaryingLqgProblem v = varying_masses(false);
  const LqgProblem& p = v.base;
  const KalmanLqgResult r = solve_varying(v);
  ASSERT_TRUE(r.converged);
  const std::size_t T = p.Q.size();
  // Time-varying finite-horizon LQR, Joseph form, written independently of the solver's passes.
  MatrixXd S = p.Q.back();
  for (std::size_t t = T - 1; t-- > 0;) {
    const MatrixXd& A = v.A[t];
    const MatrixXd& B = v.B[t];
    const MatrixXd L = (p.R + B.transpose() * S * B).inverse() * B.transpose() * S * A;
    EXPECT_LT(relative_difference(r.L[t], L), kLqrTol) << "L at t = " << t + 1;
    const MatrixXd Acl = A - B * L;
    S = p.Q[t] + L.transpose() * p.R * L + Acl.transpose() * S * Acl;
  }
  // Time-varying Kalman filter, predictor form, covariance form with A_t in the time update.
  MatrixXd Pk = p.S1;
  const MatrixXd V = p.D0 * p.D0.transpose(), W = p.C0 * p.C0.transpose();
  for (std::size_t t = 0; t + 1 < T; ++t) {
    const MatrixXd Sinn = p.H * Pk * p.H.transpose() + V;
    const MatrixXd Kf = Pk * p.H.transpose() * Sinn.inverse();
    EXPECT_LT(relative_difference(r.K[t], v.A[t] * Kf), kLqrTol) << "K at t = " << t + 1;
    const MatrixXd posterior = (MatrixXd::Identity(4, 4) - Kf * p.H) * Pk;
    Pk = v.A[t] * posterior * v.A[t].transpose() + W;
  }
  // The mean is the closed loop x_{t+1} = (A_t - B_t L_t) x_t from X1.
  VectorXd x = p.X1;
  for (std::size_t t = 0; t + 1 < T; ++t) x = (v.A[t] - v.B[t] * r.L[t]) * x;
  EXPECT_LT((r.mean.col(static_cast<Eigen::Index>(T) - 1) - x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(KalmanLqg, TimeVaryingExpectedCostIsTheMonteCarloCostWithEveryNoise) {
  const VaryingLqgProblem v = varying_masses(true);
  KalmanLqgOptions o;
  o.simulate = 4000;
  o.seed = 11;
  const KalmanLqgResult r = solve_varying(v, o);
  ASSERT_TRUE(r.converged);
  // 3 standard errors, as for the time-invariant problem (fixed seed: deterministic).
  EXPECT_NEAR(r.simulated_cost, r.cost, 3.0 * r.simulated_cost_se);
  EXPECT_GT(r.simulated_cost_se, 0.0);
}

TEST(KalmanLqg, TimeVaryingCallWithConstantMatricesIsTheTimeInvariantCall) {
  const LqgProblem p = noisy_masses(true);
  const std::size_t steps = p.Q.size() - 1;
  const std::vector<MatrixXd> A(steps, p.A), B(steps, p.B);
  const std::vector<std::vector<MatrixXd>> C(steps, p.C);
  const KalmanLqgResult a = solve_lqg(p);
  const KalmanLqgResult b = kalman_lqg(A, B, C, p.C0, p.H, p.D, p.D0, p.E0, p.Q, p.R, p.X1, p.S1);
  // The same arithmetic in the same order: identical.
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.iterations, b.iterations);
  for (std::size_t t = 0; t < steps; ++t) EXPECT_TRUE(a.L[t] == b.L[t]) << t;
}

std::string varying_lqg_error(const VaryingLqgProblem& v) {
  try {
    solve_varying(v);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(KalmanLqg, TimeVaryingRefusesBadArgumentsNamingThem) {
  VaryingLqgProblem v = varying_masses(true);
  v.A.pop_back();
  EXPECT_NE(varying_lqg_error(v).find("A must hold T-1 = 39"), std::string::npos) << varying_lqg_error(v);
  v = varying_masses(true);
  v.A[3] = MatrixXd::Zero(4, 3);
  EXPECT_NE(varying_lqg_error(v).find("A[3] must be 4 x 4"), std::string::npos) << varying_lqg_error(v);
  v = varying_masses(true);
  v.B[5] = MatrixXd::Zero(4, 3);
  EXPECT_NE(varying_lqg_error(v).find("B[5] must be 4 x 2"), std::string::npos) << varying_lqg_error(v);
  v = varying_masses(true);
  v.C[2].pop_back();
  EXPECT_NE(varying_lqg_error(v).find("C[2] must hold nc = 2"), std::string::npos) << varying_lqg_error(v);
  v = varying_masses(true);
  v.C[7][1] = MatrixXd::Zero(3, 2);
  EXPECT_NE(varying_lqg_error(v).find("C[7][1] must be 4 x 2"), std::string::npos) << varying_lqg_error(v);
  v = varying_masses(true);
  v.B[1](0, 0) = std::nan("");
  EXPECT_NE(varying_lqg_error(v).find("B[1] has a non-finite"), std::string::npos) << varying_lqg_error(v);
}

}  // namespace
}  // namespace wristlab
