#include "wristlab/numerics/minimum_variance.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The bound on the mean constraints: the closed form meets them to rounding (~1e-14).
constexpr double kMeanConstraintTol = 1e-10;

// Double integrator (position, velocity) with dt = 0.01: the plant of Harris & Wolpert's Figure 2
// without its muscle filter.
struct MvPlant {
  MatrixXd A, B;
};

MvPlant mv_double_integrator(double dt = 0.01) {
  MvPlant p;
  p.A = MatrixXd::Identity(2, 2);
  p.A(0, 1) = dt;
  p.B = MatrixXd::Zero(2, 1);
  p.B(1, 0) = dt;
  return p;
}

// Two joints with a first-order force filter each (positions, velocities, forces; nx = 6,
// nu = 2), damped and coupled through the inertia: a small stand-in for the wrist.
MvPlant filtered_two_joint(double dt = 0.01) {
  MatrixXd Ac = MatrixXd::Zero(6, 6), Bc = MatrixXd::Zero(6, 2);
  Ac.block(0, 2, 2, 2) = MatrixXd::Identity(2, 2);
  MatrixXd Minv(2, 2);
  Minv << 1.0, -0.3, -0.3, 0.8;
  MatrixXd K(2, 2), Bd(2, 2);
  K << 5.0, 1.0, 1.0, 3.0;
  Bd << 0.5, 0.0, 0.0, 0.2;
  Ac.block(2, 0, 2, 2) = -Minv * K;
  Ac.block(2, 2, 2, 2) = -Minv * Bd;
  Ac.block(2, 4, 2, 2) = Minv;
  Ac.block(4, 4, 2, 2) = -25.0 * MatrixXd::Identity(2, 2);
  Bc.block(4, 0, 2, 2) = 25.0 * MatrixXd::Identity(2, 2);
  MvPlant p;
  p.A = MatrixXd::Identity(6, 6) + dt * Ac;
  p.B = dt * Bc;
  return p;
}

// The objective from first principles: propagate the covariance of the noisy plant forward
// (independent of the solver's weights), and sum tr(P Cov P') over the hold.
double held_variance(const MvPlant& p, const MatrixXd& u, double k, int T, int hold, const MatrixXd& P) {
  MatrixXd cov = MatrixXd::Zero(p.A.rows(), p.A.rows());
  double total = 0.0;
  for (int t = 0; t < T; ++t) {
    if (t >= T - hold) total += (P * cov * P.transpose()).trace();
    if (t + 1 < T) {
      MatrixXd w = MatrixXd::Zero(p.B.cols(), p.B.cols());
      for (Eigen::Index j = 0; j < p.B.cols(); ++j) w(j, j) = k * u(j, t) * u(j, t);
      cov = p.A * cov * p.A.transpose() + p.B * w * p.B.transpose();
    }
  }
  return total;
}

// The mean movement of commands u from x0.
MatrixXd mean_movement(const MvPlant& p, const MatrixXd& u, const VectorXd& x0) {
  MatrixXd x(p.A.rows(), u.cols() + 1);
  x.col(0) = x0;
  for (Eigen::Index t = 0; t < u.cols(); ++t) x.col(t + 1) = p.A * x.col(t) + p.B * u.col(t);
  return x;
}

// The rest posture (positions q, zero velocity) of the filtered plant and its holding force.
VectorXd filtered_rest(const VectorXd& q) {
  MatrixXd K(2, 2);
  K << 5.0, 1.0, 1.0, 3.0;
  VectorXd x(6);
  x << q, VectorXd::Zero(2), K * q;
  return x;
}

TEST(MinimumVariance, MeetsItsMeanConstraintsAndCovarianceIsTheForwardOne) {
  const MvPlant p = filtered_two_joint();
  const int T = 51, hold = 11;
  const double k = 0.02;
  VectorXd q(2);
  q << 0.3, -0.2;
  const VectorXd goal = filtered_rest(q);
  const MinimumVarianceResult r = minimum_variance(p.A, p.B, k, VectorXd::Zero(6), goal, T, hold);
  const MatrixXd x = mean_movement(p, r.u, VectorXd::Zero(6));
  for (int t = T - hold; t < T; ++t) EXPECT_LT((x.col(t) - goal).cwiseAbs().maxCoeff(), kMeanConstraintTol) << "t = " << t + 1;
  EXPECT_LT((x - r.mean).cwiseAbs().maxCoeff(), 1e-12);  // the returned mean is that movement
  // The returned objective is the forward-propagated one (same sum, other order: ~1e-15 relative).
  EXPECT_NEAR(r.objective, held_variance(p, r.u, k, T, hold, MatrixXd::Identity(6, 6)), 1e-12 * r.objective);
  EXPECT_LT(r.constraint_residual, kMeanConstraintTol);
}

TEST(MinimumVariance, NoRandomFeasiblePerturbationDoesBetter) {
  const MvPlant p = filtered_two_joint();
  const int T = 41, hold = 6;
  const double k = 0.01;
  MatrixXd P = MatrixXd::Zero(2, 6);  // positions only held
  P(0, 0) = P(1, 1) = 1.0;
  VectorXd q(2);
  q << -0.4, 0.25;
  const VectorXd goal = filtered_rest(q);
  const MinimumVarianceResult r = minimum_variance(p.A, p.B, k, VectorXd::Zero(6), goal, T, hold, P);
  const double best = held_variance(p, r.u, k, T, hold, P);
  // The feasible directions: the null space of the held positions' dependence on the commands,
  // built here from the plant's impulse responses (not from the solver).
  const Eigen::Index nu = 2, steps = T - 1;
  MatrixXd G = MatrixXd::Zero(2 * hold, nu * steps);
  for (int i = T - hold; i < T; ++i) {
    MatrixXd Ak_B = p.B;
    for (int s = i - 1; s >= 0; --s) {
      G.block(2 * (i - (T - hold)), nu * s, 2, nu) = P * Ak_B;
      Ak_B = p.A * Ak_B;
    }
  }
  const MatrixXd N = Eigen::FullPivLU<MatrixXd>(G).kernel();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z;
  const double u_scale = r.u.cwiseAbs().maxCoeff();
  for (int trial = 0; trial < 1000; ++trial) {
    VectorXd c(N.cols());
    for (Eigen::Index j = 0; j < c.size(); ++j) c[j] = z(rng);
    // Perturbations from 1e-4 to 1 of the commands' size.
    const double size = u_scale * std::pow(10.0, -4.0 + 4.0 * (trial % 5) / 4.0);
    const VectorXd d = N * c * (size / (N * c).cwiseAbs().maxCoeff());
    MatrixXd u = r.u;
    u += Eigen::Map<const MatrixXd>(d.data(), nu, steps);
    // Still feasible (to rounding of the perturbation), and no better: the objective is a convex
    // quadratic whose minimum the plan is; the margin is the rounding of the objective.
    const MatrixXd x = mean_movement(p, u, VectorXd::Zero(6));
    ASSERT_LT((P * x.col(T - 1) - P * goal).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_GE(held_variance(p, u, k, T, hold, P), best * (1.0 - 1e-12)) << "perturbation " << trial;
  }
}

TEST(MinimumVariance, DoubleIntegratorVelocityIsBellShaped) {
  // Harris & Wolpert (1998), Figure 2: the minimum-variance movement's velocity is a single,
  // nearly symmetric bell. Full state (position, velocity) held over the last 10 points.
  const MvPlant p = mv_double_integrator();
  const int T = 61, hold = 11;
  VectorXd goal(2);
  goal << 1.0, 0.0;
  const MinimumVarianceResult r = minimum_variance(p.A, p.B, 1.0, VectorXd::Zero(2), goal, T, hold);
  const int moving = T - hold + 1;  // x_1 .. the first held point
  VectorXd v = r.mean.row(1).head(moving).transpose();
  int maxima = 0;
  for (int t = 1; t + 1 < moving; ++t) maxima += v[t] > v[t - 1] && v[t] >= v[t + 1];
  EXPECT_EQ(maxima, 1);
  Eigen::Index peak = 0;
  v.maxCoeff(&peak);
  const double at = static_cast<double>(peak) / (moving - 1);
  EXPECT_GE(at, 0.4);
  EXPECT_LE(at, 0.6);
  const VectorXd rv = v.reverse();
  const VectorXd a = v.array() - v.mean(), b = rv.array() - rv.mean();
  EXPECT_GE(a.dot(b) / (a.norm() * b.norm()), 0.9);
}

TEST(MinimumVariance, PlanDoesNotDependOnKAndVarianceScalesWithIt) {
  const MvPlant p = mv_double_integrator();
  VectorXd goal(2);
  goal << 1.0, 0.0;
  const MinimumVarianceResult a = minimum_variance(p.A, p.B, 1.0, VectorXd::Zero(2), goal, 31, 6);
  const MinimumVarianceResult b = minimum_variance(p.A, p.B, 4.0, VectorXd::Zero(2), goal, 31, 6);
  EXPECT_LT((a.u - b.u).cwiseAbs().maxCoeff(), 1e-12 * a.u.cwiseAbs().maxCoeff());
  EXPECT_NEAR(b.objective, 4.0 * a.objective, 1e-12 * b.objective);
}

std::string mv_error(const MvPlant& p, double k, const VectorXd& x0, const VectorXd& goal, int T, int hold,
                     const std::optional<MatrixXd>& P = std::nullopt) {
  try {
    minimum_variance(p.A, p.B, k, x0, goal, T, hold, P);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MinimumVariance, RefusesBadArgumentsNamingThem) {
  const MvPlant p = mv_double_integrator();
  const VectorXd z = VectorXd::Zero(2);
  VectorXd goal(2);
  goal << 1.0, 0.0;
  EXPECT_NE(mv_error(p, 0.0, z, goal, 31, 5).find("k must be finite and > 0"), std::string::npos);
  EXPECT_NE(mv_error(p, -1.0, z, goal, 31, 5).find("k must be"), std::string::npos);
  EXPECT_NE(mv_error(p, 1.0, z, goal, 31, 31).find("hold must be in [1, T-1]"), std::string::npos);
  EXPECT_NE(mv_error(p, 1.0, z, goal, 31, 0).find("hold must be"), std::string::npos);
  EXPECT_NE(mv_error(p, 1.0, z, goal, 1, 1).find("T must be >= 2"), std::string::npos);
  EXPECT_NE(mv_error(p, 1.0, VectorXd::Zero(3), goal, 31, 5).find("x0 must have"), std::string::npos);
  EXPECT_NE(mv_error(p, 1.0, z, VectorXd::Zero(1), 31, 5).find("x_goal must have"), std::string::npos);
  EXPECT_NE(mv_error(p, 1.0, z, goal, 31, 5, MatrixXd::Identity(3, 3)).find("P must be"), std::string::npos);
  MvPlant bad = p;
  bad.A = MatrixXd::Zero(2, 3);
  EXPECT_NE(mv_error(bad, 1.0, z, goal, 31, 5).find("A must be square"), std::string::npos);
  bad = p;
  bad.B = MatrixXd::Zero(3, 1);
  EXPECT_NE(mv_error(bad, 1.0, z, goal, 31, 5).find("B must be"), std::string::npos);
  // A moving state cannot be held: velocity 1 at rest over two points is inconsistent.
  VectorXd moving(2);
  moving << 0.0, 1.0;
  EXPECT_NE(mv_error(p, 1.0, z, moving, 31, 5).find("x_goal cannot be held"), std::string::npos);
}

// A time-varying affine plant: the filtered two joints with a stiffness that grows, an input
// gain that grows and a drift c_t (e.g. a nonlinear plant linearised along a movement).
struct TvPlant {
  std::vector<MatrixXd> A, B;
  std::vector<VectorXd> c;
};

TvPlant varying_two_joint(int T, double dt = 0.01) {
  TvPlant p;
  for (int t = 0; t + 1 < T; ++t) {
    const double s = static_cast<double>(t) / (T - 2);
    MatrixXd Ac = MatrixXd::Zero(6, 6), Bc = MatrixXd::Zero(6, 2);
    Ac.block(0, 2, 2, 2) = MatrixXd::Identity(2, 2);
    MatrixXd Minv(2, 2), K(2, 2), Bd(2, 2);
    Minv << 1.0, -0.3 * (1.0 - s), -0.3 * (1.0 - s), 0.8;
    K << 5.0 * (1.0 + s), 1.0, 1.0, 3.0 + s * s;
    Bd << 0.5, 0.0, 0.0, 0.2;
    Ac.block(2, 0, 2, 2) = -Minv * K;
    Ac.block(2, 2, 2, 2) = -Minv * Bd;
    Ac.block(2, 4, 2, 2) = Minv;
    Ac.block(4, 4, 2, 2) = -25.0 * MatrixXd::Identity(2, 2);
    Bc.block(4, 0, 2, 2) = 25.0 * (1.0 + 0.3 * s) * MatrixXd::Identity(2, 2);
    p.A.push_back(MatrixXd::Identity(6, 6) + dt * Ac);
    p.B.push_back(dt * Bc);
    VectorXd c = VectorXd::Zero(6);
    c[2] = 0.1 * dt, c[3] = -0.05 * s * dt;
    p.c.push_back(c);
  }
  return p;
}

// The mean movement and the held variance of commands u on the time-varying plant, propagated
// forward from first principles.
MatrixXd tv_mean_movement(const TvPlant& p, const MatrixXd& u, const VectorXd& x0) {
  MatrixXd x(6, u.cols() + 1);
  x.col(0) = x0;
  for (Eigen::Index t = 0; t < u.cols(); ++t) {
    const auto k = static_cast<std::size_t>(t);
    x.col(t + 1) = p.A[k] * x.col(t) + p.B[k] * u.col(t) + p.c[k];
  }
  return x;
}

double tv_held_variance(const TvPlant& p, const MatrixXd& u, double k, int T, int hold, const MatrixXd& P) {
  MatrixXd cov = MatrixXd::Zero(6, 6);
  double total = 0.0;
  for (int t = 0; t < T; ++t) {
    if (t >= T - hold) total += (P * cov * P.transpose()).trace();
    if (t + 1 < T) {
      const auto s = static_cast<std::size_t>(t);
      const MatrixXd w = (k * u.col(t).array().square()).matrix().asDiagonal();
      cov = p.A[s] * cov * p.A[s].transpose() + p.B[s] * w * p.B[s].transpose();
    }
  }
  return total;
}

TEST(MinimumVariance, TimeVaryingAffineMeetsItsConstraintsAndNoPerturbationDoesBetter) {
  const int T = 41, hold = 6;
  const TvPlant p = varying_two_joint(T);
  const double k = 0.01;
  MatrixXd P = MatrixXd::Zero(2, 6);  // positions held
  P(0, 0) = P(1, 1) = 1.0;
  VectorXd goal = VectorXd::Zero(6);
  goal.head(2) << -0.4, 0.25;
  const MinimumVarianceResult r = minimum_variance(p.A, p.B, p.c, k, VectorXd::Zero(6), goal, T, hold, P);
  const MatrixXd x = tv_mean_movement(p, r.u, VectorXd::Zero(6));
  for (int t = T - hold; t < T; ++t)
    EXPECT_LT((P * (x.col(t) - goal)).cwiseAbs().maxCoeff(), kMeanConstraintTol) << "t = " << t + 1;
  EXPECT_LT((x - r.mean).cwiseAbs().maxCoeff(), 1e-12);
  const double best = tv_held_variance(p, r.u, k, T, hold, P);
  // The objective reported is the forward-propagated one (same sums, other order).
  EXPECT_NEAR(r.objective, best, 1e-12 * best);
  // Feasible directions: the null space of the held positions' response to the commands, from
  // unit impulses simulated on the plant (without its drift), not from the solver.
  const Eigen::Index nu = 2, steps = T - 1;
  MatrixXd G = MatrixXd::Zero(2 * hold, nu * steps);
  for (Eigen::Index s = 0; s < steps; ++s)
    for (Eigen::Index j = 0; j < nu; ++j) {
      VectorXd xi = p.B[static_cast<std::size_t>(s)].col(j);  // x_{s+1}
      for (Eigen::Index i = s + 1; i < T; ++i) {
        if (i >= T - hold) G.block(2 * (i - (T - hold)), nu * s + j, 2, 1) = P * xi;
        if (i + 1 < T) xi = p.A[static_cast<std::size_t>(i)] * xi;
      }
    }
  const MatrixXd N = Eigen::FullPivLU<MatrixXd>(G).kernel();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  const double u_scale = r.u.cwiseAbs().maxCoeff();
  for (int trial = 0; trial < 1000; ++trial) {
    VectorXd cf(N.cols());
    for (Eigen::Index j = 0; j < cf.size(); ++j) cf[j] = z(rng);
    const double size = u_scale * std::pow(10.0, -4.0 + 4.0 * (trial % 5) / 4.0);
    const VectorXd d = N * cf * (size / (N * cf).cwiseAbs().maxCoeff());
    MatrixXd u = r.u;
    u += Eigen::Map<const MatrixXd>(d.data(), nu, steps);
    // Still feasible, and no better (a convex quadratic at its constrained minimum; the margin is
    // the objective's rounding).
    const MatrixXd xp = tv_mean_movement(p, u, VectorXd::Zero(6));
    ASSERT_LT((P * xp.col(T - 1) - P * goal).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_GE(tv_held_variance(p, u, k, T, hold, P), best * (1.0 - 1e-12)) << "perturbation " << trial;
  }
}

TEST(MinimumVariance, TimeVaryingCallWithConstantMatricesIsTheTimeInvariantOne) {
  const MvPlant p = filtered_two_joint();
  const int T = 31, hold = 6;
  VectorXd q(2);
  q << 0.3, -0.2;
  const VectorXd goal = filtered_rest(q);
  const MinimumVarianceResult a = minimum_variance(p.A, p.B, 0.02, VectorXd::Zero(6), goal, T, hold);
  const std::vector<MatrixXd> A(T - 1, p.A), B(T - 1, p.B);
  const MinimumVarianceResult b = minimum_variance(A, B, {}, 0.02, VectorXd::Zero(6), goal, T, hold);
  // The same problem assembled by two loops (powers of A against products of the A_t): rounding.
  EXPECT_LT((a.u - b.u).cwiseAbs().maxCoeff(), 1e-9 * a.u.cwiseAbs().maxCoeff());
  EXPECT_NEAR(a.objective, b.objective, 1e-9 * a.objective);
}

TEST(MinimumVariance, TimeVaryingRefusesBadArgumentsNamingThem) {
  const int T = 21;
  TvPlant p = varying_two_joint(T);
  const VectorXd x0 = VectorXd::Zero(6);
  auto message = [&](const TvPlant& q) {
    try {
      minimum_variance(q.A, q.B, q.c, 0.01, x0, x0, T, 3);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TvPlant bad = p;
  bad.A.pop_back();
  EXPECT_NE(message(bad).find("A must hold T-1 = 20"), std::string::npos) << message(bad);
  bad = p;
  bad.B[4] = MatrixXd::Zero(6, 3);
  EXPECT_NE(message(bad).find("B[4] must be 6 x 2"), std::string::npos) << message(bad);
  bad = p;
  bad.c[2] = VectorXd::Zero(5);
  EXPECT_NE(message(bad).find("c[2] must have nx = 6"), std::string::npos) << message(bad);
  bad = p;
  bad.A[7](0, 0) = std::nan("");
  EXPECT_NE(message(bad).find("A[7] has a non-finite"), std::string::npos) << message(bad);
}

}  // namespace
}  // namespace wristlab
