#pragma once
/// \file variability/trial_set.hpp
/// Repeated movements to one target (trials), as recorded or simulated, and their samples on a
/// common grid of normalised time (each trial's time scaled to [0, 1], read off by linear
/// interpolation of its own samples), the input of the UCM analysis (variability/ucm.hpp).

#include <Eigen/Core>
#include <vector>

#include "wristlab/variability/ucm.hpp"

namespace wristlab {

/// One movement: joint angles at increasing times.
struct Trial {
  std::vector<double> t;           ///< [s], strictly increasing, at least 2
  std::vector<Eigen::Vector3d> q;  ///< (alpha, beta, gamma) [rad], finite
};

/// Trials to one target.
using TrialSet = std::vector<Trial>;

/// "" when valid, else what is wrong: as many angles as times, at least 2 samples, finite,
/// times strictly increasing.
std::string validate(const Trial& trial);

/// The trial at `points` equally spaced normalised times 0 .. 1 (linear interpolation; the
/// first and last samples exactly). Throws InputError for an invalid trial or points < 2.
std::vector<Eigen::Vector3d> normalised_samples(const Trial& trial, int points);

/// Every trial of the set at `points` normalised times.
NormalisedTrials normalise_trials(const TrialSet& trials, int points);

}  // namespace wristlab
