#pragma once
/// \file study/stochastic_plant.hpp
/// The wrist as the discrete-time linear plant of the stochastic optimal control hypotheses
/// (minimum_variance, optimal_feedback; docs/hypotheses.md): the model linearised at the start
/// posture q0 (model/linearization.hpp: inertia, damping, stiffness and gravity, with tools and
/// orthoses), driven through a first-order torque filter by the command u,
///
///     M dq'' + B dq' + Kt dq = tau,    tau_muscle tau' = u - tau,
///
/// dq = q - q0 and tau the torque beyond the holding torque of q0, with the state
/// x = (dq, dq', tau) (9) discretised exactly for a command held over each step dt
/// (zero-order hold, by the matrix exponential). The task Jacobian is variability/ucm.hpp's
/// screen_jacobian().
///
/// The nonlinear plant of the same state (wrist_step()), for the re-linearisation along a nominal
/// movement (iterative LQG): the full model (model/dynamics_kernel.hpp: inertia, velocity
/// products, damping, stiffness, gravity, with tools and orthoses) at q = q0 + dq under the
/// torque holding_torque(q0) + tau, and the same torque filter,
///
///     M(q) q'' + c(q, q') + B q' + tau_K(q) + g(q) = holding_torque + tau,   tau_muscle tau' = u - tau,
///
/// integrated over dt by classical Runge-Kutta (RK4) in equal substeps of at most
/// kWristMaxSubstep_s, the command held; its Jacobians are those of the RK4 map itself (the
/// variational equations through the stages, with the model's exact derivatives by dual
/// numbers), so the linearisation is exact to rounding for the discrete nonlinear plant.

#include <Eigen/Core>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/linearization.hpp"
#include "wristlab/study/predicted_movement.hpp"
#include "wristlab/variability/ucm.hpp"

namespace wristlab {

/// The discrete plant: x_{t+1} = A x_t + B u_t.
struct WristPlant {
  LinearizedModel linear;                      ///< the model at q0
  Eigen::Matrix<double, 9, 9> A;               ///< state transition over dt
  Eigen::Matrix<double, 9, 3> B;               ///< command input over dt (held command)
  double dt_s = 0.0;                           ///< step [s]
  double tau_muscle_s = 0.0;                   ///< torque filter time constant [s]
};

/// The largest RK4 substep of wrist_step() [s]: one RK4 step's relative error on a mode lambda is
/// about (|lambda| h)^5 / 120, 3e-7 for the torque filter's 1/tau_muscle = 25 1/s of the default
/// 40 ms and still 2e-5 at |lambda| h = 0.3; a test finds the step at the start posture's rest
/// equal to the zero-order-hold plant of wrist_plant() to 1e-4 of its largest entry.
constexpr double kWristMaxSubstep_s = 0.005;

using WristState = Eigen::Matrix<double, 9, 1>;

/// One step of the nonlinear plant and its linearisation: next = F(x, u), A = dF/dx, B = dF/du.
struct WristStep {
  WristState next;
  Eigen::Matrix<double, 9, 9> A;
  Eigen::Matrix<double, 9, 3> B;
};

/// The nonlinear plant's state after one step dt from x under the command u held (file
/// comment); plant gives q0, the holding torque, dt and tau_muscle.
WristState wrist_step(const DynamicsModel& model, const WristPlant& plant, const WristState& x, const Eigen::Vector3d& u);

/// The same with its Jacobians.
WristStep wrist_step_linearized(const DynamicsModel& model, const WristPlant& plant, const WristState& x,
                                const Eigen::Vector3d& u);

/// The nonlinear plant's rest state at posture q: dq = q - q0, no velocity, tau = the torque
/// that holds q (static_torque(q)) beyond holding_torque(q0); with the command u = tau an
/// equilibrium of wrist_step().
WristState nonlinear_rest_state(const DynamicsModel& model, const WristPlant& plant, const Eigen::Vector3d& q);

/// The plant linearised at q0, discretised with step dt_s [s], torque filter time constant
/// tau_muscle_s [s] (> 0).
WristPlant wrist_plant(const DynamicsModel& model, const Eigen::Vector3d& q0, double dt_s, double tau_muscle_s);

/// The state of the plant at rest at posture q (dq = q - q0, no velocity, the torque that holds
/// dq in the linear model, Kt dq): an equilibrium of the plant.
Eigen::Matrix<double, 9, 1> rest_state(const WristPlant& plant, const Eigen::Vector3d& q);

/// A state trajectory of the plant as a movement (path free): column t of `states` (rows
/// (dq, dq', tau) first, any more ignored) at t dt_s, the posture q0 + dq and the torque
/// holding_torque(q0) + tau.
PredictedMovement plant_movement(const WristPlant& plant, const Eigen::MatrixXd& states);

}  // namespace wristlab
