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

#include <Eigen/Core>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/linearization.hpp"
#include "wristlab/variability/ucm.hpp"

namespace wristlab {

/// The discrete plant: x_{t+1} = A x_t + B u_t.
struct WristPlant {
  LinearizedModel linear;                      ///< the model at q0
  Eigen::Matrix<double, 9, 9> A;               ///< state transition over dt
  Eigen::Matrix<double, 9, 3> B;               ///< command input over dt (held command)
  double dt_s = 0.0;                           ///< step [s]
};

/// The plant linearised at q0, discretised with step dt_s [s], torque filter time constant
/// tau_muscle_s [s] (> 0).
WristPlant wrist_plant(const DynamicsModel& model, const Eigen::Vector3d& q0, double dt_s, double tau_muscle_s);

/// The state of the plant at rest at posture q (dq = q - q0, no velocity, the torque that holds
/// dq in the linear model, Kt dq): an equilibrium of the plant.
Eigen::Matrix<double, 9, 1> rest_state(const WristPlant& plant, const Eigen::Vector3d& q);

}  // namespace wristlab
