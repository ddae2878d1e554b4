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

namespace {

// "name[t]", out of line (GCC 12's -Wstringop-overflow misfires on the concatenation inlined).
[[gnu::noinline]] std::string indexed_name(const char* name, std::size_t t) {
  std::ostringstream os;
  os << name << '[' << t << ']';
  return os.str();
}

// The dynamics of step t (0-based k = t-1): one matrix for every step or one per step, and the
// affine term (none, or one per step).
struct VarianceDynamics {
  const std::vector<MatrixXd>& A;
  const std::vector<MatrixXd>& B;
  const std::vector<VectorXd>& c;
  const MatrixXd& a(Eigen::Index k) const { return A.size() == 1 ? A[0] : A[static_cast<std::size_t>(k)]; }
  const MatrixXd& b(Eigen::Index k) const { return B.size() == 1 ? B[0] : B[static_cast<std::size_t>(k)]; }
};

void check_common(const char* fn, Eigen::Index nx, const VectorXd& x0, const VectorXd& x_goal, const MatrixXd& P,
                  double k, int T, int hold) {
  if (x0.size() != nx) throw InputError(std::string(fn) + ": x0 must have nx = " + std::to_string(nx) + " elements, got " + std::to_string(x0.size()));
  if (x_goal.size() != nx)
    throw InputError(std::string(fn) + ": x_goal must have nx = " + std::to_string(nx) + " elements, got " + std::to_string(x_goal.size()));
  if (P.cols() != nx || P.rows() < 1) throw InputError(shape_message(fn, "P", P, "np x nx with np >= 1"));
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
}

// The weighted minimum-norm solution of G u = h with weights w, and the plan's moments.
MinimumVarianceResult plan(const VarianceDynamics& dyn, double k, const VectorXd& x0, const VectorXd& x_goal, int T,
                           int hold, const MatrixXd& P, const MatrixXd& G, const VectorXd& h, const VectorXd& w) {
  const char* fn = "minimum_variance";
  const Eigen::Index nx = x0.size(), nu = dyn.b(0).cols(), steps = T - 1, first_held = T - hold;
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
  // Mean and covariance forward: Cov[x_{t+1}] = A_t Cov[x_t] A_t' + k B_t diag(u_t^2) B_t'.
  r.mean.resize(nx, T);
  r.covariance.assign(static_cast<std::size_t>(T), MatrixXd::Zero(nx, nx));
  r.mean.col(0) = x0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    const MatrixXd& A = dyn.a(t);
    const MatrixXd& B = dyn.b(t);
    r.mean.col(t + 1) = A * r.mean.col(t) + B * r.u.col(t);
    if (!dyn.c.empty()) r.mean.col(t + 1) += dyn.c[static_cast<std::size_t>(t)];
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

}  // namespace

MinimumVarianceResult minimum_variance(const MatrixXd& A, const MatrixXd& B, double k, const VectorXd& x0,
                                       const VectorXd& x_goal, int T, int hold, const std::optional<MatrixXd>& P_arg) {
  const char* fn = "minimum_variance";
  if (A.rows() < 1 || A.rows() != A.cols()) throw InputError(shape_message(fn, "A", A, "square, at least 1 x 1"));
  const Eigen::Index nx = A.rows();
  if (B.rows() != nx || B.cols() < 1) throw InputError(shape_message(fn, "B", B, "nx x nu with nx = A's size and nu >= 1"));
  const Eigen::Index nu = B.cols();
  require_finite(fn, "A", A);
  require_finite(fn, "B", B);
  const MatrixXd P = P_arg ? *P_arg : MatrixXd::Identity(nx, nx);
  check_common(fn, nx, x0, x_goal, P, k, T, hold);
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
  const std::vector<MatrixXd> a{A}, b{B};
  const std::vector<VectorXd> c;
  return plan(VarianceDynamics{a, b, c}, k, x0, x_goal, T, hold, P, G, h, w);
}

MinimumVarianceResult minimum_variance(const std::vector<MatrixXd>& A, const std::vector<MatrixXd>& B,
                                       const std::vector<VectorXd>& c, double k, const VectorXd& x0,
                                       const VectorXd& x_goal, int T, int hold, const std::optional<MatrixXd>& P_arg) {
  const char* fn = "minimum_variance";
  if (T < 2) throw InputError(std::string(fn) + ": T must be >= 2 (time points x_1..x_T), got " + std::to_string(T));
  const auto steps_u = static_cast<std::size_t>(T - 1);
  if (A.size() != steps_u)
    throw InputError(std::string(fn) + ": A must hold T-1 = " + std::to_string(steps_u) + " matrices (one per step), got " +
                     std::to_string(A.size()));
  if (B.size() != steps_u)
    throw InputError(std::string(fn) + ": B must hold T-1 = " + std::to_string(steps_u) + " matrices (one per step), got " +
                     std::to_string(B.size()));
  if (!c.empty() && c.size() != steps_u)
    throw InputError(std::string(fn) + ": c must hold T-1 = " + std::to_string(steps_u) + " vectors (one per step) or none, got " +
                     std::to_string(c.size()));
  if (A[0].rows() < 1 || A[0].rows() != A[0].cols()) throw InputError(shape_message(fn, "A[0]", A[0], "square, at least 1 x 1"));
  const Eigen::Index nx = A[0].rows();
  if (B[0].rows() != nx || B[0].cols() < 1) throw InputError(shape_message(fn, "B[0]", B[0], "nx x nu with nx = A's size and nu >= 1"));
  const Eigen::Index nu = B[0].cols();
  for (std::size_t t = 0; t < steps_u; ++t) {
    require_shape(fn, indexed_name("A", t), A[t], nx, nx);
    require_shape(fn, indexed_name("B", t), B[t], nx, nu);
    require_finite(fn, indexed_name("A", t), A[t]);
    require_finite(fn, indexed_name("B", t), B[t]);
    if (!c.empty()) {
      if (c[t].size() != nx) {
        std::ostringstream os;
        os << fn << ": " << indexed_name("c", t) << " must have nx = " << nx << " elements, got " << c[t].size();
        throw InputError(os.str());
      }
      require_finite(fn, indexed_name("c", t), c[t]);
    }
  }
  const MatrixXd P = P_arg ? *P_arg : MatrixXd::Identity(nx, nx);
  check_common(fn, nx, x0, x_goal, P, k, T, hold);
  const Eigen::Index np = P.rows(), steps = T - 1, first_held = T - hold;
  // The free movement (no command): x_{t+1} = A_t x_t + c_t.
  MatrixXd free_x(nx, T);
  free_x.col(0) = x0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    free_x.col(t + 1) = A[static_cast<std::size_t>(t)] * free_x.col(t);
    if (!c.empty()) free_x.col(t + 1) += c[static_cast<std::size_t>(t)];
  }
  // How u_s moves P x_i (i > s): P A_{i-1} ... A_{s+1} B_s. Constraints G u = h over the held
  // points and the weights w of the squared commands, as in the time-invariant call.
  MatrixXd G = MatrixXd::Zero(np * hold, nu * steps);
  VectorXd h(np * hold);
  for (Eigen::Index i = first_held; i < T; ++i) h.segment(np * (i - first_held), np) = P * (x_goal - free_x.col(i));
  VectorXd w = VectorXd::Zero(nu * steps);
  for (Eigen::Index s = 0; s < steps; ++s) {
    MatrixXd Phi_B = B[static_cast<std::size_t>(s)];  // A_{i-1} ... A_{s+1} B_s for i = s + 1
    for (Eigen::Index i = s + 1; i < T; ++i) {
      if (i > s + 1) Phi_B = A[static_cast<std::size_t>(i - 1)] * Phi_B;
      if (i < first_held) continue;
      const MatrixXd PPhi = P * Phi_B;
      G.block(np * (i - first_held), nu * s, np, nu) = PPhi;
      w.segment(nu * s, nu) += PPhi.colwise().squaredNorm().transpose();
    }
  }
  return plan(VarianceDynamics{A, B, c}, k, x0, x_goal, T, hold, P, G, h, w);
}

}  // namespace wristlab
