/// \file minimum_variance.cpp
/// Minimum endpoint variance (Harris & Wolpert 1998): the wrist linearised at the start posture,
/// driven through a first-order torque filter by a command with signal-dependent noise
/// (sd c_sdn |u_j|), moves in duration_s and holds for hold_s; among the final postures that point
/// at the target (the pointing curve of Eq. 3-7/3-8, parameterised by alpha) the hypothesis picks
/// the one whose minimum-variance plan (numerics/minimum_variance.hpp, the full rest state held
/// over the hold) leaves the least variance of the two screen coordinates at the end (through the
/// screen Jacobian at the final posture). docs/hypotheses.md.

#include <cmath>
#include <memory>
#include <sstream>

#include "wristlab/common/units.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/minimum_variance.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/static_posture.hpp"
#include "wristlab/study/stochastic_plant.hpp"
#include "wristlab/study/trials.hpp"
#include "wristlab/numerics/random.hpp"

namespace wristlab {
namespace {

struct MinimumVarianceOptions {
  double duration_s = 0.5;      ///< movement time [s]; Section 3.2.2
  double hold_s = 0.1;          ///< hold after the movement [s]
  double dt_s = 0.01;           ///< time step of the discrete plant [s]
  double tau_muscle_s = 0.04;   ///< torque filter time constant [s]
  double c_sdn = 0.1;           ///< signal-dependent noise: sd = c_sdn |u_j|
  PsScanOptions scan = default_scan();

  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", duration_s, Range{0.05, 10.0}, "s", "movement time (Section 3.2.2: 0.5 s)");
    f("hold_s", hold_s, Range{0.0, 10.0}, "s", "hold after the movement, over which the rest state is held (0: the last point only)");
    f("dt_s", dt_s, Range{1e-4, 0.1}, "s", "time step of the discrete plant");
    f("tau_muscle_s", tau_muscle_s, Range{1e-3, 1.0}, "s", "time constant of the first-order torque filter");
    f("c_sdn", c_sdn, Range{1e-6, 10.0}, "",
      "signal-dependent noise, sd = c_sdn |u_j| per joint (the plan does not depend on it; the variance scales as its square)");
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
    // The endpoint's pointing variance of the plan to the posture at alpha on the pointing curve.
    auto plan_to = [&](const Eigen::Vector3d& q) {
      return minimum_variance(A, B, k, x0, Eigen::VectorXd(rest_state(plant, q)), T, hold);
    };
    auto endpoint_variance = [&](const Eigen::Vector3d& q, const MinimumVarianceResult& r) {
      const Eigen::Matrix<double, 2, 3> S = screen_jacobian(q);
      return (S * r.covariance.back().topLeftCorner<3, 3>() * S.transpose()).trace();
    };
    const ScalarFunction f = [&](double alpha) {
      const auto q = pointing_curve_posture(alpha, target);
      if (!q) return std::numeric_limits<double>::infinity();
      return endpoint_variance(*q, plan_to(*q));
    };
    ScanOptions scan;
    scan.scan_points = o_.scan.scan_points;
    scan.x_tolerance = o_.scan.alpha_tolerance_deg * kDeg;
    const ScalarMinimum m = minimize_scalar_global(f, o_.scan.alpha_min_deg * kDeg, o_.scan.alpha_max_deg * kDeg, scan);
    const auto q = pointing_curve_posture(m.x, target);
    pred.solver = m.summary;
    if (m.summary.status == SolverStatus::kFailed || !q) {
      pred.status = PredictionStatus::kFailed;
      pred.reason = "minimum-variance search over alpha: " + m.summary.message;
      return pred;
    }
    const MinimumVarianceResult plan = plan_to(*q);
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
    // Its own trials ([trials]): the plan's commands with their signal-dependent noise on the
    // linear plant (so their variance is the plan's), trial k drawing from trial_seed(k).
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
          x = plant.A * x + plant.B * u;
        }
        trials->push_back(std::move(trial));
      }
      pred.trials = std::move(trials);
    }
    if (request.movement) {
      auto mv = std::make_shared<PredictedMovement>();
      mv->path = MovementPath::kFree;
      for (int t = 0; t < T; ++t) {
        mv->t.push_back(t * o_.dt_s);
        mv->q.push_back(plant.linear.posture + plan.mean.col(t).head<3>());
        mv->qd.push_back(plan.mean.col(t).segment<3>(3));
        mv->tau.push_back(plant.linear.holding_torque + plan.mean.col(t).tail<3>());
      }
      pred.movement = std::move(mv);
    }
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
