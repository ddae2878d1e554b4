#include "wristlab/numerics/minimum_variance.hpp"

#include <Eigen/QR>
#include <cmath>
#include <sstream>
#include <string>

#include "linear_checks.hpp"
#include "wristlab/common/error.hpp"

namespace wristlab {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MinimumVarianceResult minimum_variance(const MatrixXd& A, const MatrixXd& B, double k, const VectorXd& x0,
                                       const VectorXd& x_goal, int T, int hold, const std::optional<MatrixXd>& P_arg) {
  const char* fn = "minimum_variance";
  if (A.rows() < 1 || A.rows() != A.cols()) throw InputError(shape_message(fn, "A", A, "square, at least 1 x 1"));
  const Eigen::Index nx = A.rows();
  if (B.rows() != nx || B.cols() < 1) throw InputError(shape_message(fn, "B", B, "nx x nu with nx = A's size and nu >= 1"));
  const Eigen::Index nu = B.cols();
  if (x0.size() != nx) throw InputError(std::string(fn) + ": x0 must have nx = " + std::to_string(nx) + " elements, got " + std::to_string(x0.size()));
  if (x_goal.size() != nx)
    throw InputError(std::string(fn) + ": x_goal must have nx = " + std::to_string(nx) + " elements, got " + std::to_string(x_goal.size()));
  const MatrixXd P = P_arg ? *P_arg : MatrixXd::Identity(nx, nx);
  if (P.cols() != nx || P.rows() < 1) throw InputError(shape_message(fn, "P", P, "np x nx with np >= 1"));
  require_finite(fn, "A", A);
  require_finite(fn, "B", B);
  require_finite(fn, "x0", x0);
  require_finite(fn, "x_goal", x_goal);
  require_finite(fn, "P", P);
  if (!std::isfinite(k) || !(k > 0.0)) {
    std::ostringstream os;
    os << fn << ": k must be finite and > 0 (the signal-dependent noise's variance per squared command; with k = 0 "
       << "there is no variance to minimise), got " << k;
    throw InputError(os.str());
  }
  if (T < 2) throw InputError(std::string(fn) + ": T must be >= 2 (time points x_1..x_T), got " + std::to_string(T));
  if (hold < 1 || hold > T - 1)
    throw InputError(std::string(fn) + ": hold must be in [1, T-1] = [1, " + std::to_string(T - 1) + "], got " + std::to_string(hold));
  const Eigen::Index np = P.rows(), steps = T - 1;
  const Eigen::Index first_held = T - hold;  // index (0-based) of the first held point
  // Phi[m] = P A^m B: how u_s moves P x_{s+1+m}; free[i] = A^i x0.
  std::vector<MatrixXd> Phi(static_cast<std::size_t>(steps));
  MatrixXd Am_B = B;
  for (Eigen::Index m = 0; m < steps; ++m) {
    Phi[static_cast<std::size_t>(m)] = P * Am_B;
    Am_B = A * Am_B;
  }
  // Constraints G u = h, one block of np rows per held point i: sum_{s<i} P A^{i-1-s} B u_s = P (x_goal - A^i x0).
  MatrixXd G = MatrixXd::Zero(np * hold, nu * steps);
  VectorXd h(np * hold);
  VectorXd free_x = x0;
  for (Eigen::Index i = 0; i < T; ++i) {
    if (i >= first_held) {
      const Eigen::Index row = np * (i - first_held);
      h.segment(row, np) = P * (x_goal - free_x);
      for (Eigen::Index s = 0; s < i; ++s) G.block(row, nu * s, np, nu) = Phi[static_cast<std::size_t>(i - 1 - s)];
    }
    free_x = A * free_x;
  }
  // Weights of the squared commands in the objective (per unit k).
  VectorXd w = VectorXd::Zero(nu * steps);
  for (Eigen::Index s = 0; s < steps; ++s)
    for (Eigen::Index i = std::max(first_held, s + 1); i < T; ++i)
      w.segment(nu * s, nu) += Phi[static_cast<std::size_t>(i - 1 - s)].colwise().squaredNorm().transpose();
  // Minimum norm of v = W^{1/2} u under (G W^{-1/2}) v = h; commands of zero weight stay zero.
  const double w_scale = w.maxCoeff();
  VectorXd inv_sqrt_w = VectorXd::Zero(w.size());
  for (Eigen::Index j = 0; j < w.size(); ++j)
    if (w[j] > 1e-300 && w[j] > 1e-24 * w_scale) inv_sqrt_w[j] = 1.0 / std::sqrt(w[j]);
  const MatrixXd M = G * inv_sqrt_w.asDiagonal();
  const VectorXd v = M.completeOrthogonalDecomposition().solve(h);
  const VectorXd U = inv_sqrt_w.asDiagonal() * v;
  MinimumVarianceResult r;
  r.u = Eigen::Map<const MatrixXd>(U.data(), nu, steps);
  // Mean and covariance forward: Cov[x_{t+1}] = A Cov[x_t] A' + k B diag(u_t^2) B'.
  r.mean.resize(nx, T);
  r.covariance.assign(static_cast<std::size_t>(T), MatrixXd::Zero(nx, nx));
  r.mean.col(0) = x0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    r.mean.col(t + 1) = A * r.mean.col(t) + B * r.u.col(t);
    const VectorXd var = k * r.u.col(t).array().square().matrix();
    const MatrixXd next = A * r.covariance[static_cast<std::size_t>(t)] * A.transpose() + B * var.asDiagonal() * B.transpose();
    r.covariance[static_cast<std::size_t>(t + 1)] = 0.5 * (next + next.transpose());
  }
  for (Eigen::Index i = first_held; i < T; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    r.objective += (P * r.covariance[ii] * P.transpose()).trace();
    r.constraint_residual = std::max(r.constraint_residual, (P * (r.mean.col(i) - x_goal)).cwiseAbs().maxCoeff());
  }
  // A goal the hold cannot keep (inconsistent constraints) leaves a residual of the size of the goal.
  const double goal_scale = std::max(1.0, (P * x_goal).cwiseAbs().maxCoeff());
  if (!(r.constraint_residual <= 1e-8 * goal_scale)) {
    std::ostringstream os;
    os << fn << ": x_goal cannot be held over the last " << hold << " points (P x_goal is not an equilibrium the "
       << "commands can keep; the best plan misses it by " << r.constraint_residual << ")";
    throw InputError(os.str());
  }
  return r;
}

}  // namespace wristlab
