#pragma once
/// \file numerics/kalman_lqg.hpp
/// Optimal control and estimation of a linear system with control-dependent, state-dependent,
/// additive and internal noise: the iterative algorithm of Todorov (2005), "Stochastic optimal
/// control and estimation methods adapted to the noise characteristics of the sensorimotor
/// system", Neural Computation 17:1084-1108. Discrete time, t = 1..T:
///
///     x_{t+1}    = A x_t + B u_t + C0 xi_t + sum_i eps_t^i C_i u_t            (i = 1..nc)
///     y_t        = H x_t + D0 omega_t + sum_j eps_t^j D_j x_t                 (j = 1..nd)
///     xhat_{t+1} = A xhat_t + B u_t + K_t (y_t - H xhat_t) + E0 eta_t,        xhat_1 = X1
///     u_t        = -L_t xhat_t                                                (t = 1..T-1)
///     cost       = E[ sum_{t=1..T} x_t' Q_t x_t + sum_{t=1..T-1} u_t' R u_t ] (no factor 1/2)
///
/// x_1 has mean X1 and covariance S1; xi, omega, eta, eps are standard normal and independent
/// (the control-noise eps^i and the sensory-noise eps^j are independent of each other). u_t does
/// not use y_t. The control noise enters as C_i u_t with C_i of size nx x nu: a model written for
/// Todorov's published code, whose noise enters as B C_i u_t with C_i of size nu x nu, moves
/// over with C_i := B C_i.
///
/// The algorithm alternates the optimal filter K_t for the current controller (forward pass;
/// the first uses L = 0) and the optimal controller L_t for that filter (backward pass, which
/// also gives the expected cost of the pair exactly), until the cost changes by less than a
/// relative tolerance. Without internal noise (E0 = 0) each pass cannot increase the cost
/// (Todorov 2005, Sec. 5); with E0 != 0 the filter is no longer the optimal one for the
/// controller in that sense and the iteration need not be monotone (it usually still converges).
///
/// Shapes (Eigen, column-major like the published code's arrays): A nx x nx, B nx x nu,
/// C: nc matrices nx x nu, C0 nx x nx, H ny x nx, D: nd matrices ny x nx, D0 ny x ny,
/// E0 nx x nx, Q: T matrices nx x nx (Q[t-1] weights x_t), R nu x nu (symmetric positive
/// definite), X1 nx, S1 nx x nx (symmetric positive semidefinite). nc and nd may be 0.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace wristlab {

/// How the iteration stops and what the Monte Carlo check of the closed loop draws.
struct KalmanLqgOptions {
  double tolerance = 1e-14;  ///< stop when |cost_k - cost_{k-1}| <= tolerance * |cost_k|
  int max_iterations = 500;  ///< passes at most (Todorov's code: 500); reaching it is flagged
  int simulate = 0;          ///< closed-loop trials to simulate (0: none)
  std::uint64_t seed = 1;    ///< seed of the trials: trial n draws from RandomStream(derive_seed(seed, n))
  int threads = 1;           ///< threads for the trials (the result does not depend on it)
  /// The controller the first forward pass filters for: T-1 matrices nu x nx, or empty for
  /// L = 0 as in Todorov's code. A warm start (e.g. the controller of a nearby problem, when a
  /// problem is re-linearised) saves passes; the converged pair is the same to the tolerance.
  std::vector<Eigen::MatrixXd> initial_L;
};

/// The controller, the filter, their expected cost and the optional simulated trials.
struct KalmanLqgResult {
  std::vector<Eigen::MatrixXd> K;  ///< T-1 filter gains, nx x ny; K[t-1] is K_t
  std::vector<Eigen::MatrixXd> L;  ///< T-1 control gains, nu x nx; L[t-1] is L_t
  double cost = 0.0;               ///< expected cost of (K, L)
  std::vector<double> cost_history;  ///< the expected cost after each pass
  int iterations = 0;              ///< forward-backward passes done
  bool converged = false;          ///< the tolerance was met before max_iterations
  Eigen::MatrixXd mean;            ///< nx x T: E[x_t] (= E[xhat_t]) of the closed loop
  /// With simulate > 0: the mean cost of the trials, its standard error, and per trial the
  /// states (nx x T) and the commands without their noise (nu x T-1).
  double simulated_cost = 0.0;
  double simulated_cost_se = 0.0;
  std::vector<Eigen::MatrixXd> x;
  std::vector<Eigen::MatrixXd> u;
};

/// Todorov's (2005) iterative optimal controller and filter (file comment). Throws InputError
/// naming the argument for a shape that does not fit, a non-finite value, an R that is not
/// symmetric positive definite, a Q_t or S1 that is not symmetric positive semidefinite, T < 2,
/// or options out of range.
KalmanLqgResult kalman_lqg(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const std::vector<Eigen::MatrixXd>& C,
                           const Eigen::MatrixXd& C0, const Eigen::MatrixXd& H, const std::vector<Eigen::MatrixXd>& D,
                           const Eigen::MatrixXd& D0, const Eigen::MatrixXd& E0, const std::vector<Eigen::MatrixXd>& Q,
                           const Eigen::MatrixXd& R, const Eigen::VectorXd& X1, const Eigen::MatrixXd& S1,
                           const KalmanLqgOptions& options = {});

/// The same with time-varying dynamics: x_{t+1} = A_t x_t + B_t u_t + C0 xi_t + sum_i eps_t^i C_{t,i} u_t
/// and the estimator xhat_{t+1} = A_t xhat_t + B_t u_t + K_t (y_t - H xhat_t) + E0 eta_t:
/// A[t-1] and B[t-1] (T-1 matrices each, nx x nx and nx x nu) are A_t and B_t, and C[t-1] the nc
/// control-noise matrices of step t (C empty: no control noise; else T-1 sets of the same nc).
/// An affine term c_t (a linearisation about a nominal trajectory) goes into a column of A_t that
/// multiplies a constant state (x = 1 with A_t = 1 on its diagonal, zero variance in S1).
/// Errors name A[t], B[t], C[t][i] (t 0-based).
KalmanLqgResult kalman_lqg(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::MatrixXd>& B,
                           const std::vector<std::vector<Eigen::MatrixXd>>& C, const Eigen::MatrixXd& C0,
                           const Eigen::MatrixXd& H, const std::vector<Eigen::MatrixXd>& D, const Eigen::MatrixXd& D0,
                           const Eigen::MatrixXd& E0, const std::vector<Eigen::MatrixXd>& Q, const Eigen::MatrixXd& R,
                           const Eigen::VectorXd& X1, const Eigen::MatrixXd& S1, const KalmanLqgOptions& options = {});

/// A square-root factor F of a symmetric positive semidefinite S, F F' = S (pivots below zero by
/// rounding taken as zero): the factor that draws samples of covariance S.
Eigen::MatrixXd psd_square_root(const Eigen::MatrixXd& S);

}  // namespace wristlab
