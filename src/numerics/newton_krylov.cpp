#include "wristlab/numerics/newton_krylov.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace wristlab {
namespace {

double tolerance_at(const Eigen::VectorXd& x, const NewtonKrylovOptions& o) {
  return o.absolute_tolerance + o.relative_tolerance * (x.size() ? x.cwiseAbs().maxCoeff() : 0.0);
}

// GMRES on J d = -f from d = 0 with J p = (F(x + h p) - f) / h. Arnoldi with modified
// Gram-Schmidt and Givens rotations of the Hessenberg matrix (Saad 2003, Algorithm 6.9); stops at
// |J d + f|_2 <= forcing |f|_2, at the iteration limit, or at a lucky breakdown. False when a
// difference product could not be evaluated.
bool gmres_step(const ResidualFunction& F, const Eigen::VectorXd& x, const Eigen::VectorXd& f,
                const NewtonKrylovOptions& o, Eigen::VectorXd& d, int& evaluations) {
  const Eigen::Index n = x.size();
  const int m = o.max_krylov_dimension;
  const double beta = f.norm();
  const double h = o.difference_step * (1.0 + x.norm());
  Eigen::MatrixXd V(n, m + 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  Eigen::VectorXd cs = Eigen::VectorXd::Zero(m), sn = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m + 1);
  g[0] = beta;
  V.col(0) = -f / beta;
  Eigen::VectorXd w(n), fp(n);
  int k = 0;
  while (k < m) {
    ++evaluations;
    if (!F(x + h * V.col(k), fp) || !fp.allFinite()) return false;
    w = (fp - f) / h;
    for (int i = 0; i <= k; ++i) {
      H(i, k) = V.col(i).dot(w);
      w -= H(i, k) * V.col(i);
    }
    H(k + 1, k) = w.norm();
    for (int i = 0; i < k; ++i) {  // the earlier rotations on the new column
      const double a = H(i, k), b = H(i + 1, k);
      H(i, k) = cs[i] * a + sn[i] * b;
      H(i + 1, k) = -sn[i] * a + cs[i] * b;
    }
    const double r = std::hypot(H(k, k), H(k + 1, k));
    const bool breakdown = H(k + 1, k) <= 1e-14 * beta;
    if (!breakdown) V.col(k + 1) = w / H(k + 1, k);
    cs[k] = r > 0.0 ? H(k, k) / r : 1.0;
    sn[k] = r > 0.0 ? H(k + 1, k) / r : 0.0;
    H(k, k) = r;
    H(k + 1, k) = 0.0;
    g[k + 1] = -sn[k] * g[k];
    g[k] = cs[k] * g[k];
    ++k;
    if (breakdown || std::abs(g[k]) <= o.forcing * beta) break;
  }
  const Eigen::VectorXd y =
    H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
  d = V.leftCols(k) * y;
  return d.allFinite();
}

}  // namespace

NewtonKrylovResult newton_krylov(const ResidualFunction& F, const Eigen::VectorXd& x0,
                                 const NewtonKrylovOptions& o) {
  NewtonKrylovResult r;
  r.x = x0;
  r.residual.resize(x0.size());
  ++r.evaluations;
  if (!F(r.x, r.residual) || !r.residual.allFinite()) {
    r.message = "the residual is not defined at the first point";
    return r;
  }
  if (r.residual.size() != x0.size()) {
    r.message = "the residual has " + std::to_string(r.residual.size()) + " elements for " + std::to_string(x0.size()) +
                " unknowns";
    return r;
  }
  Eigen::VectorXd d, trial(x0.size()), f_trial(x0.size());
  for (;;) {
    if (r.residual.size() == 0 || r.residual.cwiseAbs().maxCoeff() <= tolerance_at(r.x, o)) {
      r.converged = true;
      return r;
    }
    if (r.newton_steps >= o.max_newton_steps) {
      r.message = "no convergence in max_newton_steps = " + std::to_string(o.max_newton_steps);
      return r;
    }
    ++r.newton_steps;
    if (!gmres_step(F, r.x, r.residual, o, d, r.evaluations)) {
      r.message = "a directional difference of the residual is not defined";
      return r;
    }
    const double norm = r.residual.norm();
    double step = 1.0;
    bool accepted = false;
    for (int b = 0; b <= o.max_backtracks && !accepted; ++b, step *= 0.5) {
      trial = r.x + step * d;
      ++r.evaluations;
      accepted = F(trial, f_trial) && f_trial.allFinite() && f_trial.norm() <= (1.0 - 1e-4 * step) * norm;
    }
    if (!accepted) {
      r.message = "the Newton step does not decrease the residual (a stall: start closer)";
      return r;
    }
    r.x = trial;
    r.residual = f_trial;
  }
}

}  // namespace wristlab
