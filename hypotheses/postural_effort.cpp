/// \file postural_effort.cpp
/// Postural (end-point) effort, Eq. 3-5/3-6: the magnitude of the static joint torque
/// K q + g(q) that holds the final posture, with the sin(beta) cross term of the non-orthogonal
/// joint axes, minimised over the postures that point at the target.

#include <memory>

#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/static_posture.hpp"

namespace wristlab {
namespace {

class PosturalEffort final : public Hypothesis {
 public:
  explicit PosturalEffort(const StaticPostureOptions& o) : options_(o) {}
  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest&) const override {
    const DynamicsModel model(p);
    const auto cost = [&model](const Eigen::Vector3d& q) {
      return joint_torque_magnitude(static_torque(model, q), q[1]);  // Eq. 3-5 with Eq. 3-6
    };
    return minimize_static_posture_cost(cost, target, options_);
  }

 private:
  StaticPostureOptions options_;
};

}  // namespace

HypothesisInfo postural_effort_hypothesis() {
  return declared_hypothesis<StaticPostureOptions>(
    "postural_effort",
    "minimum magnitude of the static torque K q + g(q) holding the final posture (Eq. 3-5/3-6)",
    StaticPostureOptions{}, [](const StaticPostureOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<PosturalEffort>(o); });
}

}  // namespace wristlab
