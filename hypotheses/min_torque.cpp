/// \file min_torque.cpp
/// Minimum torque: the whole movement from rest at neutral to rest at a free final posture pointing
/// exactly at the target minimises the integral of tau^T tau (the 3-DOF inverse dynamics,
/// Eq. 2-2), qddot free at the ends unless zero_end_acceleration; see study/free_trajectory.hpp.

#include <memory>

#include "wristlab/study/free_trajectory.hpp"

namespace wristlab {
namespace {

class MinTorque final : public Hypothesis {
 public:
  explicit MinTorque(const FreeTrajectoryOptions& o) : o_(o) {}
  Prediction predict(const Parameters& p, const Target& target) const override {
    return predict_free_trajectory(p, target, FreeTrajectoryCost::kTorque, o_);
  }
  bool serialises() const override { return true; }  // one Ipopt solve per target

 private:
  FreeTrajectoryOptions o_;
};

const RegisterHypothesis kRegistered(
    "min_torque",
    "minimum integral of tau^T tau over the whole free trajectory (full inverse dynamics, Ipopt collocation)",
    [](TomlOptions& t) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<MinTorque>(read_free_trajectory_options(t, FreeTrajectoryCost::kTorque));
    });

}  // namespace
}  // namespace wristlab
