/// \file minimum_variance.cpp
/// Minimum endpoint variance (Harris & Wolpert 1998): the wrist linearised at the start posture
/// (or, with linearization = "mean", the nonlinear wrist re-linearised along the movement of each
/// plan's mean command until its final posture converges), driven through a first-order torque
/// filter by a command with signal-dependent noise (sd c_sdn |u_j|), moves in duration_s and holds for hold_s; among the final postures that point
/// at the target (the pointing curve of Eq. 3-7/3-8, parameterised by alpha) the hypothesis picks
/// the one whose minimum-variance plan (numerics/minimum_variance.hpp, the full rest state held
/// over the hold) leaves the least variance of the two screen coordinates at the end (through the
/// screen Jacobian at the final posture). docs/hypotheses.md.

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/anderson_mixing.hpp"
#include "wristlab/numerics/minimum_variance.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/static_posture.hpp"
#include "wristlab/study/stochastic_plant.hpp"
#include "wristlab/study/trials.hpp"
#include "wristlab/numerics/random.hpp"

namespace wristlab {
namespace {

/// Where the plant of the plan is linearised.
enum class VarianceLinearization {
  kStart,  ///< at the start posture once
  kMean,   ///< along the nonlinear movement of the mean command, until it converges
};
constexpr std::array<Spelling<VarianceLinearization>, 2> option_spellings(VarianceLinearization) {
  return {{{VarianceLinearization::kStart, "start", "the plant linearised at the start posture once"},
           {VarianceLinearization::kMean, "mean",
            "the nonlinear plant re-linearised along the movement of the mean command until its final posture converges"}}};
}

struct MinimumVarianceOptions {
  double duration_s = 0.5;      ///< movement time [s]; Section 3.2.2
  double hold_s = 0.1;          ///< hold after the movement [s]
  double dt_s = 0.01;           ///< time step of the discrete plant [s]
  double tau_muscle_s = 0.04;   ///< torque filter time constant [s]
  double c_sdn = 0.1;           ///< signal-dependent noise: sd = c_sdn |u_j|
  VarianceLinearization linearization = VarianceLinearization::kStart;
  double linearization_tolerance_deg = 1e-3;  ///< final posture change that ends re-linearisation [deg]
  double command_tolerance = 1e-3;            ///< relative change of the plan's commands that ends it too
  int max_linearizations = 20;                ///< re-linearisations at most per plan
  int anderson_memory = 2;                    ///< iterates Anderson mixing of the commands uses (0: none)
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
    f("linearization_tolerance_deg", linearization_tolerance_deg, Range{1e-12, 10.0}, "deg",
      "largest change of the final posture of the mean command's nonlinear movement that ends the re-linearisation");
    f("command_tolerance", command_tolerance, Range{1e-12, 1.0}, "",
      "largest relative change |u_plan - u_nominal| / |u_plan| of the plan's commands that ends the re-linearisation too "
      "(the endpoint variance the search compares is that of a plan converged to about this)");
    f("max_linearizations", max_linearizations, Range{1, 1000}, "", "re-linearisations at most per plan (a warning when reached)");
    f("anderson_memory", anderson_memory, Range{0, 20}, "",
      "with linearization = \"mean\": past iterates whose residuals Anderson mixing of the plan's commands uses (0: the plain iteration)");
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

// A plan on the nonlinear plant linearised along the movement of its mean command, with the
// time-varying plant it was made on.
struct LinearizedPlan {
  MinimumVarianceResult plan;
  std::vector<Eigen::MatrixXd> A, B;
  std::vector<Eigen::VectorXd> c;
  int linearizations = 0;
  bool settled = false;
};

// The plant linearised along the nominal (x[t], u[t]) for the moving steps and at the goal's rest
// (x_goal, u_goal) for the steps of the hold, where the plan keeps the state at the goal: then
// x_goal is an equilibrium of the linearised plant to rounding, as the constraints need.
void linearize_plan(const DynamicsModel& model, const WristPlant& plant, const std::vector<WristState>& x,
                    const std::vector<Eigen::Vector3d>& u, const WristState& x_goal, int first_held, LinearizedPlan& lp) {
  const std::size_t steps = u.size();
  lp.A.resize(steps);
  lp.B.resize(steps);
  lp.c.resize(steps);
  for (std::size_t t = 0; t < steps; ++t) {
    const bool held = static_cast<int>(t) >= first_held;
    const WristState xbar = held ? x_goal : x[t];
    const Eigen::Vector3d ubar = held ? Eigen::Vector3d(x_goal.tail<3>()) : u[t];
    const WristStep step = wrist_step_linearized(model, plant, xbar, ubar);
    lp.A[t] = step.A;
    lp.B[t] = step.B;
    lp.c[t] = step.next - step.A * xbar - step.B * ubar;
  }
}

// The plan to rest at q on the nonlinear plant linearised along the movement of its mean
// command, iterated until that movement's final posture changes by less than tolerance_rad and
// the plan's commands differ from those it was made along by less than command_tolerance: the
// commands of each plan, extrapolated by Anderson mixing over the last iterates, give the next
// nominal movement (their open loop on the nonlinear plant). `warm` (the commands of a plan to a
// nearby posture, or empty) is the first nominal; empty starts at rest.
LinearizedPlan plan_along_mean(const DynamicsModel& model, const WristPlant& plant, const Eigen::Vector3d& q, double k,
                               int T, int hold, double tolerance_rad, double command_tolerance, int max_linearizations,
                               int anderson_memory, const Eigen::MatrixXd& warm) {
  const WristState x_goal = nonlinear_rest_state(model, plant, q);
  const auto steps = static_cast<std::size_t>(T - 1);
  std::vector<WristState> x(static_cast<std::size_t>(T), WristState::Zero());
  std::vector<Eigen::Vector3d> u(steps, Eigen::Vector3d::Zero());
  Eigen::VectorXd commands = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(steps));
  auto roll_out = [&](const Eigen::VectorXd& v) {
    for (std::size_t t = 0; t < steps; ++t) {
      u[t] = v.segment<3>(3 * static_cast<Eigen::Index>(t));
      x[t + 1] = wrist_step(model, plant, x[t], u[t]);
    }
    if (!x.back().allFinite() || x.back().head<3>().cwiseAbs().maxCoeff() > 10.0)
      throw NumericalError("the movement of the mean command on the nonlinear plant diverges");
  };
  if (warm.size() == commands.size()) {
    commands = Eigen::Map<const Eigen::VectorXd>(warm.data(), warm.size());
    roll_out(commands);
  }
  LinearizedPlan lp;
  AndersonMixing anderson(anderson_memory, 0.5);
  Eigen::Vector3d last_final = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(9);
  for (;;) {
    linearize_plan(model, plant, x, u, x_goal, T - hold, lp);
    lp.plan = minimum_variance(lp.A, lp.B, lp.c, k, x0, Eigen::VectorXd(x_goal), T, hold);
    ++lp.linearizations;
    // The plan's mean final posture on the plant it was made on: its goal's, as the constraints
    // hold it. Convergence is read on the nonlinear movement of the plan's commands.
    const Eigen::VectorXd planned = Eigen::Map<const Eigen::VectorXd>(lp.plan.u.data(), lp.plan.u.size());
    // The fixed-point residual: the plan against the commands whose movement it was made along.
    const double command_change = (planned - commands).norm() / std::max(planned.norm(), 1e-300);
    roll_out(planned);
    const Eigen::Vector3d final = x.back().head<3>();
    lp.settled = (final - last_final).cwiseAbs().maxCoeff() <= tolerance_rad && command_change <= command_tolerance;
    if (lp.settled || lp.linearizations >= max_linearizations) break;
    last_final = final;
    commands = anderson.next(commands, planned);
    roll_out(commands);
  }
  return lp;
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
    // Per plan of the last search: re-linearisations, and whether they converged.
    int plans = 0, total_linearizations = 0, unsettled = 0, diverged = 0;
    LinearizedPlan last;
    Eigen::MatrixXd warm;
    // The plan to rest at q: on the start-linearised plant, or (iterative) on the nonlinear plant
    // linearised along the movement of its mean command.
    auto plan_to = [&](const Eigen::Vector3d& q) {
      if (!iterative) return minimum_variance(A, B, k, x0, Eigen::VectorXd(rest_state(plant, q)), T, hold);
      last = plan_along_mean(model, plant, q, k, T, hold, o_.linearization_tolerance_deg * kDeg, o_.command_tolerance,
                             o_.max_linearizations, o_.anderson_memory, warm);
      warm = last.plan.u;  // the next posture of the search is near: its plan starts from this one
      ++plans;
      total_linearizations += last.linearizations;
      unsettled += !last.settled;
      return last.plan;
    };
    auto endpoint_variance = [&](const Eigen::Vector3d& q, const MinimumVarianceResult& r) {
      const Eigen::Matrix<double, 2, 3> S = screen_jacobian(q);
      return (S * r.covariance.back().topLeftCorner<3, 3>() * S.transpose()).trace();
    };
    const ScalarFunction f = [&](double alpha) {
      const auto q = pointing_curve_posture(alpha, target);
      if (!q) return std::numeric_limits<double>::infinity();
      if (!iterative) return endpoint_variance(*q, plan_to(*q));
      // A posture whose re-linearised plan fails counts as unreachable, like one off the
      // pointing curve: its mean command's movement diverges, or the linearisation along a
      // movement that large leaves the rest state not quite holdable (both seen at PS beyond
      // ~60 deg, far from the least-variance postures).
      try {
        return endpoint_variance(*q, plan_to(*q));
      } catch (const NumericalError&) {
        ++diverged;
        return std::numeric_limits<double>::infinity();
      } catch (const InputError&) {
        ++diverged;
        return std::numeric_limits<double>::infinity();
      }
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
    MinimumVarianceResult plan;
    try {
      plan = plan_to(*q);
    } catch (const std::exception& e) {  // NumericalError or InputError of a re-linearised plan
      pred.status = PredictionStatus::kFailed;
      pred.reason = std::string("minimum-variance plan: ") + e.what();
      return pred;
    }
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
      // `last` is now the final plan's linearisation (plan_to(*q) above).
      pred.diagnostics["linearizations"] = last.linearizations;
      pred.diagnostics["mean_linearizations_per_plan"] = static_cast<double>(total_linearizations) / plans;
      if (!last.settled) {
        pred.status = PredictionStatus::kWarning;
        pred.reason = (pred.reason.empty() ? "" : pred.reason + "; ") + "the plan (its final posture and commands) did not converge in max_linearizations = " +
                      std::to_string(o_.max_linearizations);
      }
      pred.diagnostics["unsettled_plans"] = unsettled;
      pred.diagnostics["failed_plans"] = diverged;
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
