#pragma once
/// \file model/dynamics.hpp
/// The 3-DOF wrist and forearm equations of motion, Eq. 2-2 (= Eq. 2-49):
///
///     tau = M(q) qddot + c(q, qdot) + B qdot + tau_K(q) + g(q)
///
/// tau_K(q) = K q as in the thesis; with stiffness limits (Parameters::stiffness_limits,
/// model/stiffness_limits.hpp) the gradient of the elastic energy V_el, which adds a stiffness
/// toward the ranges of motion's ends (docs/model.md#large-angle-stiffness).
///
/// with the mass matrix M = [A B C; B D E; C E F] and the velocity-product vector
/// c = (G, H, I) of Table 2-1, computed in the compact form
///
///     M = J^T I_H J + I_Ay e1 e1^T,    c = J^T (I_H Jdot qdot + w x (I_H w)),   w = J qdot,
///
/// J the Eq. 2-29 Jacobian and I_H = diag(I_Hx, I_Hy, I_Hz). Torques are the active torques
/// about the joint axes [N m]; docs/model.md relates every term to the thesis.
///
/// One API: every function takes a DynamicsModel (model/dynamics_kernel.hpp), the parameter
/// set arranged once, and the approximation as an argument. Parameters are the input at the
/// edges only: build `DynamicsModel model(p)` once where they come in and pass the model. The
/// full model's equations are written once, in the kernel, for any scalar type; the functions
/// here are their double API with the approximations of Section 2.3.3.
///
/// A hand-held tool (Parameters::tool) makes I_H the full inertia tensor of hand plus tool
/// about the wrist centre and adds the tool's weight to g(q) (model/distal_body.hpp); an
/// orthosis adds its K_o and B_o to K and B. The approximations use lumped_hand().

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/parameters.hpp"

namespace wristlab {

/// The model and the simplifications of Section 2.3.3.
enum class Approximation {
  kFull,        ///< Eq. 2-2 as derived
  kNoVelocity,  ///< Approximation 1: G = H = I = 0
  kLinearized,  ///< Approximation 2, Eq. 2-6: also linearised about neutral
  kDecoupled,   ///< Approximation 3, Eq. 2-7: also decoupled (diagonal terms only)
};

/// "full", "no-velocity", "linearized", "decoupled".
std::string_view to_string(Approximation a);
/// Inverse of to_string(); throws InputError listing the valid names.
Approximation approximation_from_string(std::string_view name);
/// All four, in the order above.
std::vector<Approximation> all_approximations();

namespace dynamics_detail {
/// Eq. 2-6 or 2-7 (a = kLinearized or kDecoupled); mass_matrix() is the entry point.
Eigen::Matrix3d approximate_mass_matrix(const DynamicsModel& m, const Eigen::Vector3d& q, Approximation a);
}  // namespace dynamics_detail

// The functions that share a name with a kernel template are inline, so that the full model in
// a hot loop is the kernel inlined, as before.

/// Mass matrix [kg m^2] (Table 2-1: A..F, the kernel's mass_matrix(); Eq. 2-6 and 2-7 for the
/// approximations, on the lumped hand's inertias).
inline Eigen::Matrix3d mass_matrix(const DynamicsModel& m, const Eigen::Vector3d& q,
                                   Approximation a = Approximation::kFull) {
  if (a == Approximation::kFull || a == Approximation::kNoVelocity) return mass_matrix<double>(m, q);
  return dynamics_detail::approximate_mass_matrix(m, q, a);
}

/// Velocity-product (Coriolis and centripetal) torques (G, H, I) of Table 2-1 [N m].
/// Zero under every approximation.
Eigen::Vector3d velocity_product(const DynamicsModel& m, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, Approximation a = Approximation::kFull);

/// Damping torque B qdot [N m]; diagonal of B only when decoupled.
Eigen::Vector3d damping_torque(const DynamicsModel& m, const Eigen::Vector3d& qd,
                               Approximation a = Approximation::kFull);

/// Stiffness torque [N m]: tau_K(q) in the full model and Approximation 1 (K q without
/// stiffness limits); K q linearised about neutral (Approximation 2); diag(K) q decoupled.
Eigen::Vector3d stiffness_torque(const DynamicsModel& m, const Eigen::Vector3d& q,
                                 Approximation a = Approximation::kFull);

/// The posture-dependent stiffness K(q) = d tau_K / dq = K + K_o + diag(phi_j''(q_j))
/// [N m/rad] (K + K_o without stiffness limits): the elastic part of the stiffness felt at
/// rest at q.
Eigen::Matrix3d stiffness_matrix(const DynamicsModel& m, const Eigen::Vector3d& q);

/// Torque that holds the hand against gravity, Eq. 2-2's last term [N m]:
/// g l m (sin a sin g - cos a cos g sin b, -cos b cos g sin a, sin a sin b sin g - cos a cos g);
/// g l m (-b, -a, -1) linearised (Eq. 2-6) and (0, 0, -1) g l m decoupled (Eq. 2-7).
/// Equals the gradient of gravitational_potential().
Eigen::Vector3d gravity_torque(const DynamicsModel& m, const Eigen::Vector3d& q,
                               Approximation a = Approximation::kFull);

/// Jacobian of the full gravity torque, dg/dq = the Hessian of gravitational_potential()
/// [N m/rad]: the gravitational part of the stiffness felt at rest at q.
Eigen::Matrix3d gravity_stiffness(const DynamicsModel& m, const Eigen::Vector3d& q);

/// Static torque tau_K(q) + g(q) that holds posture q [N m] (Eq. 3-6, K q + g(q); the kernel's
/// static_torque() for the full model).
inline Eigen::Vector3d static_torque(const DynamicsModel& m, const Eigen::Vector3d& q,
                                     Approximation a = Approximation::kFull) {
  if (a == Approximation::kFull || a == Approximation::kNoVelocity) return static_torque<double>(m, q);
  return stiffness_torque(m, q, a) + gravity_torque(m, q, a);
}

/// The torque of inverse dynamics, split by the element that demands it [N m].
struct TorqueComponents {
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();      ///< M(q) qddot
  Eigen::Vector3d velocity_product = Eigen::Vector3d::Zero();  ///< (G, H, I)
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();           ///< B qdot
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();         ///< tau_K(q) (K q when linear)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();           ///< g(q)
  Eigen::Vector3d total = Eigen::Vector3d::Zero();             ///< sum of the above
};

/// Inverse dynamics, Eq. 2-2 (or an approximation): the active torque for (q, qdot, qddot).
TorqueComponents inverse_dynamics(const DynamicsModel& m, const Eigen::Vector3d& q,
                                  const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                  Approximation a = Approximation::kFull);

/// The full model at one state with its trigonometry computed once: the mass matrix and the
/// torque components (the kernel of inverse_dynamics() and of the torque analysis).
struct StateDynamics {
  Eigen::Matrix3d mass_matrix = Eigen::Matrix3d::Zero();  ///< M(q) [kg m^2]
  TorqueComponents torques;                               ///< Eq. 2-2 split by element [N m]
};
StateDynamics full_dynamics(const DynamicsModel& m, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd);

/// Total inverse-dynamics torque of the full model, without the split (the fast path): the
/// kernel's inverse_dynamics_total() for double.
inline Eigen::Vector3d inverse_dynamics_total(const DynamicsModel& m, const Eigen::Vector3d& q,
                                              const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd) {
  return inverse_dynamics_total<double>(m, q, qd, qdd);
}

/// Forward dynamics of the full model: qddot = M^-1 (tau - c - B qdot - K q - g) [rad/s^2].
Eigen::Vector3d forward_acceleration(const DynamicsModel& m, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& qd, const Eigen::Vector3d& tau);
/// Forward dynamics with its derivatives: qddot, d qddot / d(q, qdot) = -M^-1 d tau_ID / d(q, qdot)
/// with tau_ID the inverse dynamics at (q, qdot, qddot) (3 x 6; by dual numbers through the
/// kernel), and d qddot / d tau = M^-1.
struct ForwardAccelerationDerivatives {
  Eigen::Vector3d qdd;
  Eigen::Matrix<double, 3, 6> d_state;
  Eigen::Matrix3d d_torque;
};
ForwardAccelerationDerivatives forward_acceleration_derivatives(const DynamicsModel& m, const Eigen::Vector3d& q,
                                                                const Eigen::Vector3d& qd, const Eigen::Vector3d& tau);
/// Its Jacobian at fixed tau, d qddot / d(q, qdot) (forward_acceleration_derivatives().d_state).
Eigen::Matrix<double, 3, 6> forward_acceleration_jacobian(const DynamicsModel& m,
                                                          const Eigen::Vector3d& q,
                                                          const Eigen::Vector3d& qd,
                                                          const Eigen::Vector3d& tau);

/// Kinetic energy, Eq. 2-32 with its erratum fixed: 1/2 qdot^T M qdot [J].
double kinetic_energy(const DynamicsModel& m, const Eigen::Vector3d& q, const Eigen::Vector3d& qd);
/// Elastic energy V_el(q) [J]: 1/2 q^T K q (Eq. 2-33; Eq. 2-35 lacks the 1/2), plus
/// sum_j phi_j(q_j) with stiffness limits.
double elastic_potential(const DynamicsModel& m, const Eigen::Vector3d& q);
/// Gravitational energy -g m l (cos a sin g + sin a sin b cos g) [J], zero at neutral, plus a
/// tool's g m_t z(q) . c (dynamics_kernel::gravitational_potential() is the same energy of the
/// general body, to the last bit or two).
double gravitational_potential(const DynamicsModel& m, const Eigen::Vector3d& q);
/// elastic_potential + gravitational_potential [J].
double potential_energy(const DynamicsModel& m, const Eigen::Vector3d& q);

}  // namespace wristlab
