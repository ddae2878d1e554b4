/// \file effort.cpp
/// Movement effort, Eq. 3-4: the time integral of the joint-torque magnitude (with the sin(beta)
/// cross term; full inverse dynamics) along a minimum-jerk movement from neutral to the final
/// posture, minimised subject to pointing within 0.057 deg of the target and the joint bounds.

#include <memory>

#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/study/final_posture_search.hpp"
#include "wristlab/study/movement_cost.hpp"

namespace wristlab {
namespace {

class Effort final : public MinimumJerkPathHypothesis {
 public:
  explicit Effort(const MovementSolveOptions& o)
      : MinimumJerkPathHypothesis(o.cost.duration_s), options_(o), rule_(o.cost) {}
  Prediction predict_posture(const Parameters& p, const Target& target) const override {
    const DynamicsModel model(p);
    FinalPostureCost cost;
    cost.value = [&](const Eigen::Vector3d& q) { return movement_effort(model, q, rule_); };
    if (options_.gradient == CostGradient::kExact)
      cost.value_and_gradient = [&](const Eigen::Vector3d& q) {
        return movement_effort_and_gradient(model, q, rule_);
      };
    return minimize_movement_cost(cost, target, options_);
  }

 private:
  MovementSolveOptions options_;
  MovementQuadratureRule rule_;
};

}  // namespace

HypothesisInfo effort_hypothesis() {
  return declared_hypothesis<MovementSolveOptions>(
    "effort",
    "minimum integral of the torque magnitude over a 0.5 s minimum-jerk movement (Eq. 3-4)",
    MovementSolveOptions{}, [](const MovementSolveOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<Effort>(o); },
    [](const MovementSolveOptions&) { return MinimumJerkPathHypothesis::traits(); });
}

}  // namespace wristlab
