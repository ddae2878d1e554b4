#pragma once
/// \file study/path_comparison.hpp
/// Free paths beside minimum-jerk paths: for every free-trajectory hypothesis of a study that
/// also runs its minimum-jerk counterpart (the same registered hypothesis with
/// path = "minimum_jerk", study/minimum_jerk_counterpart.hpp), report.md shows the two side by
/// side. Whether Delta-PS comes from the cost or from the minimum-jerk assumption is then read
/// off one table: the fits of both, the costs' ratio, how far the free paths stray from the
/// minimum-jerk line and how much Delta-PS moves.

#include <cstddef>
#include <string>
#include <vector>

#include "wristlab/study/config.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {

/// A free-trajectory hypothesis and its minimum-jerk counterpart (indices into config.hypotheses).
struct PathPair {
  std::size_t free = 0, minimum_jerk = 0;
};

/// The pairs of a study: same hypothesis_name, one with a free path, one with a minimum-jerk path.
std::vector<PathPair> path_pairs(const StudyConfig& config);

/// The comparison of one pair at one sweep point, over the targets usable in both.
struct PathComparison {
  int targets = 0;                      ///< usable in both
  double cost_ratio_min = 0.0, cost_ratio_mean = 0.0, cost_ratio_max = 0.0;  ///< free / minimum jerk
  double path_distance_median_deg = 0.0;  ///< of the free path from the minimum-jerk line to its end
  double path_distance_max_deg = 0.0;
  double delta_ps_difference_mean_deg = 0.0;  ///< |dPS free - dPS minimum jerk|
  double delta_ps_difference_max_deg = 0.0;
  double delta_ps_difference_max_at_deg = 0.0;  ///< target angle of the largest difference
};
PathComparison compare_paths(const HypothesisResult& free, const HypothesisResult& minimum_jerk);

/// report.md's section (empty when the study has no pair).
std::string path_comparison_markdown(const StudyConfig& config, const StudyResult& result);

}  // namespace wristlab
