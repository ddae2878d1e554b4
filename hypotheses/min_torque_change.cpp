/// \file min_torque_change.cpp
/// Minimum torque change (Uno, Kawato and Suzuki 1989): the whole movement minimises the integral
/// of taudot^T taudot, with qddot(0) = qddot(T) = 0; see study/free_trajectory.hpp. With
/// path = "minimum_jerk", its minimum-jerk counterpart (study/minimum_jerk_counterpart.hpp).

#include <memory>

#include "wristlab/study/free_trajectory_hypothesis.hpp"

namespace wristlab {
namespace {

const RegisterHypothesis kRegistered(
    free_trajectory_hypothesis("min_torque_change",
                               "minimum integral of taudot^T taudot over the whole free trajectory (Uno, Kawato and Suzuki 1989)",
                               FreeTrajectoryCost::kTorqueChange));

}  // namespace
}  // namespace wristlab
