#pragma once
/// \file hypotheses/builtin.hpp
/// The project's hypotheses (one file each in hypotheses/) and their registration. A program
/// that names hypotheses in configs calls register_builtin_hypotheses() once at start-up (the
/// command line, the Python module and tests/consumer do); nothing registers itself, so the
/// library links as a plain archive.

#include "wristlab/study/hypothesis.hpp"

namespace wristlab {

/// Registers every hypothesis below as built-in (never replaced); calling it again does nothing.
/// Thread-safe.
void register_builtin_hypotheses();

/// The registry entries, one per file of hypotheses/.
HypothesisInfo work_hypothesis();
HypothesisInfo effort_hypothesis();
HypothesisInfo postural_effort_hypothesis();
HypothesisInfo potential_energy_hypothesis();
HypothesisInfo path_length_hypothesis();
HypothesisInfo interaction_hypothesis();
HypothesisInfo coupled_interaction_hypothesis();
HypothesisInfo min_torque_hypothesis();
HypothesisInfo min_torque_change_hypothesis();
HypothesisInfo min_jerk_free_hypothesis();
HypothesisInfo minimum_variance_hypothesis();
HypothesisInfo optimal_feedback_hypothesis();

}  // namespace wristlab
