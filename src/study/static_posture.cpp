#include "wristlab/study/static_posture.hpp"

#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::string PsScanOptions::validate() const {
  if (!(alpha_min_deg < alpha_max_deg)) return "alpha_max_deg must be greater than alpha_min_deg";
  return "";
}

std::optional<Eigen::Vector3d> pointing_curve_posture(double alpha, const Target& target) {
  return posture_for_screen_point(alpha, target.screen);
}

NlpProblem static_posture_nlp(const PostureCost& cost, const Target& target) {
  NlpProblem p;
  p.lower = NlpVector::Constant(3, -90.0 * kDeg);
  p.upper = NlpVector::Constant(3, 90.0 * kDeg);
  p.objective.value = [cost](const NlpVector& x) { return cost(Eigen::Vector3d(x[0], x[1], x[2])); };
  for (int k = 0; k < 2; ++k) {
    NlpFunction h;
    h.value = [k, xy = target.screen](const NlpVector& x) {
      return screen_coordinates(Eigen::Vector3d(x[0], x[1], x[2]))[k] - xy[k];
    };
    p.equalities.push_back(std::move(h));
  }
  return p;
}

NlpResult solve_static_posture_nlp(NlpSolver solver, const PostureCost& cost,
                                   const Target& target, int starts, const NlpOptions& options) {
  const NlpProblem problem = static_posture_nlp(cost, target);
  NlpResult best;
  bool have = false;
  for (int s = 0; s < starts; ++s) {
    const double alpha0 = starts == 1 ? 0.0 : (-45.0 + 90.0 * s / (starts - 1)) * kDeg;
    const auto q0 = pointing_curve_posture(alpha0, target);
    NlpVector x0 = NlpVector::Zero(3);
    if (q0) x0 = *q0;
    NlpResult r = solve_nlp(solver, problem, x0, options);
    const bool better = !have || (r.summary.ok() && !best.summary.ok()) ||
                        (r.summary.ok() == best.summary.ok() && r.value < best.value);
    if (better) {
      const int ev = have ? best.summary.evaluations : 0, it = have ? best.summary.iterations : 0;
      best = std::move(r);
      best.summary.evaluations += ev;
      best.summary.iterations += it;
      have = true;
    } else {
      best.summary.evaluations += r.summary.evaluations;
      best.summary.iterations += r.summary.iterations;
    }
  }
  return best;
}

Prediction minimize_static_posture_cost(const PostureCost& cost, const Target& target,
                                        const StaticPostureOptions& o) {
  Prediction pred;
  // The cost along the exact pointing curve; +inf where the curve does not exist.
  const auto on_curve = [&](double alpha) {
    const auto q = pointing_curve_posture(alpha, target);
    return q ? cost(*q) : kInf;
  };
  ScanOptions scan;
  scan.scan_points = o.scan.scan_points;
  scan.x_tolerance = o.scan.alpha_tolerance_deg * kDeg;
  const ScalarMinimum m =
      minimize_scalar_global(on_curve, o.scan.alpha_min_deg * kDeg, o.scan.alpha_max_deg * kDeg, scan);
  const auto q = pointing_curve_posture(m.x, target);
  if (m.summary.status == SolverStatus::kFailed || !q) {
    pred.status = PredictionStatus::kFailed;
    pred.reason = "curve minimisation: " + m.summary.message;
    return pred;
  }
  pred.posture = *q;
  pred.delta_ps = m.x;
  pred.cost = m.value;
  pred.pointing_error = angle_between(pointing_direction(*q), target.direction);
  pred.solver = m.summary;
  pred.diagnostics["curve_local_minima"] = m.local_minima;
  if (!m.summary.ok()) {
    pred.status = PredictionStatus::kWarning;
    pred.reason = "curve minimisation: " + m.summary.message;
  }
  if (!o.cross_check) return pred;

  // Cross-check: the same problem as an NLP in three variables, by both solvers.
  double lo = m.x, hi = m.x;
  std::ostringstream why;
  for (NlpSolver s : {NlpSolver::kSlsqp, NlpSolver::kIpopt}) {
    const NlpResult r = solve_static_posture_nlp(s, cost, target, o.nlp_starts);
    const std::string name = to_string(s);
    pred.diagnostics[name + "_delta_ps_deg"] = r.x[0] / kDeg;
    pred.diagnostics[name + "_cost"] = r.value;
    pred.diagnostics[name + "_iterations"] = r.summary.iterations;
    if (!r.summary.ok()) why << name << ": " << r.summary.message << "; ";
    lo = std::min(lo, r.x[0]);
    hi = std::max(hi, r.x[0]);
  }
  const double spread = (hi - lo) / kDeg;
  pred.diagnostics["solver_spread_deg"] = spread;
  if (spread > o.agreement_tolerance_deg)
    why << "solvers disagree: Delta-PS spread " << spread << " deg > " << o.agreement_tolerance_deg
        << " deg; ";
  if (!why.str().empty() && pred.status == PredictionStatus::kOk) {
    pred.status = PredictionStatus::kWarning;
    pred.reason = why.str();
  }
  return pred;
}

}  // namespace wristlab
