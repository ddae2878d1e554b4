/// \file work.cpp
/// Mechanical work, Eq. 3-3: the signed work of the joint torques (full inverse dynamics) along
/// a minimum-jerk movement in each joint from neutral to the final posture, minimised over the
/// final posture subject to pointing within 0.057 deg of the target and the joint bounds.

#include <memory>

#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/study/final_posture_search.hpp"
#include "wristlab/study/movement_cost.hpp"

namespace wristlab {
namespace {

class Work final : public MinimumJerkPathHypothesis {
 public:
  explicit Work(const MovementSolveOptions& o)
      : MinimumJerkPathHypothesis(o.cost.duration_s), options_(o), rule_(o.cost) {}
  Prediction predict_posture(const Parameters& p, const Target& target) const override {
    const DynamicsModel model(p);
    FinalPostureCost cost;
    cost.value = [&](const Eigen::Vector3d& q) { return movement_work(model, q, rule_); };
    if (options_.gradient == CostGradient::kExact)
      cost.value_and_gradient = [&](const Eigen::Vector3d& q) {
        return movement_work_and_gradient(model, q, rule_);
      };
    return minimize_movement_cost(cost, target, options_);
  }

 private:
  MovementSolveOptions options_;
  MovementQuadratureRule rule_;
};

}  // namespace

HypothesisInfo work_hypothesis() {
  return declared_hypothesis<MovementSolveOptions>(
    "work",
    "minimum mechanical work of a 0.5 s minimum-jerk movement to the final posture (Eq. 3-3)",
    MovementSolveOptions{}, [](const MovementSolveOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<Work>(o); },
    [](const MovementSolveOptions&) { return MinimumJerkPathHypothesis::traits(); });
}

}  // namespace wristlab
