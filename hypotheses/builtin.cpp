/// \file builtin.cpp
/// The registration of the project's hypotheses: the one list of them.
#include "wristlab/hypotheses/builtin.hpp"

#include <mutex>

namespace wristlab {

void register_builtin_hypotheses() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (HypothesisInfo (*entry)() :
         {work_hypothesis, effort_hypothesis, postural_effort_hypothesis, potential_energy_hypothesis,
          path_length_hypothesis, interaction_hypothesis, coupled_interaction_hypothesis, min_torque_hypothesis,
          min_torque_change_hypothesis, min_jerk_free_hypothesis, minimum_variance_hypothesis,
          optimal_feedback_hypothesis})
      RegisterHypothesis{entry()};
  });
}

}  // namespace wristlab
