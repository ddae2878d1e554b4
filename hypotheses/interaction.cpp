/// \file interaction.cpp
/// Mechanical interaction (2-DOF planning), Section 3.2.2 and Figure 3-3: FE and RUD planned
/// and driven by a 2-DOF inverse dynamics with PS ignored; PS moves passively under the
/// interaction torques of the 3-DOF model. See study/interaction_plan.hpp for the definition.

#include <cmath>
#include <memory>

#include "wristlab/hypotheses/builtin.hpp"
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
  SettleOptions settle = default_settle();

  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", duration_s, Range{1e-3, 100.0}, "s", "movement duration T (Section 3.2.2: 0.5 s)");
    f("plan_model", plan_model, "which model the FE/RUD plan's torques come from");
    f("", settle, "");
  }

 private:
  // CVODE settings tuned by tests (Delta-PS within 1e-6 deg of tight tolerances). They need
  // only be tight enough for the movement: the settled angle is the held torques' equilibrium
  // plus a remainder of ~1e-6 deg, and the closed-form settling solves the one and follows the
  // other exactly, so the state at T needs a relative accuracy of ~1e-3 only (docs/hypotheses.md;
  // without the closed form, settle_linear_radius_deg = 0, use 1e-7 and 1e-9). Adams with the
  // model's exact Newton matrix: the movement is smooth and not stiff, and at 77 steps a target
  // rebuilding the matrix by finite differences is no longer negligible; 20 % less time than
  // BDF with finite differences, Delta-PS within 3e-7 deg of it and as close or closer to the
  // tight solution (docs/hypotheses.md). The plan's torques are a function of time alone, so
  // the model's Jacobian is exact.
  static SettleOptions default_settle() {
    SettleOptions s;
    s.linear_radius_deg = 1.0;
    s.simulator.relative_tolerance = 1e-5;
    s.simulator.absolute_tolerance = 1e-7;
    s.simulator.output_dt = 0.01;
    s.simulator.method = IntegrationMethod::kAdams;
    s.simulator.jacobian = NewtonMatrix::kExact;
    return s;
  }
};

class Interaction final : public Hypothesis {
 public:
  explicit Interaction(const InteractionOptions& o) : o_(o) {}

  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest& request) const override {
    Prediction pred;
    const InteractionPlan plan(p, target, o_.duration_s, o_.plan_model);
    // For trials ([trials]; study/trials.hpp): the plan itself, the 2-DOF minimum-jerk path to
    // the planned posture and the plan's torques (PS at its baseline), replayed open loop.
    if (request.trials) {
      PredictedMovement m = minimum_jerk_movement_to(p, plan.planned_posture(), o_.duration_s);
      for (std::size_t k = 0; k < m.t.size(); ++k) m.tau[k] = plan.torque(m.t[k]);
      pred.movement = std::make_shared<const PredictedMovement>(std::move(m));
    }
    const SimulatorOptions so = o_.settle.simulation(o_.duration_s, plan.final_torque());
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

}  // namespace

HypothesisInfo interaction_hypothesis() {
  return declared_hypothesis<InteractionOptions>(
    "interaction",
    "2-DOF plan in FE and RUD, PS torque at its baseline; Delta-PS is the settled PS angle",
    InteractionOptions{}, [](const InteractionOptions& o) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<Interaction>(o);
    });
}

}  // namespace wristlab
