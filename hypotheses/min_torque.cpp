/// \file min_torque.cpp
/// Minimum torque: the whole movement from rest at neutral to rest at a free final posture pointing
/// exactly at the target minimises the integral of tau^T tau (the 3-DOF inverse dynamics,
/// Eq. 2-2), qddot free at the ends unless zero_end_acceleration; see study/free_trajectory.hpp. With
/// path = "minimum_jerk", its minimum-jerk counterpart (study/minimum_jerk_counterpart.hpp).

#include <memory>

#include "wristlab/study/free_trajectory_hypothesis.hpp"

namespace wristlab {
namespace {

const RegisterHypothesis kRegistered(
    free_trajectory_hypothesis("min_torque",
                               "minimum integral of tau^T tau over the whole free trajectory (full inverse dynamics, Ipopt collocation)",
                               FreeTrajectoryCost::kTorque));

}  // namespace
}  // namespace wristlab
