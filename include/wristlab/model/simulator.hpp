#pragma once
/// \file model/simulator.hpp
/// Forward simulation of the 3-DOF model (Eq. 2-2) under a torque law, with SUNDIALS CVODE.
/// The state is (q, qdot); qddot comes from forward_acceleration().

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/model/parameters.hpp"

namespace wristlab {

/// Active joint torque as a function of time and state [N m].
using TorqueLaw =
    std::function<Eigen::Vector3d(double t, const Eigen::Vector3d& q, const Eigen::Vector3d& qd)>;

/// Integration method of CVODE.
enum class IntegrationMethod {
  kBdf,    ///< BDF with a dense Newton solver (stiff-safe; the default)
  kAdams,  ///< Adams-Moulton with a dense Newton solver
};
constexpr std::array<Spelling<IntegrationMethod>, 2> option_spellings(IntegrationMethod) {
  return {{{IntegrationMethod::kBdf, "bdf", "BDF (stiff-safe)"}, {IntegrationMethod::kAdams, "adams", "Adams-Moulton"}}};
}

/// Where CVODE's Newton matrix comes from.
enum class NewtonMatrix {
  kFiniteDifferences,  ///< CVODE's difference quotients
  /// The model's exact Jacobian (forward_acceleration_jacobian()). Only for torque laws of time
  /// alone: the law's own dependence on the state is not in it.
  kExact,
};
constexpr std::array<Spelling<NewtonMatrix>, 2> option_spellings(NewtonMatrix) {
  return {{{NewtonMatrix::kFiniteDifferences, "finite_differences", "CVODE's difference quotients"},
           {NewtonMatrix::kExact, "exact", "the model's exact Jacobian (torque laws of time alone)"}}};
}

/// Stop once the movement has come to rest.
struct SettlingOptions {
  bool enabled = false;          ///< stop at rest instead of at t_end
  double speed_threshold = 1e-4; ///< Eq. 2-1 speed below which the hand is at rest [rad/s]
  double hold_s = 0.05;          ///< the speed must stay below the threshold this long [s]
  double not_before_s = 0.0;     ///< rest is not checked before this time (e.g. movement end) [s]
  /// The torque the law holds from not_before_s on, when it is constant there. Then, once the
  /// linear motion about the static equilibrium of that torque can no longer leave
  /// linear_radius of it (LinearSettling::reach()), the samples are that motion's, in closed
  /// form (model/linear_settling.hpp), instead of the integrator's.
  std::optional<Eigen::Vector3d> held_torque;
  double linear_radius = 0.0;    ///< [rad]; 0: integrate to the end
};

/// Options of simulate(). IsValid-style checking by validate().
struct SimulatorOptions {
  double t_start = 0.0;         ///< [s]
  double t_end = 1.0;           ///< last time integrated to, unless settled earlier [s]
  double output_dt = 1e-3;      ///< spacing of the recorded samples [s]; > 0
  double relative_tolerance = 1e-8;   ///< CVODE rtol
  double absolute_tolerance = 1e-10;  ///< CVODE atol on angles [rad] and speeds [rad/s]
  double max_step = 0.0;        ///< largest internal step [s]; 0: no limit
  long max_steps = 100000;      ///< internal steps allowed between two samples
  IntegrationMethod method = IntegrationMethod::kBdf;
  NewtonMatrix jacobian = NewtonMatrix::kFiniteDifferences;  ///< CVODE's Newton matrix
  /// Times where the torque law changes its form (e.g. the end of a planned movement): the
  /// integrator stops there and restarts, instead of stepping over a kink.
  std::vector<double> breakpoints;
  SettlingOptions settling;

  /// The keys a config sets (in the table of the hypothesis that simulates); the rest is set by
  /// the algorithm that runs the simulation.
  template <class Fields>
  void fields(Fields& f) {
    f("relative_tolerance", relative_tolerance, Range{1e-14, 1e-2}, "", "CVODE's relative tolerance");
    f("absolute_tolerance", absolute_tolerance, Range{1e-16, 1e-2}, "rad, rad/s", "CVODE's absolute tolerance");
    f("output_dt_s", output_dt, Range{1e-5, 1.0}, "s", "spacing of the recorded samples");
    f("method", method, "CVODE's integration method");
    f("jacobian", jacobian, "CVODE's Newton matrix");
  }
};

/// "" when valid, else what is wrong (option name, value, rule).
std::string validate(const SimulatorOptions& o);

/// How a simulation ended.
enum class SimulationStatus {
  kReachedEnd,  ///< integrated to t_end
  kSettled,     ///< stopped at rest (SettlingOptions)
  kFailed,      ///< the integrator failed; message says what and when
};

/// The recorded time series and a summary of the integration.
struct SimulationResult {
  std::vector<double> t;             ///< sample times [s]
  std::vector<Eigen::Vector3d> q;    ///< joint angles [rad]
  std::vector<Eigen::Vector3d> qd;   ///< joint velocities [rad/s]
  SimulationStatus status = SimulationStatus::kFailed;
  std::string message;               ///< failure: the CVODE call, its flag and the time
  long steps = 0;                    ///< internal integrator steps
  long rhs_evaluations = 0;          ///< right-hand-side evaluations
  /// The first sample after which the samples are the linear settling's [s]; NaN: none are.
  double linear_from = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status != SimulationStatus::kFailed; }
};

/// Reusable CVODE workspace (context, vectors, dense solver) for many simulations of the same
/// size; not thread-safe, use one per thread.
class Simulator {
 public:
  Simulator();
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Integrates from (q0, qd0) at options.t_start. Throws InputError on invalid options;
  /// integrator failures are reported in the result (status kFailed), not thrown.
  SimulationResult run(const Parameters& p, const Eigen::Vector3d& q0, const Eigen::Vector3d& qd0,
                       const TorqueLaw& torque, const SimulatorOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-off simulation with a fresh Simulator.
SimulationResult simulate(const Parameters& p, const Eigen::Vector3d& q0,
                          const Eigen::Vector3d& qd0, const TorqueLaw& torque,
                          const SimulatorOptions& options);

}  // namespace wristlab
