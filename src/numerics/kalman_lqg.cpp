#include "wristlab/numerics/kalman_lqg.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <string>

#include "wristlab/common/error.hpp"
#include "wristlab/common/parallel_for.hpp"
#include "linear_checks.hpp"
#include "wristlab/numerics/random.hpp"

namespace wristlab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The arguments' checks, each naming the argument as the Python signature does.
struct LqgSizes {
  Eigen::Index nx = 0, nu = 0, ny = 0, T = 0;
};

// The dynamics of step t (0-based k = t-1): one matrix for every step (the time-invariant call)
// or one per step.
struct LqgDynamics {
  const std::vector<MatrixXd>& A;
  const std::vector<MatrixXd>& B;
  const std::vector<std::vector<MatrixXd>>& C;
  const MatrixXd& a(std::size_t k) const { return A.size() == 1 ? A[0] : A[k]; }
  const MatrixXd& b(std::size_t k) const { return B.size() == 1 ? B[0] : B[k]; }
  const std::vector<MatrixXd>& c(std::size_t k) const { return C.size() == 1 ? C[0] : C[k]; }
  bool has_c() const { return !C.empty() && !C[0].empty(); }
};

// The checks of A, B, C: the time-invariant call names them A, B, C[:, :, i] as the Python
// signature does, the time-varying one A[t], B[t], C[t][i] (t 0-based).
LqgSizes checked_dynamics(const LqgDynamics& dyn, bool varying, Eigen::Index T) {
  const char* fn = "kalman_lqg";
  LqgSizes s;
  auto name = [varying](const char* arg, std::size_t k) {
    return varying ? std::string(arg) + "[" + std::to_string(k) + "]" : std::string(arg);
  };
  if (varying) {
    if (static_cast<Eigen::Index>(dyn.A.size()) != T - 1)
      throw InputError("kalman_lqg: A must hold T-1 = " + std::to_string(T - 1) + " matrices (one per step), got " +
                       std::to_string(dyn.A.size()));
    if (static_cast<Eigen::Index>(dyn.B.size()) != T - 1)
      throw InputError("kalman_lqg: B must hold T-1 = " + std::to_string(T - 1) + " matrices (one per step), got " +
                       std::to_string(dyn.B.size()));
    if (!dyn.C.empty() && static_cast<Eigen::Index>(dyn.C.size()) != T - 1)
      throw InputError("kalman_lqg: C must hold T-1 = " + std::to_string(T - 1) +
                       " sets of control-noise matrices (one per step) or none, got " + std::to_string(dyn.C.size()));
  }
  const MatrixXd& A0 = dyn.A[0];
  if (A0.rows() < 1 || A0.rows() != A0.cols()) throw InputError(shape_message(fn, name("A", 0), A0, "square, at least 1 x 1"));
  s.nx = A0.rows();
  const MatrixXd& B0 = dyn.B[0];
  if (B0.rows() != s.nx || B0.cols() < 1)
    throw InputError(shape_message(fn, name("B", 0), B0, "nx x nu with nx = A's size and nu >= 1"));
  s.nu = B0.cols();
  const std::size_t nc = dyn.C.empty() ? 0 : dyn.C[0].size();
  for (std::size_t k = 0; k < dyn.A.size(); ++k) {
    require_shape(fn, name("A", k), dyn.A[k], s.nx, s.nx);
    require_finite(fn, name("A", k), dyn.A[k]);
  }
  for (std::size_t k = 0; k < dyn.B.size(); ++k) {
    require_shape(fn, name("B", k), dyn.B[k], s.nx, s.nu);
    require_finite(fn, name("B", k), dyn.B[k]);
  }
  for (std::size_t k = 0; k < dyn.C.size(); ++k) {
    if (dyn.C[k].size() != nc)
      throw InputError("kalman_lqg: " + name("C", k) + " must hold nc = " + std::to_string(nc) +
                       " matrices like C[0], got " + std::to_string(dyn.C[k].size()));
    for (std::size_t i = 0; i < nc; ++i) {
      const std::string ci = varying ? name("C", k) + "[" + std::to_string(i) + "]" : "C[:, :, " + std::to_string(i) + "]";
      require_shape(fn, ci, dyn.C[k][i], s.nx, s.nu);
      require_finite(fn, ci, dyn.C[k][i]);
    }
  }
  return s;
}

LqgSizes checked_sizes(const LqgDynamics& dyn, bool varying, const MatrixXd& C0, const MatrixXd& H,
                       const std::vector<MatrixXd>& D, const MatrixXd& D0, const MatrixXd& E0,
                       const std::vector<MatrixXd>& Q, const MatrixXd& R, const VectorXd& X1, const MatrixXd& S1,
                       const KalmanLqgOptions& o) {
  const char* fn = "kalman_lqg";
  const auto T = static_cast<Eigen::Index>(Q.size());
  if (T < 2) throw InputError("kalman_lqg: Q must hold T >= 2 matrices (one per time point x_1..x_T), got " + std::to_string(T));
  if (dyn.A.empty()) throw InputError("kalman_lqg: A must hold at least one matrix");
  if (dyn.B.empty()) throw InputError("kalman_lqg: B must hold at least one matrix");
  LqgSizes s = checked_dynamics(dyn, varying, T);
  s.T = T;
  if (H.cols() != s.nx || H.rows() < 1) throw InputError(shape_message(fn, "H", H, "ny x nx with ny >= 1"));
  s.ny = H.rows();
  require_shape(fn, "C0", C0, s.nx, s.nx);
  for (std::size_t j = 0; j < D.size(); ++j)
    require_shape(fn, "D[:, :, " + std::to_string(j) + "]", D[j], s.ny, s.nx);
  require_shape(fn, "D0", D0, s.ny, s.ny);
  require_shape(fn, "E0", E0, s.nx, s.nx);
  require_shape(fn, "R", R, s.nu, s.nu);
  require_shape(fn, "S1", S1, s.nx, s.nx);
  if (X1.size() != s.nx)
    throw InputError("kalman_lqg: X1 must have nx = " + std::to_string(s.nx) + " elements, got " + std::to_string(X1.size()));
  require_finite(fn, "C0", C0);
  require_finite(fn, "H", H);
  require_finite(fn, "D0", D0);
  require_finite(fn, "E0", E0);
  require_finite(fn, "X1", X1);
  for (std::size_t j = 0; j < D.size(); ++j) require_finite(fn, "D", D[j]);
  for (Eigen::Index t = 0; t < s.T; ++t) {
    const auto k = static_cast<std::size_t>(t);
    require_shape(fn, "Q[:, :, " + std::to_string(t) + "]", Q[k], s.nx, s.nx);
    if (t > 0 && Q[k] == Q[k - 1]) continue;  // the same matrix as before: checked
    require_finite(fn, "Q", Q[k]);
    require_psd(fn, "Q[:, :, " + std::to_string(t) + "]", Q[k]);
  }
  require_finite(fn, "R", R);
  require_pd(fn, "R", R);
  require_finite(fn, "S1", S1);
  require_psd(fn, "S1", S1);
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
    throw InputError("kalman_lqg: tolerance must be finite and >= 0, got " + std::to_string(o.tolerance));
  if (o.max_iterations < 1) throw InputError("kalman_lqg: max_iterations must be >= 1, got " + std::to_string(o.max_iterations));
  if (o.simulate < 0) throw InputError("kalman_lqg: simulate must be >= 0, got " + std::to_string(o.simulate));
  if (o.threads < 1) throw InputError("kalman_lqg: threads must be >= 1, got " + std::to_string(o.threads));
  return s;
}

MatrixXd symmetric(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// The optimal filter for the controller L (Todorov 2005, Eq. 5.1-5.3, in the form that holds
// for any gain, so that the moments are those of the gains returned): the moments of the
// estimate xhat (second moment SiX), of the error e = x - xhat (SiE) and their cross moment
// SiXE = E[xhat e'].
void forward_pass(const LqgDynamics& dyn, const MatrixXd& C0C0, const MatrixXd& H, const std::vector<MatrixXd>& D,
                  const MatrixXd& D0D0, const MatrixXd& E0E0, const VectorXd& X1, const MatrixXd& S1,
                  const std::vector<MatrixXd>& L, std::vector<MatrixXd>& K) {
  MatrixXd SiE = S1, SiX = X1 * X1.transpose();
  const Eigen::Index nx = SiE.rows();
  MatrixXd SiXE = MatrixXd::Zero(nx, nx);
  for (std::size_t k = 0; k < K.size(); ++k) {
    const MatrixXd& A = dyn.a(k);
    const MatrixXd& B = dyn.b(k);
    // The sensory noise's covariance, with the state-dependent part from E[x x'].
    MatrixXd N = D0D0;
    if (!D.empty()) {
      const MatrixXd Exx = SiE + SiX + SiXE + SiXE.transpose();
      for (const MatrixXd& Dj : D) N.noalias() += Dj * Exx * Dj.transpose();
    }
    const MatrixXd SiEH = SiE * H.transpose();  // nx x ny
    const MatrixXd HSiEH = H * SiEH;              // ny x ny
    const MatrixXd innovation = symmetric(HSiEH + N);
    const MatrixXd HSA = SiEH.transpose() * A.transpose();  // ny x nx
    // Pivoted LDL': a zero pivot (an innovation without noise or uncertainty) gives a zero gain
    // along it, as the pseudo-inverse of Todorov's code does.
    K[k] = innovation.ldlt().solve(HSA).transpose();
    const MatrixXd& Kk = K[k];
    const MatrixXd AK = A - Kk * H;
    const MatrixXd ABL = A - B * L[k];
    // The products through K H (rank ny) are formed through K and H: K H SiE H' K' =
    // K (H SiE H') K', K H SiE = K (SiE H')', and ABL SiXE H' K' once with its transpose.
    const MatrixXd KNK = Kk * N * Kk.transpose();
    MatrixXd newE = AK * SiE * AK.transpose() + KNK + C0C0 + E0E0;
    if (dyn.has_c()) {
      const MatrixXd LSL = L[k] * SiX * L[k].transpose();
      for (const MatrixXd& Ci : dyn.c(k)) newE.noalias() += Ci * LSL * Ci.transpose();
    }
    const MatrixXd ABL_SiXE = ABL * SiXE;
    const MatrixXd KH_SiE = Kk * SiEH.transpose();
    const MatrixXd cross = (ABL_SiXE * H.transpose()) * Kk.transpose();  // ABL SiXE (K H)'
    const MatrixXd newX = ABL * SiX * ABL.transpose() + Kk * HSiEH * Kk.transpose() + KNK + E0E0 + cross +
                          cross.transpose();
    const MatrixXd newXE = (ABL_SiXE + KH_SiE) * AK.transpose() - KNK - E0E0;
    SiX = symmetric(newX);
    SiE = symmetric(newE);
    SiXE = newXE;
  }
}

// The optimal controller for the filter K (Todorov 2005, Eq. 4.2-4.4) and the expected cost of
// the pair: the cost-to-go x' Sx x + e' Se e + s, from t = T back to t = 1.
double backward_pass(const LqgDynamics& dyn, const MatrixXd& C0C0, const MatrixXd& H, const std::vector<MatrixXd>& D,
                     const MatrixXd& D0D0, const MatrixXd& E0E0, const std::vector<MatrixXd>& Q, const MatrixXd& R,
                     const VectorXd& X1, const MatrixXd& S1, const std::vector<MatrixXd>& K, std::vector<MatrixXd>& L) {
  MatrixXd Sx = Q.back();
  const Eigen::Index nx = Sx.rows();
  MatrixXd Se = MatrixXd::Zero(nx, nx);
  double s = 0.0;
  for (std::size_t k = K.size(); k-- > 0;) {
    const MatrixXd& A = dyn.a(k);
    const MatrixXd& B = dyn.b(k);
    // tr(Sx W) = sum of the elementwise products (W symmetric): no product for a trace.
    s += Sx.cwiseProduct(C0C0).sum() + Se.cwiseProduct(K[k] * D0D0 * K[k].transpose() + E0E0 + C0C0).sum();
    const MatrixXd SxB = Sx * B;  // nx x nu
    MatrixXd G = R + B.transpose() * SxB;
    if (dyn.has_c()) {
      const MatrixXd Sxe = Sx + Se;
      for (const MatrixXd& Ci : dyn.c(k)) G.noalias() += Ci.transpose() * Sxe * Ci;
    }
    const MatrixXd BSA = SxB.transpose() * A;
    L[k] = symmetric(G).ldlt().solve(BSA);
    const MatrixXd AK = A - K[k] * H;
    const MatrixXd ASxBL = BSA.transpose() * L[k];  // A' Sx B L
    MatrixXd newSe = ASxBL + AK.transpose() * Se * AK;
    MatrixXd newSx = Q[k] + A.transpose() * Sx * A - ASxBL;
    if (!D.empty()) {
      const MatrixXd KSeK = K[k].transpose() * Se * K[k];
      for (const MatrixXd& Dj : D) newSx.noalias() += Dj.transpose() * KSeK * Dj;
    }
    Sx = symmetric(newSx);
    Se = symmetric(newSe);
  }
  return s + X1.dot(Sx * X1) + ((Sx + Se) * S1).trace();
}

// One closed-loop trial with its own random engine: the states, the commands and the cost.
struct LqgTrial {
  MatrixXd x, u;
  double cost = 0.0;
};

LqgTrial simulate_trial(const LqgDynamics& dyn, const MatrixXd& C0, const MatrixXd& H, const std::vector<MatrixXd>& D,
                        const MatrixXd& D0, const MatrixXd& E0, const std::vector<MatrixXd>& Q, const MatrixXd& R,
                        const VectorXd& X1, const MatrixXd& sqrtS1, const KalmanLqgResult& r, std::uint64_t seed,
                        std::size_t n) {
  RandomStream g(derive_seed(seed, n));
  const Eigen::Index nx = X1.size(), ny = H.rows(), T = static_cast<Eigen::Index>(Q.size());
  auto normals = [&g](Eigen::Index m) {
    VectorXd v(m);
    for (Eigen::Index i = 0; i < m; ++i) v[i] = g.normal();
    return v;
  };
  LqgTrial trial;
  trial.x.resize(nx, T);
  trial.u.resize(dyn.b(0).cols(), T - 1);
  VectorXd x = X1 + sqrtS1 * normals(nx);
  VectorXd xhat = X1;
  for (Eigen::Index t = 0; t + 1 < T; ++t) {
    const auto k = static_cast<std::size_t>(t);
    const MatrixXd& A = dyn.a(k);
    const MatrixXd& B = dyn.b(k);
    trial.x.col(t) = x;
    const VectorXd u = -r.L[k] * xhat;
    trial.u.col(t) = u;
    trial.cost += x.dot(Q[k] * x) + u.dot(R * u);
    // Draw order per step: control noise (nc), sensory noise (ny, then nd), process (nx), estimator (nx).
    VectorXd xn = A * x + B * u;
    if (dyn.has_c())
      for (const MatrixXd& Ci : dyn.c(k)) xn.noalias() += g.normal() * (Ci * u);
    VectorXd y = H * x + D0 * normals(ny);
    for (const MatrixXd& Dj : D) y.noalias() += g.normal() * (Dj * x);
    xn.noalias() += C0 * normals(nx);
    xhat = A * xhat + B * u + r.K[k] * (y - H * xhat) + E0 * normals(nx);
    x = xn;
  }
  trial.x.col(T - 1) = x;
  trial.cost += x.dot(Q.back() * x);
  return trial;
}

KalmanLqgResult solve(const LqgDynamics& dyn, bool varying, const MatrixXd& C0, const MatrixXd& H,
                      const std::vector<MatrixXd>& D, const MatrixXd& D0, const MatrixXd& E0,
                      const std::vector<MatrixXd>& Q, const MatrixXd& R, const VectorXd& X1, const MatrixXd& S1,
                      const KalmanLqgOptions& o) {
  const LqgSizes s = checked_sizes(dyn, varying, C0, H, D, D0, E0, Q, R, X1, S1, o);
  const MatrixXd C0C0 = C0 * C0.transpose(), D0D0 = D0 * D0.transpose(), E0E0 = E0 * E0.transpose();
  KalmanLqgResult r;
  const auto steps = static_cast<std::size_t>(s.T - 1);
  r.K.assign(steps, MatrixXd::Zero(s.nx, s.ny));
  r.L.assign(steps, MatrixXd::Zero(s.nu, s.nx));
  if (!o.initial_L.empty()) {
    if (o.initial_L.size() != steps)
      throw InputError("kalman_lqg: initial_L must hold T-1 = " + std::to_string(steps) + " matrices, got " +
                       std::to_string(o.initial_L.size()));
    for (std::size_t k = 0; k < steps; ++k) {
      require_shape("kalman_lqg", "initial_L[" + std::to_string(k) + "]", o.initial_L[k], s.nu, s.nx);
      require_finite("kalman_lqg", "initial_L", o.initial_L[k]);
    }
    r.L = o.initial_L;
  }
  // Alternate filter (for the current controller; L = 0 at first) and controller until the
  // expected cost settles.
  for (int iter = 1; iter <= o.max_iterations; ++iter) {
    forward_pass(dyn, C0C0, H, D, D0D0, E0E0, X1, S1, r.L, r.K);
    const double cost = backward_pass(dyn, C0C0, H, D, D0D0, E0E0, Q, R, X1, S1, r.K, r.L);
    if (!std::isfinite(cost))
      throw NumericalError("kalman_lqg: the expected cost is not finite at iteration " + std::to_string(iter));
    r.cost_history.push_back(cost);
    r.cost = cost;
    r.iterations = iter;
    if (iter > 1 && std::abs(cost - r.cost_history[r.cost_history.size() - 2]) <= o.tolerance * std::abs(cost)) {
      r.converged = true;
      break;
    }
  }
  // The mean of the closed loop: E[x] = E[xhat], since the error has mean zero.
  r.mean.resize(s.nx, s.T);
  r.mean.col(0) = X1;
  for (Eigen::Index t = 0; t + 1 < s.T; ++t) {
    const auto k = static_cast<std::size_t>(t);
    r.mean.col(t + 1) = dyn.a(k) * r.mean.col(t) - dyn.b(k) * (r.L[k] * r.mean.col(t));
  }
  // Monte Carlo trials of the closed loop, each with its own engine: the same set whatever the threads.
  if (o.simulate > 0) {
    const MatrixXd sqrtS1 = psd_square_root(S1);
    const auto n = static_cast<std::size_t>(o.simulate);
    std::vector<LqgTrial> trials(n);
    parallel_for(n, o.threads, [&](std::size_t i) {
      trials[i] = simulate_trial(dyn, C0, H, D, D0, E0, Q, R, X1, sqrtS1, r, o.seed, i);
    });
    double sum = 0.0;
    for (const LqgTrial& t : trials) sum += t.cost;
    r.simulated_cost = sum / static_cast<double>(n);
    double ss = 0.0;
    for (const LqgTrial& t : trials) ss += (t.cost - r.simulated_cost) * (t.cost - r.simulated_cost);
    r.simulated_cost_se = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n)) : 0.0;
    r.x.reserve(n);
    r.u.reserve(n);
    for (LqgTrial& t : trials) {
      r.x.push_back(std::move(t.x));
      r.u.push_back(std::move(t.u));
    }
  }
  return r;
}

}  // namespace

MatrixXd psd_square_root(const MatrixXd& S) {
  // S = P' L D L' P (pivoted LDL'), so F = P' L sqrt(D) has F F' = S; pivots below zero by
  // rounding count as zero.
  const Eigen::LDLT<MatrixXd> ldlt(symmetric(S));
  const MatrixXd LD = MatrixXd(ldlt.matrixL()) * ldlt.vectorD().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  return ldlt.transpositionsP().transpose() * LD;
}

KalmanLqgResult kalman_lqg(const MatrixXd& A, const MatrixXd& B, const std::vector<MatrixXd>& C, const MatrixXd& C0,
                           const MatrixXd& H, const std::vector<MatrixXd>& D, const MatrixXd& D0, const MatrixXd& E0,
                           const std::vector<MatrixXd>& Q, const MatrixXd& R, const VectorXd& X1, const MatrixXd& S1,
                           const KalmanLqgOptions& o) {
  const std::vector<MatrixXd> a{A}, b{B};
  const std::vector<std::vector<MatrixXd>> c{C};
  return solve(LqgDynamics{a, b, c}, false, C0, H, D, D0, E0, Q, R, X1, S1, o);
}

KalmanLqgResult kalman_lqg(const std::vector<MatrixXd>& A, const std::vector<MatrixXd>& B,
                           const std::vector<std::vector<MatrixXd>>& C, const MatrixXd& C0, const MatrixXd& H,
                           const std::vector<MatrixXd>& D, const MatrixXd& D0, const MatrixXd& E0,
                           const std::vector<MatrixXd>& Q, const MatrixXd& R, const VectorXd& X1, const MatrixXd& S1,
                           const KalmanLqgOptions& o) {
  return solve(LqgDynamics{A, B, C}, true, C0, H, D, D0, E0, Q, R, X1, S1, o);
}

}  // namespace wristlab
