#include "wristlab/model/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "wristlab/common/error.hpp"
#include "wristlab/model/distal_body.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

// Approximations 1 and 2 keep the couplings of K and B; Approximation 3 keeps the diagonal.
Eigen::Matrix3d maybe_diagonal(const Eigen::Matrix3d& m, Approximation a) {
  if (a == Approximation::kDecoupled) return m.diagonal().asDiagonal();
  return m;
}

using dynamics_kernel::jacobian;
using dynamics_kernel::jacobian_dot;
using Trig = dynamics_kernel::Trig<double>;

Eigen::Vector3d full_gravity_torque(const DynamicsModel& m, const Trig& t) {
  return m.tool ? dynamics_kernel::body_gravity_torque(m, t)
                : dynamics_kernel::hand_gravity_torque(m.hand_weight_moment, t);
}

// Hand (+ tool) inertia about the wrist centre times a body-frame vector.
Eigen::Vector3d inertia_times(const DynamicsModel& m, const Eigen::Vector3d& w) {
  return m.tool ? dynamics_kernel::body_inertia_times(m.body_inertia, w)
                : Eigen::Vector3d(m.hand_inertia.cwiseProduct(w));
}

// Euler's equations about the fixed wrist centre in body axes: I wdot_v + w x I w, wdot_v the
// velocity part Jdot qdot of the angular acceleration.
Eigen::Vector3d body_velocity_torque(const DynamicsModel& m, const Trig& t, const Eigen::Matrix3d& J,
                                     const Eigen::Vector3d& qd) {
  const Eigen::Vector3d w = J * qd;
  return inertia_times(m, jacobian_dot(t, qd) * qd) + w.cross(inertia_times(m, w));
}

}  // namespace

DynamicsModel::DynamicsModel(const Parameters& p)
    : tool(has_tool(p)),
      hand_inertia(p.I_Hx, p.I_Hy, p.I_Hz),
      first_moment(0.0, -p.m * p.l, 0.0),
      forearm_inertia(p.I_Ay),
      gravity(p.g),
      hand_weight_moment(p.g * p.l * p.m),
      stiffness(joint_stiffness(p)),
      damping(joint_damping(p)) {
  // Table 2-3's hand needs no tensor (its terms are written out); spare the per-state callers
  // of the Parameters overloads the parallel-axis sum.
  if (!tool) return;
  const DistalBody body = distal_body(p);
  body_inertia = body.inertia;
  first_moment = body.first_moment;
}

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
  if (a != Approximation::kFull && a != Approximation::kNoVelocity && has_tool(p))
    return mass_matrix(lumped_hand(p), q, a);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: {
      return mass_matrix(DynamicsModel(p), q);
    }
    case Approximation::kLinearized: {  // Eq. 2-6
      const double b = q[1] * p.I_Hx, c = q[2] * (p.I_Hy - p.I_Hz);
      M << p.I_Hy + p.I_Ay, c, b,  //
          c, p.I_Hz, 0.0,          //
          b, 0.0, p.I_Hx;
      return M;
    }
    case Approximation::kDecoupled:  // Eq. 2-7
      M.diagonal() << p.I_Hy + p.I_Ay, p.I_Hz, p.I_Hx;
      return M;
  }
  return M;
}

Eigen::Vector3d velocity_product(const Parameters& p, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, Approximation a) {
  if (a != Approximation::kFull) return Eigen::Vector3d::Zero();
  // Euler's equations about the fixed wrist centre, mapped to the joint axes by J^T.
  const Trig t(q);
  const Eigen::Matrix3d J = jacobian(t);
  return J.transpose() * body_velocity_torque(DynamicsModel(p), t, J, qd);
}

Eigen::Vector3d damping_torque(const Parameters& p, const Eigen::Vector3d& qd, Approximation a) {
  return maybe_diagonal(joint_damping(p), a) * qd;
}

Eigen::Vector3d stiffness_torque(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  return maybe_diagonal(joint_stiffness(p), a) * q;
}

Eigen::Vector3d gravity_torque(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  if (a != Approximation::kFull && a != Approximation::kNoVelocity && has_tool(p))
    return gravity_torque(lumped_hand(p), q, a);
  const double glm = p.g * p.l * p.m;
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: {
      const Trig t(q);
      return full_gravity_torque(DynamicsModel(p), t);
    }
    case Approximation::kLinearized: return glm * Eigen::Vector3d(-q[1], -q[0], -1.0);
    case Approximation::kDecoupled: return Eigen::Vector3d(0.0, 0.0, -glm);
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Matrix3d gravity_stiffness(const Parameters& p, const Eigen::Vector3d& q) {
  // Second derivatives of the third row r of hand_orientation(): V = g r(q) . h.
  const Trig t(q);
  const DistalBody body = distal_body(p);
  const Eigen::Vector3d& h = body.first_moment;
  const double r1 = t.sb * t.sa * t.cg + t.sg * t.ca, r2 = t.cg * t.ca - t.sb * t.sg * t.sa;
  Eigen::Matrix3d H;
  H(0, 0) = h[0] * t.cb * t.sa - h[1] * r1 - h[2] * r2;
  H(0, 1) = h[0] * t.sb * t.ca + h[1] * t.cb * t.ca * t.cg - h[2] * t.cb * t.sg * t.ca;
  H(0, 2) = h[1] * (-t.sb * t.ca * t.sg - t.cg * t.sa) + h[2] * (t.sg * t.sa - t.sb * t.cg * t.ca);
  H(1, 1) = h[0] * t.cb * t.sa - h[1] * t.sb * t.sa * t.cg + h[2] * t.sb * t.sg * t.sa;
  H(1, 2) = -h[1] * t.cb * t.sa * t.sg - h[2] * t.cb * t.cg * t.sa;
  H(2, 2) = -h[1] * r1 - h[2] * r2;
  H(1, 0) = H(0, 1);
  H(2, 0) = H(0, 2);
  H(2, 1) = H(1, 2);
  return p.g * H;
}

Eigen::Vector3d static_torque(const Parameters& p, const Eigen::Vector3d& q, Approximation a) {
  return stiffness_torque(p, q, a) + gravity_torque(p, q, a);
}

StateDynamics full_dynamics(const Parameters& p, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd) {
  return full_dynamics(DynamicsModel(p), q, qd, qdd);
}

StateDynamics full_dynamics(const DynamicsModel& m, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd) {
  const Trig t(q);
  const Eigen::Matrix3d J = jacobian(t);
  StateDynamics d;
  d.mass_matrix = dynamics_kernel::mass_matrix(m, J);
  TorqueComponents& f = d.torques;
  f.acceleration = d.mass_matrix * qdd;
  f.velocity_product = J.transpose() * body_velocity_torque(m, t, J, qd);
  f.damping = m.damping * qd;
  f.stiffness = m.stiffness * q;
  f.gravity = full_gravity_torque(m, t);
  f.total = f.acceleration + f.velocity_product + f.damping + f.stiffness + f.gravity;
  return d;
}

TorqueComponents inverse_dynamics(const Parameters& p, const Eigen::Vector3d& q,
                                  const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                  Approximation a) {
  if (a == Approximation::kFull) return full_dynamics(p, q, qd, qdd).torques;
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
  return inverse_dynamics_total(DynamicsModel(p), q, qd, qdd);
}

Eigen::Vector3d forward_acceleration(const Parameters& p, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& qd, const Eigen::Vector3d& tau) {
  return forward_acceleration(DynamicsModel(p), q, qd, tau);
}

Eigen::Vector3d forward_acceleration(const DynamicsModel& m, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& qd, const Eigen::Vector3d& tau) {
  const StateDynamics d = full_dynamics(m, q, qd, Eigen::Vector3d::Zero());
  return d.mass_matrix.llt().solve(tau - d.torques.total);
}

Eigen::Matrix<double, 3, 6> forward_acceleration_jacobian(const DynamicsModel& m,
                                                          const Eigen::Vector3d& q,
                                                          const Eigen::Vector3d& qd,
                                                          const Eigen::Vector3d& tau) {
  // tau = ID(q, qd, qdd(q, qd)) for all (q, qd), so 0 = dID/d(q, qd) + M dqdd/d(q, qd).
  const StateDynamics d = full_dynamics(m, q, qd, Eigen::Vector3d::Zero());
  const Eigen::LLT<Eigen::Matrix3d> llt(d.mass_matrix);
  const Eigen::Vector3d qdd = llt.solve(tau - d.torques.total);
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
  Eigen::Matrix<Dual, 3, 1> qx, qdx;
  for (int i = 0; i < 3; ++i) {
    qx[i] = Dual(q[i], 6, i);
    qdx[i] = Dual(qd[i], 6, 3 + i);
  }
  const Eigen::Matrix<Dual, 3, 1> id = inverse_dynamics_total(m, qx, qdx, qdd.cast<Dual>().eval());
  Eigen::Matrix<double, 3, 6> did;
  for (int i = 0; i < 3; ++i) did.row(i) = id[i].derivatives().transpose();
  return -llt.solve(did);
}

double kinetic_energy(const Parameters& p, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  const Eigen::Vector3d w = angular_velocity_jacobian(q) * qd;
  return 0.5 * (w.dot(inertia_times(DynamicsModel(p), w)) + p.I_Ay * qd[0] * qd[0]);
}

double elastic_potential(const Parameters& p, const Eigen::Vector3d& q) {
  return 0.5 * q.dot(joint_stiffness(p) * q);
}

double gravitational_potential(const Parameters& p, const Eigen::Vector3d& q) {
  const double sa = std::sin(q[0]), ca = std::cos(q[0]);
  const double sb = std::sin(q[1]);
  const double sg = std::sin(q[2]), cg = std::cos(q[2]);
  double v = -p.g * p.m * p.l * (ca * sg + sa * sb * cg);  // Eq. 2-35, last term
  if (has_tool(p)) v += p.g * p.tool.mass_kg * hand_orientation(q).row(2).dot(p.tool.com_m);
  return v;
}

double potential_energy(const Parameters& p, const Eigen::Vector3d& q) {
  return elastic_potential(p, q) + gravitational_potential(p, q);
}

}  // namespace wristlab
