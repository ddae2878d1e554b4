#include "wristlab/study/path_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

namespace wristlab {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool usable(const Prediction& p) { return p.status != PredictionStatus::kFailed; }

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<PathPair> path_pairs(const StudyConfig& c) {
  std::vector<PathPair> pairs;
  for (std::size_t f = 0; f < c.hypotheses.size(); ++f) {
    if (c.hypotheses[f].traits.movement != MovementPath::kFree) continue;
    for (std::size_t m = 0; m < c.hypotheses.size(); ++m)
      if (c.hypotheses[m].hypothesis_name == c.hypotheses[f].hypothesis_name &&
          c.hypotheses[m].traits.movement == MovementPath::kMinimumJerk) {
        pairs.push_back({f, m});
        break;
      }
  }
  return pairs;
}

PathComparison compare_paths(const HypothesisResult& free, const HypothesisResult& mj) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PathComparison out;
  std::vector<double> ratios, distances;
  double diff_sum = 0.0;
  out.delta_ps_difference_max_deg = nan;
  for (std::size_t t = 0; t < std::min(free.targets.size(), mj.targets.size()); ++t) {
    const Prediction& a = free.targets[t].prediction;
    const Prediction& b = mj.targets[t].prediction;
    if (!usable(a) || !usable(b)) continue;
    ++out.targets;
    if (std::isfinite(a.cost) && std::isfinite(b.cost) && b.cost > 0.0) ratios.push_back(a.cost / b.cost);
    if (const auto d = a.diagnostics.find("path_distance_from_minimum_jerk_deg"); d != a.diagnostics.end())
      distances.push_back(d->second);
    const double diff = std::abs(a.delta_ps - b.delta_ps) * kRadToDeg;
    diff_sum += diff;
    if (!(diff <= out.delta_ps_difference_max_deg)) {
      out.delta_ps_difference_max_deg = diff;
      out.delta_ps_difference_max_at_deg = free.targets[t].target.angle_deg;
    }
  }
  out.delta_ps_difference_mean_deg = out.targets ? diff_sum / out.targets : nan;
  out.cost_ratio_min = ratios.empty() ? nan : *std::min_element(ratios.begin(), ratios.end());
  out.cost_ratio_max = ratios.empty() ? nan : *std::max_element(ratios.begin(), ratios.end());
  out.cost_ratio_mean = nan;
  if (!ratios.empty()) {
    double s = 0.0;
    for (double r : ratios) s += r;
    out.cost_ratio_mean = s / ratios.size();
  }
  out.path_distance_median_deg = median(distances);
  out.path_distance_max_deg = distances.empty() ? nan : *std::max_element(distances.begin(), distances.end());
  return out;
}

std::string path_comparison_markdown(const StudyConfig& c, const StudyResult& r) {
  const std::vector<PathPair> pairs = path_pairs(c);
  if (pairs.empty()) return "";
  std::ostringstream os;
  os << "## Free paths beside minimum-jerk paths\n\n"
     << "Each free-trajectory hypothesis (the whole movement optimal for its cost) beside its "
        "minimum-jerk counterpart (the same cost along a minimum-jerk path, only the final posture "
        "free, as the thesis's work and effort): if the two agree, Delta-PS comes from the cost, not "
        "from the minimum-jerk assumption. Cost ratio: free / minimum jerk per target (at most 1 "
        "up to the discretisations, the free problem being the larger); path distance: the free "
        "path's largest joint-space distance from the minimum-jerk line to its own end.\n\n";
  const std::size_t shown = c.sensitivity ? 1 : r.points.size();
  for (std::size_t p = 0; p < shown; ++p) {
    if (shown > 1) os << "Sweep point " << p << ": " << c.sweep[p].label() << "\n\n";
    os << "| free | minimum jerk | A [deg] free / mj | B [cycles/rev] | C [deg] | peak abs dPS [deg] "
          "| cost ratio min / mean / max | path distance median / max [deg] "
          "| abs dPS difference mean / max [deg] (at target) |\n"
       << "|---|---|--:|--:|--:|--:|--:|--:|--:|\n";
    for (const PathPair& pair : pairs) {
      const HypothesisResult& f = r.points[p].hypotheses[pair.free];
      const HypothesisResult& m = r.points[p].hypotheses[pair.minimum_jerk];
      const PathComparison k = compare_paths(f, m);
      const auto both = [](const HypothesisResult& a, const HypothesisResult& b, auto get, int digits) {
        return (a.fit.ok() ? number(get(a), digits) : "-") + " / " + (b.fit.ok() ? number(get(b), digits) : "-");
      };
      os << "| `" << f.name << "` | `" << m.name << "` | "
         << both(f, m, [](const HypothesisResult& h) { return h.fit.amplitude; }, 2) << " | "
         << both(f, m, [](const HypothesisResult& h) { return h.fit.frequency; }, 2) << " | "
         << both(f, m, [](const HypothesisResult& h) { return h.fit.phase * kRadToDeg; }, 1) << " | "
         << number(f.peak_abs_delta_ps_deg, 2) << " / " << number(m.peak_abs_delta_ps_deg, 2) << " | "
         << number(k.cost_ratio_min, 3) << " / " << number(k.cost_ratio_mean, 3) << " / "
         << number(k.cost_ratio_max, 3) << " | " << number(k.path_distance_median_deg, 2) << " / "
         << number(k.path_distance_max_deg, 2) << " | " << number(k.delta_ps_difference_mean_deg, 3) << " / "
         << number(k.delta_ps_difference_max_deg, 3) << " (" << number(k.delta_ps_difference_max_at_deg, 0)
         << " deg) |\n";
    }
    os << '\n';
  }
  if (r.movements)
    os << "The movements are in `trajectories.csv` (plot: `trajectories.png`).\n\n";
  return os.str();
}

}  // namespace wristlab
