/// \file potential_energy.cpp
/// Change in potential energy, V(q_f) - V(0): elastic 1/2 q^T K q plus gravitational
/// (model/dynamics.hpp), minimised over the postures that point at the target (Section 3.2.2).

#include <memory>

#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/study/static_posture.hpp"

namespace wristlab {
namespace {

class PotentialEnergy final : public Hypothesis {
 public:
  explicit PotentialEnergy(const StaticPostureOptions& o) : options_(o) {}
  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest&) const override {
    const DynamicsModel model(p);
    const double v0 = potential_energy(model, Eigen::Vector3d::Zero());
    const auto cost = [&model, v0](const Eigen::Vector3d& q) { return potential_energy(model, q) - v0; };
    return minimize_static_posture_cost(cost, target, options_);
  }

 private:
  StaticPostureOptions options_;
};

}  // namespace

HypothesisInfo potential_energy_hypothesis() {
  return declared_hypothesis<StaticPostureOptions>(
    "potential_energy",
    "minimum change in potential energy (elastic + gravitational) from neutral to the final posture",
    StaticPostureOptions{}, [](const StaticPostureOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<PotentialEnergy>(o); });
}

}  // namespace wristlab
