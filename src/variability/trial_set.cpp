#include "wristlab/variability/trial_set.hpp"

#include <cmath>
#include <string>

#include "wristlab/common/error.hpp"

namespace wristlab {

std::string validate(const Trial& trial) {
  if (trial.t.size() != trial.q.size())
    return std::to_string(trial.t.size()) + " times but " + std::to_string(trial.q.size()) + " postures";
  if (trial.t.size() < 2) return "fewer than 2 samples";
  for (std::size_t k = 0; k < trial.t.size(); ++k) {
    if (!std::isfinite(trial.t[k]) || !trial.q[k].allFinite()) return "sample " + std::to_string(k) + " is not finite";
    if (k > 0 && !(trial.t[k] > trial.t[k - 1]))
      return "time is not increasing at sample " + std::to_string(k);
  }
  return "";
}

std::vector<Eigen::Vector3d> normalised_samples(const Trial& trial, int points) {
  if (const std::string e = validate(trial); !e.empty()) throw InputError("trial: " + e);
  if (points < 2) throw InputError("normalised time needs at least 2 points");
  const std::size_t n = trial.t.size();
  const double t0 = trial.t.front(), span = trial.t.back() - t0;
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(points));
  std::size_t j = 0;
  for (int k = 0; k < points; ++k) {
    if (k == 0) { out[0] = trial.q.front(); continue; }
    if (k == points - 1) { out[static_cast<std::size_t>(k)] = trial.q.back(); continue; }
    const double t = t0 + span * static_cast<double>(k) / static_cast<double>(points - 1);
    while (j + 2 < n && trial.t[j + 1] < t) ++j;
    const double w = (t - trial.t[j]) / (trial.t[j + 1] - trial.t[j]);
    out[static_cast<std::size_t>(k)] = (1.0 - w) * trial.q[j] + w * trial.q[j + 1];
  }
  return out;
}

NormalisedTrials normalise_trials(const TrialSet& trials, int points) {
  NormalisedTrials out;
  out.reserve(trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) {
    try {
      out.push_back(normalised_samples(trials[i], points));
    } catch (const InputError& e) {
      throw InputError("trial " + std::to_string(i) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace wristlab
