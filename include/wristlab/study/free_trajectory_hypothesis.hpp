#pragma once
/// \file study/free_trajectory_hypothesis.hpp
/// The hypothesis object of a free-trajectory cost (min_torque, min_torque_change,
/// min_jerk_free): `path = "free"` (default) optimises the whole movement
/// (study/free_trajectory.hpp); `path = "minimum_jerk"` is its minimum-jerk counterpart, the same
/// cost on a minimum-jerk path with only the final posture free
/// (study/minimum_jerk_counterpart.hpp). Both give their movements (Hypothesis::movement).

#include <memory>

#include "wristlab/io/toml_options.hpp"
#include "wristlab/study/free_trajectory.hpp"
#include "wristlab/study/hypothesis.hpp"

namespace wristlab {

/// Reads `path` and the options of that path (strict; finish() is the caller's).
std::unique_ptr<Hypothesis> make_free_trajectory_hypothesis(TomlOptions& options, FreeTrajectoryCost cost);

}  // namespace wristlab
