#include "wristlab/model/movement_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {
namespace {

SimulatorOptions simulator_options(const MovementSimulationOptions& o) {
  if (!(o.settle_s >= 0.0)) throw InputError("settle must be >= 0 [s]");
  SimulatorOptions so;
  so.output_dt = o.output_dt;
  so.relative_tolerance = o.relative_tolerance;
  so.absolute_tolerance = o.absolute_tolerance;
  return so;
}

// Integrates from rest at q0 and samples accelerations and torques along the result.
SimulatedMovement run(const Parameters& p, const Eigen::Vector3d& q0, const TorqueLaw& law,
                      const SimulatorOptions& so) {
  const SimulationResult r = simulate(p, q0, Eigen::Vector3d::Zero(), law, so);
  if (!r.ok()) throw NumericalError(r.message);
  const DynamicsModel model(p);
  SimulatedMovement m;
  m.t = r.t;
  m.q = r.q;
  m.qd = r.qd;
  m.steps = r.steps;
  m.rhs_evaluations = r.rhs_evaluations;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    m.tau.push_back(law(r.t[k], r.q[k], r.qd[k]));
    m.qdd.push_back(forward_acceleration(model, r.q[k], r.qd[k], m.tau.back()));
  }
  return m;
}

}  // namespace

Eigen::Vector3d TorqueSeries::at(double time) const {
  if (time <= t.front()) return tau.front();
  if (time >= t.back()) return tau.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  const double w = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return (1.0 - w) * tau[k - 1] + w * tau[k];
}

std::string validate(const TorqueSeries& s) {
  if (s.t.size() != s.tau.size())
    return "a torque series needs as many torques (" + std::to_string(s.tau.size()) + ") as times (" +
           std::to_string(s.t.size()) + ")";
  if (s.t.size() < 2) return "a torque series needs at least two samples";
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    if (!std::isfinite(s.t[k]) || !s.tau[k].allFinite())
      return "torque series sample " + std::to_string(k) + " is not finite";
    if (k > 0 && !(s.t[k] > s.t[k - 1]))
      return "torque series sample " + std::to_string(k) + ": time must increase strictly";
  }
  return "";
}

SimulatedMovement simulate_planned_movement(const Parameters& p, const Eigen::Vector3d& q0,
                                            const Eigen::Vector3d& q1, double duration,
                                            const MovementSimulationOptions& options) {
  SimulatorOptions so = simulator_options(options);
  const MinimumJerkMovement plan(q0, q1, duration);
  const DynamicsModel model(p);
  const TorqueLaw law = [&model, &plan](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
    const JointSample s = plan.sample(t);
    return inverse_dynamics_total(model, s.q, s.qd, s.qdd);
  };
  so.t_end = duration + options.settle_s;
  so.breakpoints = {duration};
  SimulatedMovement m = run(p, q0, law, so);
  for (double t : m.t) m.planned.push_back(plan.sample(t).q);
  return m;
}

SimulatedMovement simulate_torque_series(const Parameters& p, const Eigen::Vector3d& q0,
                                         const TorqueSeries& torques,
                                         const MovementSimulationOptions& options) {
  if (const std::string e = validate(torques); !e.empty()) throw InputError(e);
  SimulatorOptions so = simulator_options(options);
  const TorqueLaw law = [&torques](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
    return torques.at(t);
  };
  so.t_start = torques.t.front();
  so.t_end = torques.t.back() + options.settle_s;
  so.breakpoints = torques.t;
  return run(p, q0, law, so);
}

}  // namespace wristlab
