#include "wristlab/model/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

Eigen::Vector3d hand_inertia(const Parameters& p) { return {p.I_Hx, p.I_Hy, p.I_Hz}; }

// Approximations 1 and 2 keep the couplings of K and B; Approximation 3 keeps the diagonal.
Eigen::Matrix3d maybe_diagonal(const Eigen::Matrix3d& m, Approximation a) {
  if (a == Approximation::kDecoupled) return m.diagonal().asDiagonal();
  return m;
}

}  // namespace

std::string_view to_string(Approximation a) {
  switch (a) {
    case Approximation::kFull: return "full";
    case Approximation::kNoVelocity: return "no-velocity";
    case Approximation::kLinearized: return "linearized";
    case Approximation::kDecoupled: return "decoupled";
  }
  return "full";
}

std::vector<Approximation> all_approximations() {
  return {Approximation::kFull, Approximation::kNoVelocity, Approximation::kLinearized,
          Approximation::kDecoupled};
}

Approximation approximation_from_string(std::string_view name) {
  for (Approximation a : all_approximations())
    if (to_string(a) == name) return a;
  throw InputError("unknown approximation '" + std::string(name) +
                   "' (valid: full, no-velocity, linearized, decoupled)");
}

Eigen::Matrix3d mass_matrix(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  Eigen::Matrix3d M;
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: {
      const Eigen::Matrix3d J = angular_velocity_jacobian(q);
      M.noalias() = J.transpose() * hand_inertia(p).asDiagonal() * J;
      M(0, 0) += p.I_Ay;
      // Exactly symmetric (the product above can differ in the last bit across the diagonal).
      M(1, 0) = M(0, 1);
      M(2, 0) = M(0, 2);
      M(2, 1) = M(1, 2);
      return M;
    }
    case Approximation::kLinearized: {  // Eq. 2-6
      const double b = q[1] * p.I_Hx, c = q[2] * (p.I_Hy - p.I_Hz);
      M << p.I_Hy + p.I_Ay, c, b,  //
          c, p.I_Hz, 0.0,          //
          b, 0.0, p.I_Hx;
      return M;
    }
    case Approximation::kDecoupled:  // Eq. 2-7
      M.setZero();
      M.diagonal() << p.I_Hy + p.I_Ay, p.I_Hz, p.I_Hx;
      return M;
  }
  return M;
}

Eigen::Vector3d velocity_product(const Parameters& p, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, Approximation a) {
  if (a != Approximation::kFull) return Eigen::Vector3d::Zero();
  // Euler's equations about the fixed wrist centre, mapped to the joint axes by J^T.
  const Eigen::Matrix3d J = angular_velocity_jacobian(q);
  const Eigen::Vector3d I = hand_inertia(p);
  const Eigen::Vector3d w = J * qd;
  const Eigen::Vector3d Iw = I.cwiseProduct(w);
  const Eigen::Vector3d body =
      I.cwiseProduct(angular_velocity_jacobian_dot(q, qd) * qd) + w.cross(Iw);
  return J.transpose() * body;
}

Eigen::Vector3d damping_torque(const Parameters& p, const Eigen::Vector3d& qd, Approximation a) {
  return maybe_diagonal(p.B, a) * qd;
}

Eigen::Vector3d stiffness_torque(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  return maybe_diagonal(p.K, a) * q;
}

Eigen::Vector3d gravity_torque(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  const double glm = p.g * p.l * p.m;
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: {
      const double sa = std::sin(q[0]), ca = std::cos(q[0]);
      const double sb = std::sin(q[1]), cb = std::cos(q[1]);
      const double sg = std::sin(q[2]), cg = std::cos(q[2]);
      return glm * Eigen::Vector3d(sa * sg - ca * cg * sb, -cb * cg * sa, sa * sb * sg - ca * cg);
    }
    case Approximation::kLinearized: return glm * Eigen::Vector3d(-q[1], -q[0], -1.0);
    case Approximation::kDecoupled: return Eigen::Vector3d(0.0, 0.0, -glm);
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d static_torque(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  return stiffness_torque(p, q, a) + gravity_torque(p, q, a);
}

TorqueComponents inverse_dynamics(const Parameters& p, const Eigen::Vector3d& q,
                                  const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                  Approximation a) {
  TorqueComponents t;
  t.acceleration = mass_matrix(p, q, a) * qdd;
  t.velocity_product = velocity_product(p, q, qd, a);
  t.damping = damping_torque(p, qd, a);
  t.stiffness = stiffness_torque(p, q, a);
  t.gravity = gravity_torque(p, q, a);
  t.total = t.acceleration + t.velocity_product + t.damping + t.stiffness + t.gravity;
  return t;
}

Eigen::Vector3d inverse_dynamics_total(const Parameters& p, const Eigen::Vector3d& q,
                                       const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd) {
  // Body-frame Newton-Euler: J^T (I_H (J qdd + Jdot qd) + w x I_H w) + I_Ay qdd_a + ...
  const Eigen::Matrix3d J = angular_velocity_jacobian(q);
  const Eigen::Vector3d I = hand_inertia(p);
  const Eigen::Vector3d w = J * qd;
  const Eigen::Vector3d wdot = J * qdd + angular_velocity_jacobian_dot(q, qd) * qd;
  Eigen::Vector3d tau = J.transpose() * (I.cwiseProduct(wdot) + w.cross(I.cwiseProduct(w)));
  tau[0] += p.I_Ay * qdd[0];
  tau.noalias() += p.B * qd + p.K * q;
  return tau + gravity_torque(p, q);
}

Eigen::Vector3d forward_acceleration(const Parameters& p, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& qd, const Eigen::Vector3d& tau) {
  const Eigen::Vector3d bias = velocity_product(p, q, qd) + p.B * qd + p.K * q + gravity_torque(p, q);
  return mass_matrix(p, q).llt().solve(tau - bias);
}

double kinetic_energy(const Parameters& p, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  const Eigen::Vector3d w = angular_velocity_jacobian(q) * qd;
  return 0.5 * (w.dot(hand_inertia(p).cwiseProduct(w)) + p.I_Ay * qd[0] * qd[0]);
}

double elastic_potential(const Parameters& p, const Eigen::Vector3d& q) {
  return 0.5 * q.dot(p.K * q);
}

double gravitational_potential(const Parameters& p, const Eigen::Vector3d& q) {
  const double sa = std::sin(q[0]), ca = std::cos(q[0]);
  const double sb = std::sin(q[1]);
  const double sg = std::sin(q[2]), cg = std::cos(q[2]);
  return -p.g * p.m * p.l * (ca * sg + sa * sb * cg);  // Eq. 2-35, last term
}

double potential_energy(const Parameters& p, const Eigen::Vector3d& q) {
  return elastic_potential(p, q) + gravitational_potential(p, q);
}

}  // namespace wristlab
