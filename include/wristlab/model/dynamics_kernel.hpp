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
///     tau = J^T (I (J qdd + Jdot qd) + w x (I w)) + I_Ay qdd_a e1 + B qd + tau_K(q) + g(q),  w = J qd
///
/// tau_K(q) = K q, or with stiffness limits (model/stiffness_limits.hpp) the gradient of
/// V_el(q) = q^T K q / 2 + sum_j phi_j(q_j): K q + (phi_1'(alpha), phi_2'(beta), phi_3'(gamma)).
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

/// The large-angle stiffness of model/stiffness_limits.hpp in radians, with f_j(0), f_j'(0) and
/// f_j''(0) computed once; `active` false is the linear stiffness.
struct LimitStiffness {
  bool active = false;
  Eigen::Vector3d theta_minus = Eigen::Vector3d::Zero();  ///< theta_j^- [rad]
  Eigen::Vector3d theta_plus = Eigen::Vector3d::Zero();   ///< theta_j^+ [rad]
  Eigen::Vector3d k_minus = Eigen::Vector3d::Zero();      ///< k_j^- [N m/rad]
  Eigen::Vector3d k_plus = Eigen::Vector3d::Zero();       ///< k_j^+ [N m/rad]
  Eigen::Vector3d width = Eigen::Vector3d::Ones();        ///< s_j [rad]
  Eigen::Vector3d f0 = Eigen::Vector3d::Zero();  ///< f_j(0) [J]
  Eigen::Vector3d f1 = Eigen::Vector3d::Zero();  ///< f_j'(0) [N m]
  Eigen::Vector3d f2 = Eigen::Vector3d::Zero();  ///< f_j''(0) [N m/rad]
};

/// A parameter set arranged for evaluation: the model every dynamics function takes. Build it
/// once per Parameters and share it across states (it is immutable, so across threads too);
/// Parameters are the input at the edges (files, configs, Python, the command line).
struct DynamicsModel {
  /// Throws InputError for stiffness limits that StiffnessLimits::validate() refuses.
  explicit DynamicsModel(const Parameters& p);

  bool tool = false;               ///< a tool is held: the body is general, not Table 2-3's hand
  Eigen::Vector3d hand_inertia;    ///< (I_Hx, I_Hy, I_Hz) [kg m^2]
  Eigen::Matrix3d body_inertia;    ///< hand + tool about the wrist centre; set with a tool only [kg m^2]
  Eigen::Vector3d first_moment;    ///< hand + tool mass times centre of mass, hand axes [kg m]
  double forearm_inertia = 0.0;    ///< I_Ay [kg m^2]
  double gravity = 0.0;            ///< g [m/s^2]
  double hand_weight_moment = 0.0; ///< g l m [N m]
  Eigen::Matrix3d stiffness;       ///< K + K_o [N m/rad], the stiffness at neutral
  LimitStiffness limits;           ///< the large-angle terms phi_j (inactive: K q alone)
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

/// One joint's limit exponentials: k_j^+ exp((q - theta_j^+) / s_j) and
/// k_j^- exp(-(q - theta_j^-) / s_j), whose sum is f_j''(q).
template <class S>
struct LimitExponentials {
  S plus, minus;
  LimitExponentials(const LimitStiffness& l, int j, const S& q) {
    using std::exp;
    const S up = (q - l.theta_plus[j]) / l.width[j];
    const S down = -(q - l.theta_minus[j]) / l.width[j];
    plus = l.k_plus[j] * exp(up);
    minus = l.k_minus[j] * exp(down);
  }
};

/// phi_j'(q) = f_j'(q) - f_j'(0) - f_j''(0) q, the limit torque of joint j [N m].
template <class S>
S limit_torque(const LimitStiffness& l, int j, const S& q) {
  const LimitExponentials<S> e(l, j, q);
  return l.width[j] * (e.plus - e.minus) - l.f1[j] - l.f2[j] * q;
}

/// phi_j''(q) = f_j''(q) - f_j''(0), the stiffness joint j adds at q [N m/rad].
template <class S>
S limit_stiffness(const LimitStiffness& l, int j, const S& q) {
  const LimitExponentials<S> e(l, j, q);
  return (e.plus + e.minus) - l.f2[j];
}

/// phi_j(q) = f_j(q) - f_j(0) - f_j'(0) q - f_j''(0) q^2 / 2, the limit energy of joint j [J].
template <class S>
S limit_energy(const LimitStiffness& l, int j, const S& q) {
  const LimitExponentials<S> e(l, j, q);
  const double s = l.width[j];
  return s * s * (e.plus + e.minus) - l.f0[j] - l.f1[j] * q - 0.5 * l.f2[j] * (q * q);
}

/// Adds the limit torques phi_j'(q_j) to tau when the limits are active.
template <class S>
void add_limit_torques(const LimitStiffness& l, const Vector3<S>& q, Vector3<S>& tau) {
  if (l.active)
    for (int j = 0; j < 3; ++j) tau[j] += limit_torque(l, j, q[j]);
}

/// tau_K(q), the stiffness torque [N m]: K q, plus phi_j'(q_j) with stiffness limits.
template <class S>
Vector3<S> elastic_torque(const DynamicsModel& m, const Vector3<S>& q) {
  Vector3<S> tau = m.stiffness * q;
  add_limit_torques(m.limits, q, tau);
  return tau;
}

/// V_el(q), the elastic energy [J]: q^T K q / 2, plus sum_j phi_j(q_j) with stiffness limits.
template <class S>
S elastic_energy(const DynamicsModel& m, const Vector3<S>& q) {
  S v = S(0.5 * q.dot(m.stiffness * q));
  if (m.limits.active)
    for (int j = 0; j < 3; ++j) v += limit_energy(m.limits, j, q[j]);
  return v;
}

}  // namespace dynamics_kernel

/// Mass matrix of the full model at posture q, J^T I J + I_Ay e1 e1^T [kg m^2].
template <class S>
Eigen::Matrix<S, 3, 3> mass_matrix(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q) {
  return dynamics_kernel::mass_matrix(m, dynamics_kernel::jacobian(dynamics_kernel::Trig<S>(q)));
}

/// The torque that holds posture q at rest, tau_K(q) + g(q) [N m] (tau_K = (K + K_o) q without
/// stiffness limits).
template <class S>
Eigen::Matrix<S, 3, 1> static_torque(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q) {
  namespace k = dynamics_kernel;
  const k::Trig<S> t(q);
  const k::Vector3<S> gravity =
      m.tool ? k::body_gravity_torque(m, t) : k::hand_gravity_torque(m.hand_weight_moment, t);
  if (!m.limits.active) return m.stiffness * q + gravity;
  return k::elastic_torque(m, q) + gravity;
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

/// Potential energy V_el(q) + g z(q) . h [J] (V_el = 1/2 q^T (K + K_o) q without stiffness
/// limits), for the movement costs (on dual numbers too). model/dynamics.hpp's
/// potential_energy() is the same energy with Table 2-3's
/// hand written out, -g m l (cos a sin g + sin a sin b cos g), as the potential-energy
/// hypothesis has always evaluated it: the two differ in the last bit (1e-15 relative), which
/// that hypothesis's optimiser would carry to 1e-6 deg in Delta-PS.
template <class S>
S potential_energy(const DynamicsModel& m, const Vector3<S>& q) {
  // Qualified: argument-dependent lookup would find the double API's gravitational_potential().
  if (!m.limits.active) return S(0.5 * q.dot(m.stiffness * q)) + dynamics_kernel::gravitational_potential(m, q);
  return dynamics_kernel::elastic_energy(m, q) + dynamics_kernel::gravitational_potential(m, q);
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
  k::add_limit_torques(m.limits, q, tau);
  return tau + (m.tool ? k::body_gravity_torque(m, t) : k::hand_gravity_torque(m.hand_weight_moment, t));
}

}  // namespace wristlab
