#pragma once
/// \file study/predicted_movement.hpp
/// The movement a hypothesis predicts, sampled in time: for the movement hypotheses the path the
/// hand takes from neutral to its final posture and the torques that drive it. The study writes
/// these to trajectories.csv on request (`[output] trajectories`, docs/study.md).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// Which kind of path a movement follows.
enum class MovementPath {
  kMinimumJerk,  ///< q(t) = s(t) q_f, the minimum-jerk profile in every joint (Section 3.2.2)
  kFree,         ///< optimal for a cost over the whole movement (study/free_trajectory.hpp)
};
constexpr std::array<Spelling<MovementPath>, 2> option_spellings(MovementPath) {
  return {{{MovementPath::kMinimumJerk, "minimum_jerk", "the minimum-jerk profile in every joint"},
           {MovementPath::kFree, "free", "optimal for the cost over the whole movement"}}};
}
const char* to_string(MovementPath path);  ///< "minimum_jerk", "free"

/// A movement sampled at increasing times from 0 to its duration.
struct PredictedMovement {
  MovementPath path = MovementPath::kMinimumJerk;
  std::vector<double> t;               ///< [s]
  std::vector<Eigen::Vector3d> q;      ///< (alpha, beta, gamma) [rad]
  std::vector<Eigen::Vector3d> qd;     ///< [rad/s]
  std::vector<Eigen::Vector3d> tau;    ///< joint torques [N m]
};

/// The minimum-jerk movement from neutral to q_final over duration_s, `samples` equally spaced
/// times (>= 2), the torques by the full inverse dynamics (Eq. 2-2).
PredictedMovement minimum_jerk_movement_to(const Parameters& p, const Eigen::Vector3d& q_final,
                                           double duration_s, int samples = 101);

/// The largest joint-space distance |q(t) - s(t) q(T)| of a movement from the minimum-jerk path
/// to its own end, over its samples [rad].
double largest_distance_from_minimum_jerk(const PredictedMovement& m);

}  // namespace wristlab
