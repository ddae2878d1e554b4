#include "wristlab/model/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/distal_body.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/numerics/dual.hpp"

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

// The limits in radians, and f_j(0), f_j'(0), f_j''(0) by the kernel's own exponentials at 0
// (so that phi_j'' is exactly zero at neutral). Sets that come from files, configs or Python are
// checked already; one built in code with arrays of the wrong size is refused here.
LimitStiffness limit_stiffness_of(const StiffnessLimits& s) {
  if (const std::string problem = s.validate(); !problem.empty()) throw InputError(problem);
  LimitStiffness l;
  l.active = true;
  for (int j = 0; j < 3; ++j) {
    const auto i = static_cast<std::size_t>(j);
    l.theta_minus[j] = s.theta_minus_deg[i] * kDeg;
    l.theta_plus[j] = s.theta_plus_deg[i] * kDeg;
    l.k_minus[j] = s.k_minus[i];
    l.k_plus[j] = s.k_plus[i];
    l.width[j] = s.width_deg[i] * kDeg;
  }
  for (int j = 0; j < 3; ++j) {
    const dynamics_kernel::LimitExponentials<double> e(l, j, 0.0);
    const double w = l.width[j];
    l.f2[j] = e.plus + e.minus;
    l.f1[j] = w * (e.plus - e.minus);
    l.f0[j] = w * w * (e.plus + e.minus);
  }
  return l;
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
      damping(joint_damping(p)),
      lumped_inertia(hand_inertia),
      lumped_weight_moment(hand_weight_moment),
      hand_potential_moment(-p.g * p.m * p.l),
      tool_weight(p.g * p.tool.mass_kg),
      tool_com(p.tool.com_m) {
  if (p.stiffness_limits) limits = limit_stiffness_of(*p.stiffness_limits);
  // Table 2-3's hand needs no tensor (its terms are written out), and is its own lumped hand.
  if (!tool) return;
  const DistalBody body = distal_body(p);
  body_inertia = body.inertia;
  first_moment = body.first_moment;
  const Parameters lumped = lumped_hand(p);
  lumped_inertia = Eigen::Vector3d(lumped.I_Hx, lumped.I_Hy, lumped.I_Hz);
  lumped_weight_moment = lumped.g * lumped.l * lumped.m;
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

Eigen::Matrix3d dynamics_detail::approximate_mass_matrix(const DynamicsModel& m, const Eigen::Vector3d& q,
                                                         Approximation a) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  // The approximations on the lumped hand (lumped_hand(): the hand's own without a tool).
  const Eigen::Vector3d& I = m.lumped_inertia;
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: return mass_matrix(m, q);
    case Approximation::kLinearized: {  // Eq. 2-6
      const double b = q[1] * I[0], c = q[2] * (I[1] - I[2]);
      M << I[1] + m.forearm_inertia, c, b,  //
          c, I[2], 0.0,                     //
          b, 0.0, I[0];
      return M;
    }
    case Approximation::kDecoupled:  // Eq. 2-7
      M.diagonal() << I[1] + m.forearm_inertia, I[2], I[0];
      return M;
  }
  return M;
}

Eigen::Vector3d velocity_product(const DynamicsModel& m, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, Approximation a) {
  if (a != Approximation::kFull) return Eigen::Vector3d::Zero();
  // Euler's equations about the fixed wrist centre, mapped to the joint axes by J^T.
  const Trig t(q);
  const Eigen::Matrix3d J = jacobian(t);
  return J.transpose() * body_velocity_torque(m, t, J, qd);
}

Eigen::Vector3d damping_torque(const DynamicsModel& m, const Eigen::Vector3d& qd, Approximation a) {
  return maybe_diagonal(m.damping, a) * qd;
}

Eigen::Vector3d stiffness_torque(const DynamicsModel& m, const Eigen::Vector3d& q, Approximation a) {
  if (m.limits.active && (a == Approximation::kFull || a == Approximation::kNoVelocity))
    return dynamics_kernel::elastic_torque(m, q);
  return maybe_diagonal(m.stiffness, a) * q;
}

Eigen::Matrix3d stiffness_matrix(const DynamicsModel& m, const Eigen::Vector3d& q) {
  if (!m.limits.active) return m.stiffness;
  Eigen::Matrix3d K = m.stiffness;
  for (int j = 0; j < 3; ++j) K(j, j) += dynamics_kernel::limit_stiffness(m.limits, j, q[j]);
  return K;
}

Eigen::Vector3d gravity_torque(const DynamicsModel& m, const Eigen::Vector3d& q, Approximation a) {
  const double glm = m.lumped_weight_moment;
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: return full_gravity_torque(m, Trig(q));
    case Approximation::kLinearized: return glm * Eigen::Vector3d(-q[1], -q[0], -1.0);
    case Approximation::kDecoupled: return Eigen::Vector3d(0.0, 0.0, -glm);
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Matrix3d gravity_stiffness(const DynamicsModel& m, const Eigen::Vector3d& q) {
  // Second derivatives of world_vertical(), the third row of hand_orientation(): V = g z(q) . h.
  const Trig t(q);
  const Eigen::Vector3d& h = m.first_moment;
  const Eigen::Vector3d z = dynamics_kernel::world_vertical(t);
  const double r1 = z[1], r2 = z[2];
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
  return m.gravity * H;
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
  f.stiffness = m.limits.active ? dynamics_kernel::elastic_torque(m, q) : Eigen::Vector3d(m.stiffness * q);
  f.gravity = full_gravity_torque(m, t);
  f.total = f.acceleration + f.velocity_product + f.damping + f.stiffness + f.gravity;
  return d;
}

TorqueComponents inverse_dynamics(const DynamicsModel& m, const Eigen::Vector3d& q,
                                  const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                  Approximation a) {
  if (a == Approximation::kFull) return full_dynamics(m, q, qd, qdd).torques;
  TorqueComponents t;
  t.acceleration = mass_matrix(m, q, a) * qdd;
  t.velocity_product = velocity_product(m, q, qd, a);
  t.damping = damping_torque(m, qd, a);
  t.stiffness = stiffness_torque(m, q, a);
  t.gravity = gravity_torque(m, q, a);
  t.total = t.acceleration + t.velocity_product + t.damping + t.stiffness + t.gravity;
  return t;
}

Eigen::Vector3d forward_acceleration(const DynamicsModel& m, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& qd, const Eigen::Vector3d& tau) {
  const StateDynamics d = full_dynamics(m, q, qd, Eigen::Vector3d::Zero());
  return d.mass_matrix.llt().solve(tau - d.torques.total);
}

ForwardAccelerationDerivatives forward_acceleration_derivatives(const DynamicsModel& m, const Eigen::Vector3d& q,
                                                                const Eigen::Vector3d& qd, const Eigen::Vector3d& tau) {
  // tau = ID(q, qd, qdd(q, qd)) for all (q, qd), so 0 = dID/d(q, qd) + M dqdd/d(q, qd).
  const StateDynamics d = full_dynamics(m, q, qd, Eigen::Vector3d::Zero());
  const Eigen::LLT<Eigen::Matrix3d> llt(d.mass_matrix);
  ForwardAccelerationDerivatives out;
  out.qdd = llt.solve(tau - d.torques.total);
  using D6 = Dual<6>;
  Eigen::Matrix<D6, 3, 1> qx, qdx;
  for (int i = 0; i < 3; ++i) {
    qx[i] = D6::variable(q[i], i);
    qdx[i] = D6::variable(qd[i], 3 + i);
  }
  const Eigen::Matrix<D6, 3, 1> id = inverse_dynamics_total<D6>(m, qx, qdx, out.qdd.cast<D6>().eval());
  Eigen::Matrix<double, 3, 6> did;
  for (int i = 0; i < 3; ++i) did.row(i) = id[i].derivative.head<6>().transpose();
  out.d_state = -llt.solve(did);
  out.d_torque = llt.solve(Eigen::Matrix3d::Identity());
  return out;
}

Eigen::Matrix<double, 3, 6> forward_acceleration_jacobian(const DynamicsModel& m,
                                                          const Eigen::Vector3d& q,
                                                          const Eigen::Vector3d& qd,
                                                          const Eigen::Vector3d& tau) {
  return forward_acceleration_derivatives(m, q, qd, tau).d_state;
}

double kinetic_energy(const DynamicsModel& m, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  const Eigen::Vector3d w = jacobian(Trig(q)) * qd;
  return 0.5 * (w.dot(inertia_times(m, w)) + m.forearm_inertia * qd[0] * qd[0]);
}

double elastic_potential(const DynamicsModel& m, const Eigen::Vector3d& q) {
  if (m.limits.active) return dynamics_kernel::elastic_energy(m, q);
  return 0.5 * q.dot(m.stiffness * q);
}

double gravitational_potential(const DynamicsModel& m, const Eigen::Vector3d& q) {
  const Trig t(q);
  double v = m.hand_potential_moment * (t.ca * t.sg + t.sa * t.sb * t.cg);  // Eq. 2-35, last term
  if (m.tool) {
    const Eigen::Vector3d z = dynamics_kernel::world_vertical(t);
    const Eigen::Vector3d& c = m.tool_com;
    v += m.tool_weight * (z[0] * c[0] + (z[1] * c[1] + z[2] * c[2]));  // as Eigen sums a row of three
  }
  return v;
}

double potential_energy(const DynamicsModel& m, const Eigen::Vector3d& q) {
  return elastic_potential(m, q) + gravitational_potential(m, q);
}

}  // namespace wristlab
