#pragma once
/// \file study/interaction_plan.hpp
/// The two-DOF (mechanical interaction) hypotheses of Section 3.2.2.
///
/// Baseline of the PS torque: the PS row of the static torque at neutral,
/// tau_PS0 = (K 0 + g(0))_alpha = 0, since gravity at neutral asks for -g l m in RUD only.
/// "Zero input torque in PS" in the thesis means PS held at this baseline.
///
/// interaction: a minimum-jerk plan in FE and RUD only (PS held at 0) to the posture
/// posture_for_screen_point(0, target.screen); FE and RUD torques from rows 2-3 of the 3-DOF
/// inverse dynamics with alpha = alpha_dot = alpha_ddot = 0 (with or without the gravity term,
/// PlanModel); the full 3-DOF model simulated forward with those torques and the PS torque at
/// its baseline, the final torques held after the movement until the hand settles.
/// Delta-PS is the settled alpha.

#include <Eigen/Core>
#include <string>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {

/// The PS torque that "zero torque in PS" refers to: (K q + g(q))_alpha at q = 0 [N m] (= 0).
double ps_baseline_torque(const DynamicsModel& m);

/// `pred` completed from a movement simulated until the hand settled: Delta-PS is the settled
/// alpha; a failed simulation is a failed prediction, one that did not settle a warning.
Prediction settled_prediction(const SimulationResult& r, const Target& target, Prediction pred);

/// Which model the 2-DOF plan uses for its FE and RUD torques.
enum class PlanModel {
  kWithGravity,     ///< rows 2-3 of Eq. 2-2, gravity included (default)
  kWithoutGravity,  ///< the same without g(q); the hand sags under gravity
};
constexpr std::array<Spelling<PlanModel>, 2> option_spellings(PlanModel) {
  return {{{PlanModel::kWithGravity, "with_gravity", "rows 2-3 of Eq. 2-2, gravity included"},
           {PlanModel::kWithoutGravity, "without_gravity", "the same without g(q)"}}};
}

/// The settling of a planned movement under held torques, simulated until the hand is at rest:
/// the interaction hypothesis's, and that of the two_dof free trajectories.
struct SettleOptions {
  double speed_deg_s = 1e-5;     ///< Eq. 2-1 speed below which the hand is at rest [deg/s]
  double hold_s = 0.02;          ///< the speed must stay below it this long [s]
  double max_s = 10.0;           ///< longest simulated time after the movement [s]
  /// Once the linear motion about the equilibrium of the held torques stays within this of it,
  /// the settling is that motion's in closed form (model/linear_settling.hpp) [deg]; 0: CVODE
  /// to the end.
  double linear_radius_deg = 0.0;
  SimulatorOptions simulator;    ///< tolerances, method, Newton matrix, output spacing

  template <class Fields>
  void fields(Fields& f) {
    f("settle_speed_deg_s", speed_deg_s, Range{1e-12, 10.0}, "deg/s", "Eq. 2-1 speed below which the hand is at rest");
    f("settle_hold_s", hold_s, Range{0.0, 10.0}, "s", "the speed must stay below it this long");
    f("settle_max_s", max_s, Range{0.01, 1000.0}, "s", "longest simulated time after the movement");
    f("settle_linear_radius_deg", linear_radius_deg, Range{0.0, 10.0}, "deg",
      "closed-form linear settling once within this of the held torques' equilibrium (0: CVODE to the end)");
    f("", simulator, "");
  }

  /// The simulator's options for a movement of `duration_s` followed by this settling under
  /// the constant torques `held`.
  SimulatorOptions simulation(double duration_s, const Eigen::Vector3d& held) const;
};

/// The planned movement and its torques.
class InteractionPlan {
 public:
  /// duration_s > 0. The planned final posture is (0, beta, gamma) of Eq. 3-7/3-8 at alpha = 0.
  InteractionPlan(const Parameters& p, const Target& target, double duration_s, PlanModel model);
  /// Applied torque at time t [N m]: (tau_PS0, planned FE, planned RUD); after the movement the
  /// final torques are held.
  Eigen::Vector3d torque(double t) const;
  /// The torques held after the movement [N m].
  const Eigen::Vector3d& final_torque() const { return final_torque_; }
  const Eigen::Vector3d& planned_posture() const { return q_plan_; }
  double duration() const { return duration_; }

 private:
  DynamicsModel dynamics_;  // of the parameters, built once
  Eigen::Vector3d q_plan_, final_torque_;
  double duration_, baseline_;
  PlanModel model_;
};

}  // namespace wristlab
