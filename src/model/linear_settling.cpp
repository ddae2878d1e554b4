#include "wristlab/model/linear_settling.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/linearization.hpp"

namespace wristlab {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

Matrix6 system_matrix(const LinearizedModel& lin) {
  const Eigen::Matrix3d Minv = lin.M.inverse();
  Matrix6 A = Matrix6::Zero();
  A.topRightCorner<3, 3>().setIdentity();
  A.bottomLeftCorner<3, 3>() = -Minv * lin.K;
  A.bottomRightCorner<3, 3>() = -Minv * lin.B;
  return A;
}

}  // namespace

double LinearSettling::reach(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) const {
  const Eigen::Vector3d e = q - equilibrium;
  const double twice_energy = e.dot(stiffness * e) + qd.dot(mass * qd);
  return std::sqrt(std::max(0.0, twice_energy) / min_stiffness);
}

void LinearSettling::advance(Eigen::Vector3d& q, Eigen::Vector3d& qd, double h) const {
  Eigen::Matrix<double, 6, 1> x;
  x << q - equilibrium, qd;
  // The grid's own spacing in the last bits (t_start + k dt) is the same step.
  if (std::abs(h - dt) <= 1e-10 * dt) {
    x = sample_step * x;
  } else {
    x = (system * h).exp() * x;
  }
  q = equilibrium + x.head<3>();
  qd = x.tail<3>();
}

std::optional<LinearSettling> linear_settling(const DynamicsModel& m, const Eigen::Vector3d& held_torque,
                                              const Eigen::Vector3d& q_guess, double dt) {
  if (!held_torque.allFinite() || !q_guess.allFinite() || !(dt > 0.0)) return std::nullopt;
  // Newton on tau_K(q) + g(q) = tau; its Jacobian is Kt(q) = K(q) + dg/dq. From a guess a degree or so away it
  // converges to rounding in three or four steps.
  Eigen::Vector3d q = q_guess;
  bool converged = false;
  for (int it = 0; it < 30 && !converged; ++it) {
    if (!validate_rest_posture(q).empty()) return std::nullopt;
    const Eigen::Matrix3d Kt = stiffness_matrix(m, q) + gravity_stiffness(m, q);
    const Eigen::Vector3d dq = Kt.partialPivLu().solve(static_torque(m, q) - held_torque);
    if (!dq.allFinite()) return std::nullopt;
    q -= dq;
    converged = dq.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + q.lpNorm<Eigen::Infinity>());
  }
  if (!converged || !validate_rest_posture(q).empty()) return std::nullopt;

  const LinearizedModel lin = linearize_at_rest(m, q);
  const Eigen::Matrix3d K = 0.5 * (lin.K + lin.K.transpose());  // symmetric up to rounding
  const double k_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(K, Eigen::EigenvaluesOnly)
                           .eigenvalues()
                           .minCoeff();
  const double b_min =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (lin.B + lin.B.transpose()),
                                                     Eigen::EigenvaluesOnly)
          .eigenvalues()
          .minCoeff();
  if (!(k_min > 0.0) || !(b_min >= 0.0)) return std::nullopt;

  LinearSettling s;
  s.equilibrium = q;
  s.mass = lin.M;
  s.stiffness = K;
  s.min_stiffness = k_min;
  s.dt = dt;
  s.system = system_matrix(lin);
  s.sample_step = (s.system * dt).exp();
  if (!s.sample_step.allFinite()) return std::nullopt;
  return s;
}

}  // namespace wristlab
