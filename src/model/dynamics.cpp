#include "wristlab/model/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/model/distal_body.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

Eigen::Vector3d hand_inertia(const Parameters& p) { return {p.I_Hx, p.I_Hy, p.I_Hz}; }

// Approximations 1 and 2 keep the couplings of K and B; Approximation 3 keeps the diagonal.
Eigen::Matrix3d maybe_diagonal(const Eigen::Matrix3d& m, Approximation a) {
  if (a == Approximation::kDecoupled) return m.diagonal().asDiagonal();
  return m;
}

// The sines and cosines of a posture, computed once per state.
struct Trig {
  double sa, ca, sb, cb, sg, cg;
  explicit Trig(const Eigen::Vector3d& q)
      : sa(std::sin(q[0])), ca(std::cos(q[0])), sb(std::sin(q[1])), cb(std::cos(q[1])),
        sg(std::sin(q[2])), cg(std::cos(q[2])) {}
};

// Eq. 2-29, as angular_velocity_jacobian() and its time derivative.
Eigen::Matrix3d jacobian(const Trig& t) {
  Eigen::Matrix3d J;
  J << t.sb, 0, 1,  //
      t.cb * t.cg, t.sg, 0,  //
      -t.cb * t.sg, t.cg, 0;
  return J;
}

Eigen::Matrix3d jacobian_dot(const Trig& t, const Eigen::Vector3d& qd) {
  Eigen::Matrix3d Jd;
  Jd << t.cb * qd[1], 0, 0,  //
      -t.sb * t.cg * qd[1] - t.cb * t.sg * qd[2], t.cg * qd[2], 0,  //
      t.sb * t.sg * qd[1] - t.cb * t.cg * qd[2], -t.sg * qd[2], 0;
  return Jd;
}

// The Table 2-3 hand's gravity torque, Eq. 2-2 (centre of mass at (0, -l, 0)).
Eigen::Vector3d hand_gravity_torque(const Parameters& p, const Trig& t) {
  const double glm = p.g * p.l * p.m;
  return glm * Eigen::Vector3d(t.sa * t.sg - t.ca * t.cg * t.sb, -t.cb * t.cg * t.sa,
                               t.sa * t.sb * t.sg - t.ca * t.cg);
}

// With a tool: the gradient of V = g z . h for the first moment h of hand plus tool and z the
// world's vertical in hand axes (the third row of hand_orientation()). z changes as -w x z, so
// dV/dt = g (h x z) . w and dV/dq = g J^T (h x z).
Eigen::Vector3d body_gravity_torque(const Parameters& p, const Trig& t, const Eigen::Matrix3d& J) {
  const Eigen::Vector3d h = Eigen::Vector3d(0.0, -p.m * p.l, 0.0) + p.tool.mass_kg * p.tool.com_m;
  const Eigen::Vector3d z(-t.cb * t.sa, t.sb * t.sa * t.cg + t.sg * t.ca, t.cg * t.ca - t.sb * t.sg * t.sa);
  return p.g * (J.transpose() * h.cross(z));
}

Eigen::Vector3d full_gravity_torque(const Parameters& p, const Trig& t, const Eigen::Matrix3d& J, bool tool) {
  return tool ? body_gravity_torque(p, t, J) : hand_gravity_torque(p, t);
}

// Hand (+ tool) inertia about the wrist centre times a body-frame vector: the diagonal
// Table 2-3 hand alone, the full tensor with a tool.
class BodyInertia {
 public:
  explicit BodyInertia(const Parameters& p) : diagonal_(hand_inertia(p)), tool_(has_tool(p)) {
    if (!tool_) return;
    // distal_body(p).inertia, written out: I_H + I_t + m_t (|c|^2 1 - c c^T).
    const Eigen::Vector3d& c = p.tool.com_m;
    const double m = p.tool.mass_kg, cc = c.squaredNorm();
    full_ = p.tool.inertia_kg_m2;
    for (int i = 0; i < 3; ++i) {
      full_(i, i) += diagonal_[i] + m * cc;
      for (int j = 0; j < 3; ++j) full_(i, j) -= m * c[i] * c[j];
    }
  }
  bool tool() const { return tool_; }
  Eigen::Vector3d operator*(const Eigen::Vector3d& w) const {
    return tool_ ? Eigen::Vector3d(full_ * w) : Eigen::Vector3d(diagonal_.cwiseProduct(w));
  }
  // J^T I J, exactly symmetric (the product can differ in the last bit across the diagonal).
  Eigen::Matrix3d congruence(const Eigen::Matrix3d& J) const {
    Eigen::Matrix3d M;
    if (tool_) M.noalias() = J.transpose() * full_ * J;
    else M.noalias() = J.transpose() * diagonal_.asDiagonal() * J;
    M(1, 0) = M(0, 1);
    M(2, 0) = M(0, 2);
    M(2, 1) = M(1, 2);
    return M;
  }

 private:
  Eigen::Vector3d diagonal_;
  bool tool_;
  Eigen::Matrix3d full_;
};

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
  if (a != Approximation::kFull && a != Approximation::kNoVelocity && has_tool(p))
    return mass_matrix(lumped_hand(p), q, a);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  switch (a) {
    case Approximation::kFull:
    case Approximation::kNoVelocity: {
      M = BodyInertia(p).congruence(angular_velocity_jacobian(q));
      M(0, 0) += p.I_Ay;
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
  const BodyInertia I(p);
  const Eigen::Vector3d w = J * qd;
  const Eigen::Vector3d body = I * (jacobian_dot(t, qd) * qd) + w.cross(I * w);
  return J.transpose() * body;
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
      return has_tool(p) ? body_gravity_torque(p, t, jacobian(t)) : hand_gravity_torque(p, t);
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
  const Trig t(q);
  const Eigen::Matrix3d J = jacobian(t);
  const BodyInertia I(p);
  StateDynamics d;
  d.mass_matrix = I.congruence(J);
  d.mass_matrix(0, 0) += p.I_Ay;
  const Eigen::Vector3d w = J * qd;
  const Eigen::Vector3d body = I * (jacobian_dot(t, qd) * qd) + w.cross(I * w);
  TorqueComponents& f = d.torques;
  f.acceleration = d.mass_matrix * qdd;
  f.velocity_product = J.transpose() * body;
  f.damping = joint_damping(p) * qd;
  f.stiffness = joint_stiffness(p) * q;
  f.gravity = full_gravity_torque(p, t, J, I.tool());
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
  // Body-frame Newton-Euler: J^T (I_H (J qdd + Jdot qd) + w x I_H w) + I_Ay qdd_a + ...
  const Trig t(q);
  const Eigen::Matrix3d J = jacobian(t);
  const BodyInertia I(p);
  const Eigen::Vector3d w = J * qd;
  const Eigen::Vector3d wdot = J * qdd + jacobian_dot(t, qd) * qd;
  Eigen::Vector3d tau = J.transpose() * (I * wdot + w.cross(I * w));
  tau[0] += p.I_Ay * qdd[0];
  tau.noalias() += joint_damping(p) * qd + joint_stiffness(p) * q;
  return tau + full_gravity_torque(p, t, J, I.tool());
}

Eigen::Vector3d forward_acceleration(const Parameters& p, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& qd, const Eigen::Vector3d& tau) {
  const StateDynamics d = full_dynamics(p, q, qd, Eigen::Vector3d::Zero());
  return d.mass_matrix.llt().solve(tau - d.torques.total);
}

double kinetic_energy(const Parameters& p, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  const Eigen::Vector3d w = angular_velocity_jacobian(q) * qd;
  return 0.5 * (w.dot(BodyInertia(p) * w) + p.I_Ay * qd[0] * qd[0]);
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
