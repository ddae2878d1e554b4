/// \file path_length.cpp
/// Path length, Eq. 3-9: the rotation angle of the hand frame from neutral (equivalent
/// angle-axis of the final orientation), minimised over the postures that point at the target.

#include <memory>

#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/static_posture.hpp"

namespace wristlab {
namespace {

class PathLength final : public Hypothesis {
 public:
  explicit PathLength(const StaticPostureOptions& o) : options_(o) {}
  Prediction predict(const Parameters&, const Target& target) const override {
    const auto cost = [](const Eigen::Vector3d& q) { return rotation_angle_from_neutral(q); };
    return minimize_static_posture_cost(cost, target, options_);
  }

 private:
  StaticPostureOptions options_;
};

const RegisterHypothesis kRegistered(declared_hypothesis<StaticPostureOptions>(
    "path_length",
    "minimum rotation angle of the hand frame from neutral (Eq. 3-9)",
    StaticPostureOptions{}, [](const StaticPostureOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<PathLength>(o); }));

}  // namespace
}  // namespace wristlab
