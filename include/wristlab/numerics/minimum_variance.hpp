#pragma once
/// \file numerics/minimum_variance.hpp
/// The minimum-variance plan of Harris & Wolpert (1998) on a discrete-time linear system with
/// signal-dependent noise:
///
///     x_{t+1} = A x_t + B (u_t + w_t),   x_1 = x0,   t = 1..T-1,
///     w_{t,j} independent, zero mean, Var w_{t,j} = k u_{t,j}^2   (k > 0),
///
/// the commands u_1..u_{T-1} that minimise sum_{t in hold} tr(P Cov[x_t] P') subject to
/// P E[x_t] = P x_goal for every t of the hold period, the last `hold` time points
/// (1 <= hold <= T-1; the commands during the hold are optimised too). The mean is linear in u
/// and the covariance Cov[x_t] = k sum_{s<t} A^{t-1-s} B diag(u_s^2) B' A^{t-1-s}', so the
/// objective is k sum_{s,j} w_{s,j} u_{s,j}^2 with w_{s,j} = sum_{t in hold, t > s}
/// |P A^{t-1-s} b_j|^2: a weighted minimum-norm problem under linear equality constraints,
/// solved in closed form, u = W^{-1/2} pinv(G W^{-1/2}) h (the minimum-norm solution also when the
/// constraints repeat each other, as holding a state at rest over several points does). The
/// plan does not depend on k; the variance scales with it. With k = 0 there is no variance to
/// minimise and the problem is refused. A command that changes no held variable (w = 0) changes
/// no constraint either and is zero.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace wristlab {

/// The plan, its mean movement and its covariances.
struct MinimumVarianceResult {
  Eigen::MatrixXd u;                        ///< nu x (T-1): column t-1 is u_t
  Eigen::MatrixXd mean;                     ///< nx x T: E[x_t], column t-1
  std::vector<Eigen::MatrixXd> covariance;  ///< T matrices nx x nx: Cov[x_t]
  double objective = 0.0;                   ///< sum_{t in hold} tr(P Cov[x_t] P')
  double constraint_residual = 0.0;         ///< max |P E[x_t] - P x_goal| over the hold
};

/// The minimum-variance plan (file comment). P empty: the identity (the full state held).
/// Throws InputError naming the argument for shapes that do not fit, non-finite values, k <= 0,
/// T < 2, hold outside [1, T-1], or a goal the hold cannot reach (the constraints inconsistent,
/// e.g. holding a state that is not an equilibrium).
MinimumVarianceResult minimum_variance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double k,
                                       const Eigen::VectorXd& x0, const Eigen::VectorXd& x_goal, int T, int hold,
                                       const std::optional<Eigen::MatrixXd>& P = std::nullopt);

/// The same on time-varying affine dynamics, x_{t+1} = A_t x_t + B_t (u_t + w_t) + c_t (t = 1..T-1):
/// A[t-1], B[t-1] and c[t-1] are A_t, B_t and c_t (T-1 each; c empty: no affine term), e.g. a
/// nonlinear plant linearised along a nominal movement. The covariance is
/// Cov[x_{t+1}] = A_t Cov[x_t] A_t' + k B_t diag(u_t^2) B_t', the weights and constraints those
/// of the same weighted minimum-norm problem. Errors name A[t], B[t], c[t] (t 0-based).
MinimumVarianceResult minimum_variance(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::MatrixXd>& B,
                                       const std::vector<Eigen::VectorXd>& c, double k, const Eigen::VectorXd& x0,
                                       const Eigen::VectorXd& x_goal, int T, int hold,
                                       const std::optional<Eigen::MatrixXd>& P = std::nullopt);

}  // namespace wristlab
