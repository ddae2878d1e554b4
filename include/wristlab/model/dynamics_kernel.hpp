#pragma once
/// \file model/dynamics_kernel.hpp
/// The full model's inverse dynamics, Eq. 2-2, written once for any scalar type: double in the
/// hot loops, dual numbers for exact derivatives (numerics/dual.hpp for the gradients of the
/// movement costs, Eigen's AutoDiffScalar for the Jacobians and Hessians of a transcription).
/// It evaluates on a DynamicsModel, the parameter set arranged once (the hand, or hand plus
/// tool, about the wrist centre; K + K_o; B + B_o), so that nothing that depends on the
/// parameters alone is recomputed per state; its constant matrices multiply the scalar type as
/// doubles (a dual number would multiply their zero derivatives too).
///
///     tau = J^T (I (J qdd + Jdot qd) + w x (I w)) + I_Ay qdd_a e1 + B qd + K q + g(q),  w = J qd
///
/// This header is where the model's equations are written: Eq. 2-29's J and Jdot (which
/// model/kinematics.hpp's angular_velocity_jacobian() and angular_velocity_jacobian_dot()
/// evaluate), the mass matrix, the velocity products, the gravity torque and potential.
/// model/dynamics.hpp is the double API on the same DynamicsModel, with the approximations of
/// Section 2.3.3; its full model calls these functions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "wristlab/model/parameters.hpp"

namespace wristlab {

/// A parameter set arranged for evaluation: the model every dynamics function takes. Build it
/// once per Parameters and share it across states (it is immutable, so across threads too);
/// Parameters are the input at the edges (files, configs, Python, the command line).
struct DynamicsModel {
  explicit DynamicsModel(const Parameters& p);

  bool tool = false;               ///< a tool is held: the body is general, not Table 2-3's hand
  Eigen::Vector3d hand_inertia;    ///< (I_Hx, I_Hy, I_Hz) [kg m^2]
  Eigen::Matrix3d body_inertia;    ///< hand + tool about the wrist centre; set with a tool only [kg m^2]
  Eigen::Vector3d first_moment;    ///< hand + tool mass times centre of mass, hand axes [kg m]
  double forearm_inertia = 0.0;    ///< I_Ay [kg m^2]
  double gravity = 0.0;            ///< g [m/s^2]
  double hand_weight_moment = 0.0; ///< g l m [N m]
  Eigen::Matrix3d stiffness;       ///< K + K_o [N m/rad]
  Eigen::Matrix3d damping;         ///< B + B_o [N m s/rad]
  /// lumped_hand()'s (I_Hx, I_Hy, I_Hz), which the approximations of Section 2.3.3 use: the
  /// hand's own without a tool, the diagonal of the body inertia with one [kg m^2].
  Eigen::Vector3d lumped_inertia;
  double lumped_weight_moment = 0.0;  ///< lumped_hand()'s g l m [N m]
  /// For gravitational_potential() of model/dynamics.hpp: -g m l of Table 2-3's hand [N m],
  /// and the tool's weight g m_t [N] and centre of mass [m] (hand axes).
  double hand_potential_moment = 0.0;
  double tool_weight = 0.0;
  Eigen::Vector3d tool_com = Eigen::Vector3d::Zero();
};

namespace dynamics_kernel {

template <class S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Matrix3 = Eigen::Matrix<S, 3, 3>;

/// The sines and cosines of a posture, computed once per state.
template <class S>
struct Trig {
  S sa, ca, sb, cb, sg, cg;
  explicit Trig(const Vector3<S>& q) {
    using std::cos;
    using std::sin;
    sa = sin(q[0]), ca = cos(q[0]), sb = sin(q[1]), cb = cos(q[1]), sg = sin(q[2]), cg = cos(q[2]);
  }
};

/// Eq. 2-29, the angular velocity Jacobian: w = J qdot in hand axes.
template <class S>
Matrix3<S> jacobian(const Trig<S>& t) {
  Matrix3<S> J;
  J << t.sb, S(0), S(1),  //
      t.cb * t.cg, t.sg, S(0),  //
      -t.cb * t.sg, t.cg, S(0);
  return J;
}

/// Its time derivative along qdot.
template <class S>
Matrix3<S> jacobian_dot(const Trig<S>& t, const Vector3<S>& qd) {
  Matrix3<S> Jd;
  Jd << t.cb * qd[1], S(0), S(0),  //
      -t.sb * t.cg * qd[1] - t.cb * t.sg * qd[2], t.cg * qd[2], S(0),  //
      t.sb * t.sg * qd[1] - t.cb * t.cg * qd[2], -t.sg * qd[2], S(0);
  return Jd;
}

/// J v with J's zeros and ones written out: every row has at most two products, so the sum has
/// one order and equals Eigen's product of the full matrix (the dual numbers skip the products
/// by constants).
template <class S>
Vector3<S> jacobian_times(const Matrix3<S>& J, const Vector3<S>& v) {
  return Vector3<S>(J(0, 0) * v[0] + v[2], J(1, 0) * v[0] + J(1, 1) * v[1], J(2, 0) * v[0] + J(2, 1) * v[1]);
}

/// Jdot(qd) qd from the entries of jacobian_dot, its zeros written out as in jacobian_times.
template <class S>
Vector3<S> jacobian_dot_times_velocity(const Trig<S>& t, const Vector3<S>& qd) {
  const Matrix3<S> Jd = jacobian_dot(t, qd);
  return Vector3<S>(Jd(0, 0) * qd[0], Jd(1, 0) * qd[0] + Jd(1, 1) * qd[1], Jd(2, 0) * qd[0] + Jd(2, 1) * qd[1]);
}

/// Table 2-3's hand: centre of mass at (0, -l, 0), Eq. 2-2's gravity torque.
template <class S>
Vector3<S> hand_gravity_torque(double glm, const Trig<S>& t) {
  return glm * Vector3<S>(t.sa * t.sg - t.ca * t.cg * t.sb, -t.cb * t.cg * t.sa,
                          t.sa * t.sb * t.sg - t.ca * t.cg);
}

/// The world's vertical in hand axes: the third row of hand_orientation() (Eq. 3-11).
template <class S>
Vector3<S> world_vertical(const Trig<S>& t) {
  return Vector3<S>(-t.cb * t.sa, t.sb * t.sa * t.cg + t.sg * t.ca, t.cg * t.ca - t.sb * t.sg * t.sa);
}

/// A general body of first moment h: the gradient of V = g z . h, z the world's vertical in
/// hand axes (world_vertical()). z changes as -w x z, so dV/dt = g (h x z) . w and
/// dV/dq = g J^T (h x z); J's zeros are written out.
template <class S>
Vector3<S> body_gravity_torque(const DynamicsModel& m, const Trig<S>& t) {
  const Eigen::Vector3d& h = m.first_moment;
  const Vector3<S> z = world_vertical(t);
  const S &z0 = z[0], &z1 = z[1], &z2 = z[2];
  const S v0 = h[1] * z2 - h[2] * z1, v1 = h[2] * z0 - h[0] * z2, v2 = h[0] * z1 - h[1] * z0;
  return m.gravity * Vector3<S>(t.sb * v0 + t.cb * (t.cg * v1 - t.sg * v2), t.sg * v1 + t.cg * v2, v0);
}

/// The symmetric body inertia times a body-frame vector.
template <class S>
Vector3<S> body_inertia_times(const Eigen::Matrix3d& I, const Vector3<S>& v) {
  return Vector3<S>(I(0, 0) * v[0] + I(0, 1) * v[1] + I(0, 2) * v[2],
                    I(0, 1) * v[0] + I(1, 1) * v[1] + I(1, 2) * v[2],
                    I(0, 2) * v[0] + I(1, 2) * v[1] + I(2, 2) * v[2]);
}

/// J^T I J + I_Ay e1 e1^T from the Jacobian, exactly symmetric (the product can differ in the
/// last bit across the diagonal).
template <class S>
Matrix3<S> mass_matrix(const DynamicsModel& m, const Matrix3<S>& J) {
  Matrix3<S> M;
  if (m.tool) M.noalias() = J.transpose() * m.body_inertia * J;
  else M.noalias() = J.transpose() * m.hand_inertia.asDiagonal() * J;
  M(1, 0) = M(0, 1);
  M(2, 0) = M(0, 2);
  M(2, 1) = M(1, 2);
  M(0, 0) += m.forearm_inertia;
  return M;
}

}  // namespace dynamics_kernel

/// Mass matrix of the full model at posture q, J^T I J + I_Ay e1 e1^T [kg m^2].
template <class S>
Eigen::Matrix<S, 3, 3> mass_matrix(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q) {
  return dynamics_kernel::mass_matrix(m, dynamics_kernel::jacobian(dynamics_kernel::Trig<S>(q)));
}

/// The torque that holds posture q at rest, (K + K_o) q + g(q) [N m].
template <class S>
Eigen::Matrix<S, 3, 1> static_torque(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q) {
  namespace k = dynamics_kernel;
  const k::Trig<S> t(q);
  const k::Vector3<S> gravity =
      m.tool ? k::body_gravity_torque(m, t) : k::hand_gravity_torque(m.hand_weight_moment, t);
  return m.stiffness * q + gravity;
}

namespace dynamics_kernel {

/// Gravitational energy g z(q) . h [J] of the general body, z the world's vertical in hand axes
/// and h the first moment (zero at neutral for Table 2-3's hand).
template <class S>
S gravitational_potential(const DynamicsModel& m, const Vector3<S>& q) {
  const Eigen::Vector3d& h = m.first_moment;
  const Vector3<S> z = world_vertical(Trig<S>(q));
  return m.gravity * (h[0] * z[0] + h[1] * z[1] + h[2] * z[2]);
}

/// Potential energy 1/2 q^T (K + K_o) q + g z(q) . h [J], for the movement costs (on dual
/// numbers too). model/dynamics.hpp's potential_energy() is the same energy with Table 2-3's
/// hand written out, -g m l (cos a sin g + sin a sin b cos g), as the potential-energy
/// hypothesis has always evaluated it: the two differ in the last bit (1e-15 relative), which
/// that hypothesis's optimiser would carry to 1e-6 deg in Delta-PS.
template <class S>
S potential_energy(const DynamicsModel& m, const Vector3<S>& q) {
  // Qualified: argument-dependent lookup would find the double API's gravitational_potential().
  return S(0.5 * q.dot(m.stiffness * q)) + dynamics_kernel::gravitational_potential(m, q);
}

}  // namespace dynamics_kernel

/// Total inverse-dynamics torque of the full model at (q, qdot, qddot) [N m].
template <class S>
Eigen::Matrix<S, 3, 1> inverse_dynamics_total(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q,
                                              const Eigen::Matrix<S, 3, 1>& qd,
                                              const Eigen::Matrix<S, 3, 1>& qdd) {
  namespace k = dynamics_kernel;
  const k::Trig<S> t(q);
  const k::Matrix3<S> J = k::jacobian(t);
  const k::Vector3<S> w = k::jacobian_times(J, qd);
  const k::Vector3<S> wdot = k::jacobian_times(J, qdd) + k::jacobian_dot_times_velocity(t, qd);
  k::Vector3<S> tau;
  if (m.tool) {
    tau = J.transpose() * (k::body_inertia_times(m.body_inertia, wdot) +
                           w.cross(k::body_inertia_times(m.body_inertia, w)));
  } else {
    const k::Vector3<S> Iw = w.cwiseProduct(m.hand_inertia);
    tau = J.transpose() * (wdot.cwiseProduct(m.hand_inertia) + w.cross(Iw));
  }
  tau[0] += m.forearm_inertia * qdd[0];
  tau.noalias() += m.damping * qd + m.stiffness * q;
  return tau + (m.tool ? k::body_gravity_torque(m, t) : k::hand_gravity_torque(m.hand_weight_moment, t));
}

}  // namespace wristlab
