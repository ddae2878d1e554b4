/// \file min_jerk_free.cpp
/// Minimum jerk with a free final posture: the whole movement minimises the integral of
/// qdddot^T qdddot with qddot(0) = qddot(T) = 0. Its solution is the minimum-jerk straight line
/// to the pointing posture nearest neutral, the check of the machinery; see
/// study/free_trajectory.hpp.

#include <memory>

#include "wristlab/study/free_trajectory.hpp"

namespace wristlab {
namespace {

class MinJerkFree final : public Hypothesis {
 public:
  explicit MinJerkFree(const FreeTrajectoryOptions& o) : o_(o) {}
  Prediction predict(const Parameters& p, const Target& target) const override {
    return predict_free_trajectory(p, target, FreeTrajectoryCost::kJerk, o_);
  }
  bool serialises() const override { return true; }  // one Ipopt solve per target

 private:
  FreeTrajectoryOptions o_;
};

const RegisterHypothesis kRegistered(
    "min_jerk_free",
    "minimum integral of squared joint jerk over the whole free trajectory (closed-form check)",
    [](TomlOptions& t) -> std::unique_ptr<Hypothesis> {
      return std::make_unique<MinJerkFree>(read_free_trajectory_options(t, FreeTrajectoryCost::kJerk));
    });

}  // namespace
}  // namespace wristlab
