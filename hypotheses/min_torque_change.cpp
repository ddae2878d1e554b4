/// \file min_torque_change.cpp
/// Minimum torque change (Uno, Kawato and Suzuki 1989): the whole movement minimises the integral
/// of taudot^T taudot, with qddot(0) = qddot(T) = 0; see study/free_trajectory.hpp.

#include <memory>

#include "wristlab/study/free_trajectory.hpp"

namespace wristlab {
namespace {

class MinTorqueChange final : public Hypothesis {
 public:
  explicit MinTorqueChange(const FreeTrajectoryOptions& o) : o_(o) {}
  Prediction predict(const Parameters& p, const Target& target) const override {
    return predict_free_trajectory(p, target, FreeTrajectoryCost::kTorqueChange, o_);
  }
  bool serialises() const override { return true; }  // one Ipopt solve per target

 private:
  FreeTrajectoryOptions o_;
};

const RegisterHypothesis kRegistered(
    "min_torque_change",
    "minimum integral of taudot^T taudot over the whole free trajectory (Uno, Kawato and Suzuki 1989)",
    [](TomlOptions& t) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<MinTorqueChange>(read_free_trajectory_options(t, FreeTrajectoryCost::kTorqueChange));
    });

}  // namespace
}  // namespace wristlab
