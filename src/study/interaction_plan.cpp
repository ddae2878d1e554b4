#include "wristlab/study/interaction_plan.hpp"

#include "wristlab/common/units.hpp"

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {

double ps_baseline_torque(const DynamicsModel& m) {
  return static_torque(m, Eigen::Vector3d::Zero())[0];
}

SimulatorOptions SettleOptions::simulation(double duration_s, const Eigen::Vector3d& held) const {
  SimulatorOptions so = simulator;
  so.t_start = 0.0;
  so.t_end = duration_s + max_s;
  so.breakpoints = {duration_s};
  so.settling.enabled = true;
  so.settling.speed_threshold = speed_deg_s * kDeg;
  so.settling.hold_s = hold_s;
  so.settling.not_before_s = duration_s;
  so.settling.held_torque = held;
  so.settling.linear_radius = linear_radius_deg * kDeg;
  return so;
}

Prediction settled_prediction(const SimulationResult& r, const Target& target, Prediction pred) {
  if (!r.ok() || r.q.empty()) {
    pred.status = PredictionStatus::kFailed;
    pred.reason = "simulation: " + r.message;
    return pred;
  }
  pred.posture = r.q.back();
  pred.delta_ps = pred.posture[0];
  pred.pointing_error = angle_between(pointing_direction(pred.posture), target.direction);
  if (r.status != SimulationStatus::kSettled) {
    pred.status = PredictionStatus::kWarning;
    pred.reason = "not settled within settle_max_s after the movement";
  }
  return pred;
}

InteractionPlan::InteractionPlan(const Parameters& p, const Target& target, double duration_s,
                                 PlanModel model)
    : dynamics_(p), duration_(duration_s), baseline_(ps_baseline_torque(dynamics_)), model_(model) {
  if (!(duration_s > 0.0)) throw InputError("interaction plan: duration must be positive");
  const auto q = posture_for_screen_point(0.0, target.screen);
  if (!q) throw InputError("interaction plan: the target cannot be reached with PS at 0");
  q_plan_ = *q;
  final_torque_ = torque(duration_s);
}

Eigen::Vector3d InteractionPlan::torque(double t) const {
  const MinimumJerkProfile s = minimum_jerk_profile(std::min(t, duration_), duration_);
  const Eigen::Vector3d q = s.s * q_plan_, qd = s.sd * q_plan_, qdd = s.sdd * q_plan_;
  Eigen::Vector3d tau = inverse_dynamics_total(dynamics_, q, qd, qdd);
  if (model_ == PlanModel::kWithoutGravity) tau -= gravity_torque(dynamics_, q);
  tau[0] = baseline_;
  return tau;
}

}  // namespace wristlab
