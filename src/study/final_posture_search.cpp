#include "wristlab/study/final_posture_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {

NlpProblem movement_nlp(const FinalPostureCost& cost, const Target& target,
                        const MovementSolveOptions& o) {
  NlpProblem p;
  p.lower = NlpVector(3);
  p.lower << -o.ps_limit_deg * kDeg, -o.fe_limit_deg * kDeg, -o.rud_limit_deg * kDeg;
  p.upper = -p.lower;
  p.objective.value = [f = cost.value](const NlpVector& x) {
    return f(Eigen::Vector3d(x[0], x[1], x[2]));
  };
  if (cost.value_and_gradient) {
    p.objective.value_and_gradient = [f = cost.value_and_gradient](const NlpVector& x, NlpVector& g) {
      const CostAndGradient v = f(Eigen::Vector3d(x[0], x[1], x[2]));
      g = v.gradient;
      return v.value;
    };
  }
  const double r = 2.0 * std::sin(0.5 * o.pointing_tolerance_deg * kDeg);
  NlpFunction c;
  c.value = [r, d = target.direction](const NlpVector& x) {
    return ((pointing_direction(Eigen::Vector3d(x[0], x[1], x[2])) - d).squaredNorm() - r * r) /
           (2.0 * r);
  };
  p.inequalities.push_back(std::move(c));
  return p;
}

namespace {

// Best of the solver's runs from the given starts.
NlpResult best_of(NlpSolver solver, const NlpProblem& problem,
                  const std::vector<NlpVector>& starts, const NlpOptions& o) {
  NlpResult best;
  bool have = false;
  int evaluations = 0, iterations = 0;
  for (const NlpVector& x0 : starts) {
    NlpResult r = solve_nlp(solver, problem, x0, o);
    evaluations += r.summary.evaluations;
    iterations += r.summary.iterations;
    const bool better = !have || (r.summary.ok() && !best.summary.ok()) ||
                        (r.summary.ok() == best.summary.ok() && r.value < best.value);
    if (better) {
      best = std::move(r);
      have = true;
    }
  }
  best.summary.evaluations = evaluations;
  best.summary.iterations = iterations;
  return best;
}

}  // namespace

Prediction minimize_movement_cost(const FinalPostureCost& cost, const Target& target,
                                  const MovementSolveOptions& o) {
  Prediction pred;
  const NlpProblem problem = movement_nlp(cost, target, o);
  // Seeds: a coarse scan of the exact pointing curve within the bounds.
  struct Seed {
    double value;
    Eigen::Vector3d q;
    bool local_min;
  };
  std::vector<Seed> scan;
  const int n = o.seed_scan_points;
  std::vector<double> values(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3d> qs(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    const double alpha = (-o.ps_limit_deg + 2.0 * o.ps_limit_deg * i / (n - 1)) * kDeg;
    const auto q = posture_for_screen_point(alpha, target.screen);
    if (!q) continue;
    bool inside = true;
    for (int k = 0; k < 3; ++k) inside = inside && (*q)[k] >= problem.lower[k] && (*q)[k] <= problem.upper[k];
    if (!inside) continue;
    const double v = cost.value(*q);
    if (std::isfinite(v)) values[static_cast<std::size_t>(i)] = v;
    qs[static_cast<std::size_t>(i)] = *q;
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(values[k])) continue;
    const bool lm = (i == 0 || values[k] < values[k - 1]) && (i == n - 1 || values[k] <= values[k + 1]);
    scan.push_back({values[k], qs[k], lm});
  }
  if (scan.empty()) {
    pred.status = PredictionStatus::kFailed;
    pred.reason = "no posture on the pointing curve lies within the joint bounds";
    return pred;
  }
  std::stable_sort(scan.begin(), scan.end(), [](const Seed& a, const Seed& b) {
    return a.local_min != b.local_min ? a.local_min : a.value < b.value;
  });
  std::vector<NlpVector> starts;
  for (std::size_t i = 0; i < scan.size() && starts.size() < static_cast<std::size_t>(o.starts); ++i)
    starts.push_back(scan[i].q);

  const NlpResult r = best_of(o.solver, problem, starts, o.nlp);
  pred.posture = Eigen::Vector3d(r.x[0], r.x[1], r.x[2]);
  pred.delta_ps = r.x[0];
  pred.cost = r.value;
  pred.pointing_error = angle_between(pointing_direction(pred.posture), target.direction);
  const std::string name = to_string(o.solver);
  pred.solver = r.summary;
  if (!r.summary.ok()) {
    pred.status = r.summary.status == SolverStatus::kFailed ? PredictionStatus::kFailed
                                                            : PredictionStatus::kWarning;
    pred.reason = name + ": " + r.summary.message;
  }
  if (!o.cross_check) return pred;

  const NlpSolver other = o.solver == NlpSolver::kSlsqp ? NlpSolver::kIpopt : NlpSolver::kSlsqp;
  const NlpResult c = best_of(other, problem, starts, o.nlp);
  const std::string other_name = to_string(other);
  const double spread = std::abs(c.x[0] - r.x[0]) / kDeg;
  double posture_spread = 0.0;
  for (int k = 0; k < 3; ++k) posture_spread = std::max(posture_spread, std::abs(c.x[k] - r.x[k]) / kDeg);
  pred.diagnostics[name + "_delta_ps_deg"] = r.x[0] / kDeg;
  pred.diagnostics[other_name + "_delta_ps_deg"] = c.x[0] / kDeg;
  pred.diagnostics[other_name + "_cost"] = c.value;
  pred.diagnostics["solver_spread_deg"] = spread;
  pred.diagnostics["solver_posture_spread_deg"] = posture_spread;
  if (pred.status == PredictionStatus::kOk && (!c.summary.ok() || spread > o.agreement_tolerance_deg)) {
    std::ostringstream os;
    if (!c.summary.ok()) os << other_name << ": " << c.summary.message << "; ";
    if (spread > o.agreement_tolerance_deg)
      os << "solvers disagree: Delta-PS " << r.x[0] / kDeg << " (" << name << ") vs "
         << c.x[0] / kDeg << " (" << other_name << ") deg";
    pred.status = PredictionStatus::kWarning;
    pred.reason = os.str();
  }
  return pred;
}

}  // namespace wristlab
