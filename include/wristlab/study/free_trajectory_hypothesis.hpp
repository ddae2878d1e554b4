#pragma once
/// \file study/free_trajectory_hypothesis.hpp
/// The hypothesis object of a free-trajectory cost (min_torque, min_torque_change,
/// min_jerk_free): `path = "free"` (default) optimises the whole movement
/// (study/free_trajectory.hpp); `path = "minimum_jerk"` is its minimum-jerk counterpart, the same
/// cost on a minimum-jerk path with only the final posture free
/// (study/minimum_jerk_counterpart.hpp). Both give their movements (Hypothesis::movement).

#include <memory>

#include "wristlab/study/free_trajectory.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/minimum_jerk_counterpart.hpp"

namespace wristlab {

/// The options of a free-trajectory hypothesis: `path`, then the keys of that path.
struct FreeTrajectoryHypothesisOptions {
  FreeTrajectoryCost cost = FreeTrajectoryCost::kTorque;  ///< set by the hypothesis, not a key
  MovementPath path = MovementPath::kFree;
  FreeTrajectoryOptions free;                  ///< path = "free"
  MinimumJerkCounterpartOptions counterpart;   ///< path = "minimum_jerk"

  /// The defaults of a cost (free_trajectory_defaults()).
  static FreeTrajectoryHypothesisOptions defaults(FreeTrajectoryCost cost);

  template <class Fields>
  void fields(Fields& f) {
    f("path", path, "optimise the whole movement, or the cost on a minimum-jerk path");
    if (path == MovementPath::kMinimumJerk) {
      f("", counterpart, "");
      return;
    }
    f("", free, "");
    if (cost == FreeTrajectoryCost::kTorque)
      f("zero_end_acceleration", free.zero_end_acceleration,
        "also qddot(0) = qddot(T) = 0 (no minimiser: converges at first order to the free end; docs/hypotheses.md)");
  }
};

/// The registry entry of a free-trajectory cost.
HypothesisInfo free_trajectory_hypothesis(std::string name, std::string description, FreeTrajectoryCost cost);

}  // namespace wristlab
