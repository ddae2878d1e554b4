/// \file interaction.cpp
/// Mechanical interaction (2-DOF planning), Section 3.2.2 and Figure 3-3: FE and RUD planned
/// and driven by a 2-DOF inverse dynamics with PS ignored; PS moves passively under the
/// interaction torques of the 3-DOF model. See study/interaction_plan.hpp for the definition.

#include <cmath>
#include <memory>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/interaction_plan.hpp"

namespace wristlab {
namespace {

struct InteractionOptions {
  double duration_s = 0.5;          ///< movement duration [s]; Section 3.2.2
  PlanModel plan_model = PlanModel::kWithGravity;
  double settle_speed_deg_s = 1e-5; ///< Eq. 2-1 speed below which the hand is at rest [deg/s]
  double settle_hold_s = 0.02;      ///< the speed must stay below it this long [s]
  double settle_max_s = 10.0;       ///< longest simulated time after the movement [s]
  /// Once the linear motion about the equilibrium of the held torques stays within this of it,
  /// the settling is that motion's in closed form (model/linear_settling.hpp) [deg]; 0: CVODE
  /// to the end.
  double settle_linear_radius_deg = 1.0;
  SimulatorOptions simulator;       ///< tolerances, method, output spacing (see below)
};

class Interaction final : public Hypothesis {
 public:
  explicit Interaction(const InteractionOptions& o) : o_(o) {}

  Prediction predict(const Parameters& p, const Target& target) const override {
    Prediction pred;
    const InteractionPlan plan(p, target, o_.duration_s, o_.plan_model);
    SimulatorOptions so = o_.simulator;
    so.t_start = 0.0;
    so.t_end = o_.duration_s + o_.settle_max_s;
    so.breakpoints = {o_.duration_s};
    so.settling.enabled = true;
    so.settling.speed_threshold = o_.settle_speed_deg_s * kDeg;
    so.settling.hold_s = o_.settle_hold_s;
    so.settling.not_before_s = o_.duration_s;
    so.settling.held_torque = plan.final_torque();
    so.settling.linear_radius = o_.settle_linear_radius_deg * kDeg;
    const TorqueLaw law = [&plan](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
      return plan.torque(t);
    };
    thread_local Simulator simulator;  // one CVODE workspace per thread, reused across targets
    const SimulationResult r =
        simulator.run(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), law, so);
    pred.diagnostics["simulation_steps"] = static_cast<double>(r.steps);
    pred.diagnostics["rhs_evaluations"] = static_cast<double>(r.rhs_evaluations);
    pred.diagnostics["settle_time_s"] = r.t.empty() ? 0.0 : r.t.back();
    if (std::isfinite(r.linear_from)) pred.diagnostics["linear_settling_from_s"] = r.linear_from;
    pred.diagnostics["planned_beta_deg"] = plan.planned_posture()[1] / kDeg;
    pred.diagnostics["planned_gamma_deg"] = plan.planned_posture()[2] / kDeg;
    pred.diagnostics["fe_torque_nm"] = plan.final_torque()[1];
    pred.diagnostics["rud_torque_nm"] = plan.final_torque()[2];
    return settled_prediction(r, target, std::move(pred));
  }

 private:
  InteractionOptions o_;
};

InteractionOptions read_options(TomlOptions& t) {
  InteractionOptions o;
  o.duration_s = t.number("duration_s", o.duration_s, 1e-3, 100.0);
  o.plan_model = t.string("plan_model", "with-gravity", {"with-gravity", "without-gravity"}) ==
                         "without-gravity"
                     ? PlanModel::kWithoutGravity
                     : PlanModel::kWithGravity;
  o.settle_speed_deg_s = t.number("settle_speed_deg_s", o.settle_speed_deg_s, 1e-12, 10.0);
  o.settle_hold_s = t.number("settle_hold_s", o.settle_hold_s, 0.0, 10.0);
  o.settle_max_s = t.number("settle_max_s", o.settle_max_s, 0.01, 1000.0);
  o.settle_linear_radius_deg =
      t.number("settle_linear_radius_deg", o.settle_linear_radius_deg, 0.0, 10.0);
  // CVODE settings tuned by tests (Delta-PS within 1e-6 deg of tight tolerances). They need
  // only be tight enough for the movement: the settled angle is the held torques' equilibrium
  // plus a remainder of ~1e-6 deg, and the closed-form settling solves the one and follows the
  // other exactly, so the state at T needs a relative accuracy of ~1e-3 only (docs/hypotheses.md;
  // without the closed form, settle_linear_radius_deg = 0, use 1e-7 and 1e-9).
  o.simulator.relative_tolerance = t.number("relative_tolerance", 1e-5, 1e-14, 1e-2);
  o.simulator.absolute_tolerance = t.number("absolute_tolerance", 1e-7, 1e-16, 1e-2);
  o.simulator.output_dt = t.number("output_dt_s", 0.01, 1e-5, 1.0);
  // Adams with the model's exact Newton matrix: the movement is smooth and not stiff, and at
  // 77 steps a target rebuilding the matrix by finite differences is no longer negligible; 20 %
  // less time than BDF with finite differences, Delta-PS within 3e-7 deg of it and as close or
  // closer to the tight solution (docs/hypotheses.md).
  o.simulator.method =
      t.string("method", "adams", {"bdf", "adams"}) == "adams" ? IntegrationMethod::kAdams
                                                               : IntegrationMethod::kBdf;
  // The plan's torques are a function of time alone, so the model's Jacobian is exact.
  o.simulator.exact_jacobian =
      t.string("jacobian", "exact", {"finite-differences", "exact"}) == "exact";
  return o;
}

const RegisterHypothesis kRegistered(
    "interaction",
    "2-DOF plan in FE and RUD, PS torque at its baseline; Delta-PS is the settled PS angle",
    [](TomlOptions& t) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<Interaction>(read_options(t));
    });

}  // namespace
}  // namespace wristlab
