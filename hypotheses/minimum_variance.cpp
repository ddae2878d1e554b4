/// \file minimum_variance.cpp
/// Minimum endpoint variance (Harris & Wolpert 1998): the wrist linearised at the start posture
/// (or, with linearization = "mean", the nonlinear wrist linearised along each plan's own
/// movement, study/self_linearized_plans.hpp), driven through a first-order torque filter by a
/// command with signal-dependent noise (sd c_sdn |u_j|), moves in duration_s and holds for
/// hold_s; among the final postures that point at the target (the pointing curve of Eq. 3-7/3-8,
/// parameterised by alpha) the hypothesis picks the one whose minimum-variance plan
/// (numerics/minimum_variance.hpp, the full rest state held over the hold) leaves the least
/// variance of the two screen coordinates at the end (through the screen Jacobian at the final
/// posture). docs/hypotheses.md.

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/minimum_variance.hpp"
#include "wristlab/numerics/newton_krylov.hpp"
#include "wristlab/numerics/random.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/static_posture.hpp"
#include "wristlab/study/self_linearized_plans.hpp"
#include "wristlab/study/stochastic_plant.hpp"
#include "wristlab/study/trials.hpp"

namespace wristlab {
namespace {

/// Where the plant of the plan is linearised.
enum class VarianceLinearization {
  kStart,  ///< at the start posture once
  kMean,   ///< along the nonlinear movement of the plan's own commands
};
constexpr std::array<Spelling<VarianceLinearization>, 2> option_spellings(VarianceLinearization) {
  return {{{VarianceLinearization::kStart, "start", "the plant linearised at the start posture once"},
           {VarianceLinearization::kMean, "mean",
            "the nonlinear plant linearised along the movement of the plan's own commands (a fixed point, by Newton-Krylov continued from the start posture)"}}};
}

struct MinimumVarianceOptions {
  double duration_s = 0.5;      ///< movement time [s]; Section 3.2.2
  double hold_s = 0.1;          ///< hold after the movement [s]
  double dt_s = 0.01;           ///< time step of the discrete plant [s]
  double tau_muscle_s = 0.04;   ///< torque filter time constant [s]
  double c_sdn = 0.1;           ///< signal-dependent noise: sd = c_sdn |u_j|
  VarianceLinearization linearization = VarianceLinearization::kStart;
  double command_tolerance = 1e-8;     ///< relative residual |G(u) - u| / |u| of a converged plan
  int max_newton_steps = 8;            ///< Newton steps a plan of the continuation at most
  double continuation_step_deg = 5.0;  ///< longest step of the goal posture between plans
  PsScanOptions scan = default_scan();

  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", duration_s, Range{0.05, 10.0}, "s", "movement time (Section 3.2.2: 0.5 s)");
    f("hold_s", hold_s, Range{0.0, 10.0}, "s", "hold after the movement, over which the rest state is held (0: the last point only)");
    f("dt_s", dt_s, Range{1e-4, 0.1}, "s", "time step of the discrete plant");
    f("tau_muscle_s", tau_muscle_s, Range{1e-3, 1.0}, "s", "time constant of the first-order torque filter");
    f("c_sdn", c_sdn, Range{1e-6, 10.0}, "",
      "signal-dependent noise, sd = c_sdn |u_j| per joint (the plan does not depend on it; the variance scales as its square)");
    f("linearization", linearization, "where the plant of each plan is linearised");
    f("command_tolerance", command_tolerance, Range{1e-14, 1e-2}, "",
      "with linearization = \"mean\": largest |u_plan - u|_inf / |u|_inf of a converged plan, u its commands and u_plan the plan "
      "made along their nonlinear movement (the endpoint variances the search compares are converged to about this)");
    f("max_newton_steps", max_newton_steps, Range{1, 100}, "",
      "with linearization = \"mean\": Newton-Krylov steps at most a posture of the continuation (a failure halves the step)");
    f("continuation_step_deg", continuation_step_deg, Range{0.1, 90.0}, "deg",
      "with linearization = \"mean\": longest change of the goal posture (max over the joints) from a planned posture to the next");
    f("", scan, "");
  }
  std::string validate() const {
    if (const std::string e = scan.validate(); !e.empty()) return e;
    if (steps(duration_s) < 2) return "duration_s must be at least 2 time steps dt_s";
    return "";
  }
  int steps(double s) const { return static_cast<int>(std::lround(s / dt_s)); }

 private:
  // 5 deg steps over +-90 deg, then Brent: each point is one minimum-variance plan (~1 ms).
  static PsScanOptions default_scan() {
    PsScanOptions s;
    s.scan_points = 37;
    s.alpha_tolerance_deg = 1e-6;
    return s;
  }
};

// With "mean", the search's answer is checked at this distance on both sides along the curve: a
// minimum has plans there, of more variance. A plan that cannot be made there, or one of less
// variance (the search was stopped by postures without plans further on), puts the answer at
// the edge of the planned postures. 0.1 deg: far above Brent's tolerance (1e-6 deg), far below
// the scan step (5 deg), and a single continuation step from the answer's plan.
constexpr double kFoldEdgeDeg = 0.1;

// The alphas (exclusive) of the first scan points each way that the walk along the pointing
// curve could not plan; +-infinity where it planned to the end of the scan.
struct CurveReach {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
};

// The plans along the pointing curve at alpha_min + i h (i < points), continued from the scan
// point nearest the start that can be reached from rest, one scan step at a time each way; a
// direction ends at the first point the continuation cannot reach (where the plans fold,
// docs/hypotheses.md). So the search afterwards sees one branch of plans, whatever the order in
// which it visits the curve, and no time goes into postures past a fold.
CurveReach walk_along_curve(SelfLinearizedPlans& plans, const Target& target, double alpha_min, double h, int points) {
  auto grid = [&](int i) { return pointing_curve_posture(alpha_min + i * h, target); };
  std::vector<std::pair<double, int>> by_distance;  // the seed: the first reached from rest
  for (int i = 0; i < points; ++i)
    if (const auto q = grid(i)) by_distance.emplace_back(q->cwiseAbs().maxCoeff(), i);
  std::sort(by_distance.begin(), by_distance.end());
  int seed = -1;
  for (const auto& [distance, i] : by_distance)
    if (plans.plan(*grid(i))) {
      seed = i;
      break;
    }
  CurveReach reach;
  if (seed < 0) {
    reach.lo = reach.hi = alpha_min;  // nothing reachable
    return reach;
  }
  for (int i = seed + 1; i < points && !std::isfinite(reach.hi); ++i)
    if (const auto q = grid(i); !q || !plans.plan(*q)) reach.hi = alpha_min + i * h;
  for (int i = seed - 1; i >= 0 && !std::isfinite(reach.lo); --i)
    if (const auto q = grid(i); !q || !plans.plan(*q)) reach.lo = alpha_min + i * h;
  return reach;
}

class MinimumVarianceHypothesis final : public Hypothesis {
 public:
  explicit MinimumVarianceHypothesis(const MinimumVarianceOptions& o) : o_(o) {}

  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest& request) const override {
    Prediction pred;
    const DynamicsModel model(p);
    const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), o_.dt_s, o_.tau_muscle_s);
    const int moving = o_.steps(o_.duration_s), held = o_.steps(o_.hold_s);
    const int T = moving + held + 1, hold = held + 1;
    const double k = o_.c_sdn * o_.c_sdn;
    const Eigen::MatrixXd A = plant.A, B = plant.B;
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(9);
    const bool iterative = o_.linearization == VarianceLinearization::kMean;
    NewtonKrylovOptions newton;
    newton.relative_tolerance = o_.command_tolerance;
    newton.max_newton_steps = o_.max_newton_steps;
    SelfLinearizedPlans along_mean(model, plant, k, T, hold, o_.continuation_step_deg * kDeg, newton);
    LinearizedPlan last;  // with "mean": the last plan and the plant it was made on
    // The plan to rest at q: on the start-linearised plant, or (iterative) on the nonlinear plant
    // linearised along its movement; nothing when the continuation cannot reach q.
    auto plan_to = [&](const Eigen::Vector3d& q) -> std::optional<MinimumVarianceResult> {
      if (!iterative) return minimum_variance(A, B, k, x0, Eigen::VectorXd(rest_state(plant, q)), T, hold);
      std::optional<LinearizedPlan> lp = along_mean.plan(q);
      if (!lp) return std::nullopt;
      last = std::move(*lp);
      return last.plan;
    };
    auto endpoint_variance = [&](const Eigen::Vector3d& q, const MinimumVarianceResult& r) {
      const Eigen::Matrix<double, 2, 3> S = screen_jacobian(q);
      return (S * r.covariance.back().topLeftCorner<3, 3>() * S.transpose()).trace();
    };
    ScanOptions scan;
    scan.scan_points = o_.scan.scan_points;
    scan.x_tolerance = o_.scan.alpha_tolerance_deg * kDeg;
    const double alpha_min = o_.scan.alpha_min_deg * kDeg, alpha_max = o_.scan.alpha_max_deg * kDeg;
    // With "mean": first the walk along the curve; beyond it the curve counts as unreachable.
    // `unplanned`: the alphas on the curve whose plan could not be made.
    const double h = (alpha_max - alpha_min) / (scan.scan_points - 1);
    const CurveReach reach = iterative ? walk_along_curve(along_mean, target, alpha_min, h, scan.scan_points) : CurveReach{};
    std::vector<double> unplanned;
    for (double a : {reach.lo, reach.hi})
      if (std::isfinite(a) && pointing_curve_posture(a, target)) unplanned.push_back(a);
    // A posture whose plan the continuation cannot reach counts as unreachable, like one off the
    // pointing curve (docs/hypotheses.md: where that happens).
    const ScalarFunction f = [&](double alpha) {
      const auto q = pointing_curve_posture(alpha, target);
      if (!q || alpha <= reach.lo || alpha >= reach.hi) return std::numeric_limits<double>::infinity();
      const std::optional<MinimumVarianceResult> r = plan_to(*q);
      if (!r) unplanned.push_back(alpha);
      return r ? endpoint_variance(*q, *r) : std::numeric_limits<double>::infinity();
    };
    const ScalarMinimum m = minimize_scalar_global(f, alpha_min, alpha_max, scan);
    const auto q = pointing_curve_posture(m.x, target);
    pred.solver = m.summary;
    // With "mean": the search ends against postures whose plan does not exist when a posture
    // next to its answer has no plan or less variance; the least variance is then that of the
    // fold where the plans end, not a minimum (docs/hypotheses.md).
    bool at_fold = false;
    if (iterative && std::isfinite(m.value))
      for (double side : {-1.0, 1.0}) {
        const double a = m.x + side * kFoldEdgeDeg * kDeg;
        if (a < alpha_min || a > alpha_max || !pointing_curve_posture(a, target)) continue;  // the range's end
        const double v = f(a);
        at_fold = at_fold || !std::isfinite(v) || v < m.value;
      }
    const std::optional<MinimumVarianceResult> found =
      m.summary.status == SolverStatus::kFailed || !q ? std::nullopt : plan_to(*q);
    if (!found) {
      pred.status = PredictionStatus::kFailed;
      pred.reason = "minimum-variance search over alpha: " +
                    (m.summary.status == SolverStatus::kFailed ? m.summary.message : "no posture's plan could be made");
      return pred;
    }
    const MinimumVarianceResult& plan = *found;
    pred.posture = *q;
    pred.delta_ps = q->x();
    pred.cost = m.value;  // the endpoint's variance of the two screen coordinates
    pred.pointing_error = angle_between(pointing_direction(*q), target.direction);
    pred.diagnostics["endpoint_pointing_sd_deg"] = std::sqrt(m.value) / kDeg;
    pred.diagnostics["held_state_variance"] = plan.objective;
    pred.diagnostics["curve_local_minima"] = m.local_minima;
    if (!m.summary.ok()) {
      pred.status = PredictionStatus::kWarning;
      pred.reason = "minimum-variance search over alpha: " + m.summary.message;
    }
    if (iterative) {
      pred.diagnostics["plans"] = along_mean.plans();
      pred.diagnostics["unreached_plans"] = along_mean.unreached();
      pred.diagnostics["newton_steps"] = static_cast<double>(along_mean.newton_steps());
      pred.diagnostics["plan_map_evaluations"] = static_cast<double>(along_mean.evaluations());
      // The scan points the walk along the curve planned: [-90, 90] unless the plans fold.
      pred.diagnostics["planned_alpha_min_deg"] = (std::isfinite(reach.lo) ? reach.lo + h : alpha_min) / kDeg;
      pred.diagnostics["planned_alpha_max_deg"] = (std::isfinite(reach.hi) ? reach.hi - h : alpha_max) / kDeg;
      pred.diagnostics["at_fold"] = at_fold ? 1.0 : 0.0;
      // How close the answer came to a posture without a plan (a fold): a minimum within a
      // degree or so of one moves with the continuation's path.
      if (!unplanned.empty()) {
        double nearest = std::numeric_limits<double>::infinity();
        for (double a : unplanned) nearest = std::min(nearest, std::abs(a - m.x));
        pred.diagnostics["alpha_to_fold_deg"] = nearest / kDeg;
      }
      if (at_fold) {
        pred.status = PredictionStatus::kWarning;
        std::ostringstream os;
        os << "the least-variance posture found, alpha = " << m.x / kDeg << " deg, lies against postures whose plans "
           << "along their own movements cannot be made (a fold of those plans): not a minimum";
        pred.reason = (pred.reason.empty() ? "" : pred.reason + "; ") + os.str();
      }
    }
    // Its own trials ([trials]): the plan's commands with their signal-dependent noise on the
    // linear plant the plan was made on (with "mean" the plant linearised along the plan's
    // movement), so their variance is the plan's; trial k draws from trial_seed(k).
    if (request.trials && request.trials->count > 0) {
      auto trials = std::make_shared<TrialSet>();
      for (int n = 0; n < request.trials->count; ++n) {
        RandomStream g(request.trials->trial_seed(n));
        Trial trial;
        Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
        for (int t = 0; t < T; ++t) {
          trial.t.push_back(t * o_.dt_s);
          trial.q.push_back(plant.linear.posture + x.head<3>());
          if (t + 1 == T) break;
          Eigen::Vector3d u = plan.u.col(t);
          for (int j = 0; j < 3; ++j) u[j] += o_.c_sdn * std::abs(u[j]) * g.normal();
          if (iterative) {
            const auto s = static_cast<std::size_t>(t);
            x = last.A[s] * x + last.B[s] * u + last.c[s];
          } else {
            x = plant.A * x + plant.B * u;
          }
        }
        trials->push_back(std::move(trial));
      }
      pred.trials = std::move(trials);
    }
    if (request.movement) pred.movement = std::make_shared<PredictedMovement>(plant_movement(plant, plan.mean));
    return pred;
  }

 private:
  MinimumVarianceOptions o_;
};

}  // namespace

HypothesisInfo minimum_variance_hypothesis() {
  return declared_hypothesis<MinimumVarianceOptions>(
    "minimum_variance",
    "least endpoint pointing variance under signal-dependent noise among the postures that point at the target (Harris & Wolpert 1998)",
    MinimumVarianceOptions{},
    [](const MinimumVarianceOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<MinimumVarianceHypothesis>(o); },
    [](const MinimumVarianceOptions&) { return HypothesisTraits{false, MovementPath::kFree}; });
}

}  // namespace wristlab
