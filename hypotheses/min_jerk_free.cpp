/// \file min_jerk_free.cpp
/// Minimum jerk with a free final posture: the whole movement minimises the integral of
/// qdddot^T qdddot with qddot(0) = qddot(T) = 0. Its solution is the minimum-jerk straight line
/// to the pointing posture nearest neutral, the check of the machinery; see
/// study/free_trajectory.hpp. With path = "minimum_jerk", its minimum-jerk counterpart
/// (study/minimum_jerk_counterpart.hpp), which is the same posture by construction.

#include <memory>

#include "wristlab/study/free_trajectory_hypothesis.hpp"

namespace wristlab {
namespace {

const RegisterHypothesis kRegistered(
    free_trajectory_hypothesis("min_jerk_free",
                               "minimum integral of squared joint jerk over the whole free trajectory (closed-form check)",
                               FreeTrajectoryCost::kJerk));

}  // namespace
}  // namespace wristlab
