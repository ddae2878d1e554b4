#pragma once
/// \file model/movement_simulation.hpp
/// Whole movements simulated forward from rest (model/simulator.hpp): either the
/// inverse-dynamics torques of a planned minimum-jerk movement, or a sampled torque series,
/// each held for a settling time afterwards. The result is sampled with accelerations and
/// torques, so that it feeds inverse dynamics again. Used by `wristlab simulate` and the
/// Python package.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"

namespace wristlab {

/// A joint torque sampled in time: linear between samples, held before the first and after
/// the last.
struct TorqueSeries {
  std::vector<double> t;             ///< sample times, strictly increasing [s]
  std::vector<Eigen::Vector3d> tau;  ///< torques at those times [N m]
  /// The interpolated torque at `time` [N m].
  Eigen::Vector3d at(double time) const;
};
/// "" when valid, else what is wrong: at least two samples, as many torques as times, finite
/// values, times strictly increasing.
std::string validate(const TorqueSeries& s);

/// Options shared by both kinds of simulation (the simulate command's).
struct MovementSimulationOptions {
  double settle_s = 1.0;              ///< simulated time after the movement or series [s]; >= 0
  double output_dt = 1e-3;            ///< sample spacing [s]; > 0
  double relative_tolerance = 1e-8;   ///< CVODE rtol
  double absolute_tolerance = 1e-10;  ///< CVODE atol [rad, rad/s]
};

/// A simulated movement, sampled every output_dt.
struct SimulatedMovement {
  std::vector<double> t;              ///< [s]
  std::vector<Eigen::Vector3d> q;     ///< joint angles [rad]
  std::vector<Eigen::Vector3d> qd;    ///< [rad/s]
  std::vector<Eigen::Vector3d> qdd;   ///< forward_acceleration() under the applied torque [rad/s^2]
  std::vector<Eigen::Vector3d> tau;   ///< applied torque [N m]
  std::vector<Eigen::Vector3d> planned;  ///< the planned angles (planned movements only) [rad]
  long steps = 0;                     ///< internal integrator steps
  long rhs_evaluations = 0;           ///< right-hand-side evaluations
};

/// The inverse-dynamics torques of the minimum-jerk movement from q0 to q1 over `duration`
/// seconds (Section 3.2.2), applied from rest at q0 (held there by q0's static torque) until
/// settle_s after the movement; the movement's end is an integrator breakpoint. Throws
/// InputError for bad options, NumericalError when the integrator fails.
SimulatedMovement simulate_planned_movement(const Parameters& p, const Eigen::Vector3d& q0,
                                            const Eigen::Vector3d& q1, double duration,
                                            const MovementSimulationOptions& options);

/// `torques` applied from rest at q0, from its first time to settle_s after its last; every
/// sample time is an integrator breakpoint. Throws as simulate_planned_movement().
SimulatedMovement simulate_torque_series(const Parameters& p, const Eigen::Vector3d& q0,
                                         const TorqueSeries& torques,
                                         const MovementSimulationOptions& options);

}  // namespace wristlab
