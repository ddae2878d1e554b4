/// \file optimal_feedback.cpp
/// Optimal feedback control with signal-dependent noise (Todorov & Jordan 2002; Todorov 2005):
/// the wrist plant of study/stochastic_plant.hpp with delayed, noisy feedback of the joint angles
/// and velocities (the delay by state augmentation), internal estimation noise, and the expected
/// cost of the pointing error during the hold (the screen coordinates against the target's,
/// through the screen Jacobian) plus effort_weight * sum |u|^2; the final posture is not
/// prescribed. Solved by numerics/kalman_lqg.hpp; by default by iterative LQG (Todorov & Li
/// 2005): the nonlinear plant and the exact pointing re-linearised along the mean movement until
/// the mean final posture converges; linearization = "start" linearises both at the start
/// posture once. Delta-PS is the mean final PS; the closed-loop trials run on the nonlinear wrist
/// (or, with trial_plant = "linearized", on the plant of the last linearisation).
/// docs/hypotheses.md.

#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "wristlab/common/units.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/anderson_mixing.hpp"
#include "wristlab/numerics/kalman_lqg.hpp"
#include "wristlab/numerics/random.hpp"
#include "wristlab/study/static_posture.hpp"
#include "wristlab/study/stochastic_plant.hpp"
#include "wristlab/study/trials.hpp"

namespace wristlab {
namespace {

/// Where the plant and the pointing error of the cost are linearised.
enum class FeedbackLinearization {
  kMean,   ///< along the mean movement, until it converges (iterative LQG)
  kStart,  ///< at the start posture once
};
constexpr std::array<Spelling<FeedbackLinearization>, 2> option_spellings(FeedbackLinearization) {
  return {{{FeedbackLinearization::kMean, "mean",
            "the nonlinear plant and the exact pointing re-linearised along the mean movement until it converges (iterative LQG)"},
           {FeedbackLinearization::kStart, "start", "the plant and the pointing linearised at the start posture once"}}};
}

/// The plant the closed-loop trials run on.
enum class TrialPlant {
  kNonlinear,   ///< the nonlinear wrist (wrist_step), the controller and filter as designed
  kLinearized,  ///< the plant of the last linearisation (kalman_lqg's own Monte Carlo)
};
constexpr std::array<Spelling<TrialPlant>, 2> option_spellings(TrialPlant) {
  return {{{TrialPlant::kNonlinear, "nonlinear",
            "the nonlinear wrist, its command with the signal-dependent noise, under the controller and the filter of the last linearisation"},
           {TrialPlant::kLinearized, "linearized", "the linear plant of the last linearisation (kalman_lqg's Monte Carlo)"}}};
}

struct OptimalFeedbackOptions {
  double duration_s = 0.5;            ///< movement time [s]; Section 3.2.2
  double hold_s = 0.1;                ///< hold after the movement, where the pointing error costs [s]
  double dt_s = 0.025;                ///< time step [s]; 2 steps of delay
  double tau_muscle_s = 0.04;         ///< torque filter time constant [s]
  double feedback_delay_s = 0.05;     ///< sensory delay [s], a whole number of steps
  double c_sdn = 0.1;                 ///< signal-dependent noise, sd c_sdn |u_j|
  double sigma_sensory = 0.005;       ///< sensory noise of the joint angles [rad]
  double sigma_sensory_velocity = 0.05;  ///< sensory noise of the joint velocities [rad/s]
  double sigma_internal = 0.0;        ///< internal (estimation) noise per state of the estimate
  double effort_weight = 1e-4;        ///< weight of sum |u|^2 [1/(N m)^2]
  FeedbackLinearization linearization = FeedbackLinearization::kMean;
  double linearization_tolerance_deg = 1e-3;  ///< mean final posture change that ends re-linearisation [deg]
  int max_linearizations = 20;        ///< re-linearisations at most
  double lqg_tolerance = 1e-7;        ///< relative cost change that ends kalman_lqg's iteration
  int lqg_max_iterations = 200;       ///< kalman_lqg's passes at most
  int lqg_passes_while_moving = 1;    ///< kalman_lqg's passes per re-linearisation before the mean settles
  int anderson_memory = 2;            ///< iterates that Anderson mixing of the nominal commands uses (0: none)
  TrialPlant trial_plant = TrialPlant::kNonlinear;

  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", duration_s, Range{0.05, 10.0}, "s", "movement time (Section 3.2.2: 0.5 s)");
    f("hold_s", hold_s, Range{0.0, 10.0}, "s", "hold after the movement over which the pointing error costs (0: the last point only)");
    f("dt_s", dt_s, Range{1e-3, 0.1}, "s", "time step of the discrete plant and controller");
    f("tau_muscle_s", tau_muscle_s, Range{1e-3, 1.0}, "s", "time constant of the first-order torque filter");
    f("feedback_delay_s", feedback_delay_s, Range{0.0, 0.5}, "s", "sensory delay, rounded to whole steps dt_s");
    f("c_sdn", c_sdn, Range{0.0, 10.0}, "", "signal-dependent noise of the command, sd = c_sdn |u_j| per joint");
    f("sigma_sensory", sigma_sensory, Range{0.0, 1.0}, "rad", "sensory noise (sd) of each joint angle");
    f("sigma_sensory_velocity", sigma_sensory_velocity, Range{0.0, 100.0}, "rad/s", "sensory noise (sd) of each joint velocity");
    f("sigma_internal", sigma_internal, Range{0.0, 1.0}, "", "internal noise (sd) added to each joint angle and velocity of the estimate per step");
    f("effort_weight", effort_weight, Range{1e-12, 1e6}, "1/(N m)^2", "weight of the summed squared commands against the mean squared pointing error of the hold");
    f("linearization", linearization, "where the plant and the pointing error are linearised");
    f("linearization_tolerance_deg", linearization_tolerance_deg, Range{1e-12, 10.0}, "deg",
      "largest change of the mean final posture that ends the re-linearisation");
    f("max_linearizations", max_linearizations, Range{1, 1000}, "", "re-linearisations at most (a warning when reached)");
    f("lqg_tolerance", lqg_tolerance, Range{0.0, 1.0}, "", "relative change of the expected cost that ends the controller-filter iteration");
    f("lqg_max_iterations", lqg_max_iterations, Range{1, 100000}, "", "controller-filter passes at most (a warning when reached)");
    f("anderson_memory", anderson_memory, Range{0, 20}, "",
      "with linearization = \"mean\": past iterates whose residuals Anderson mixing of the nominal commands uses (0: the plain iteration)");
    f("lqg_passes_while_moving", lqg_passes_while_moving, Range{1, 100000}, "",
      "with linearization = \"mean\": controller-filter passes per re-linearisation (warm-started from the last controller) "
      "while the mean movement still changes; once it settles, the last linearisation is solved to lqg_tolerance");
    f("trial_plant", trial_plant, "the plant the closed-loop trials ([trials]) run on");
  }
  std::string validate() const {
    if (steps(duration_s) < 2) return "duration_s must be at least 2 time steps dt_s";
    return "";
  }
  int steps(double s) const { return static_cast<int>(std::lround(s / dt_s)); }
};

// The augmented problem: the plant (9), a constant 1 (the pointing error's offset) and the
// delayed observations (6 per step of delay).
struct FeedbackProblem {
  Eigen::MatrixXd A, B, C0, H, D0, E0, R, S1;
  std::vector<Eigen::MatrixXd> C, D, Q;
  Eigen::VectorXd X1;
  int T = 0, hold = 0;
};

constexpr Eigen::Index kConstant = 9;

FeedbackProblem feedback_problem(const WristPlant& plant, const OptimalFeedbackOptions& o) {
  FeedbackProblem p;
  const int delay = o.steps(o.feedback_delay_s);
  const Eigen::Index nx = 10 + 6 * delay;
  p.T = o.steps(o.duration_s) + o.steps(o.hold_s) + 1;
  p.hold = o.steps(o.hold_s) + 1;
  p.A = Eigen::MatrixXd::Zero(nx, nx);
  p.A.topLeftCorner(9, 9) = plant.A;
  p.A(kConstant, kConstant) = 1.0;
  for (int i = 0; i < delay; ++i) {
    const Eigen::Index row = 10 + 6 * i;
    if (i == 0) p.A.block(row, 0, 6, 6).setIdentity();  // z_1 <- (dq, dq') now
    else p.A.block(row, row - 6, 6, 6).setIdentity();    // z_{i+1} <- z_i
  }
  p.B = Eigen::MatrixXd::Zero(nx, 3);
  p.B.topRows(9) = plant.B;
  for (int j = 0; j < 3; ++j) {
    Eigen::MatrixXd Cj = Eigen::MatrixXd::Zero(nx, 3);
    Cj.col(j) = o.c_sdn * p.B.col(j);
    if (o.c_sdn > 0.0) p.C.push_back(Cj);
  }
  p.C0 = Eigen::MatrixXd::Zero(nx, nx);
  p.H = Eigen::MatrixXd::Zero(6, nx);
  p.H.block(0, delay == 0 ? 0 : 10 + 6 * (delay - 1), 6, 6).setIdentity();
  p.D0 = Eigen::MatrixXd::Zero(6, 6);
  p.D0.diagonal() << Eigen::Vector3d::Constant(o.sigma_sensory), Eigen::Vector3d::Constant(o.sigma_sensory_velocity);
  p.E0 = Eigen::MatrixXd::Zero(nx, nx);
  p.E0.diagonal().head(6).setConstant(o.sigma_internal);
  p.R = o.effort_weight * Eigen::MatrixXd::Identity(3, 3);
  p.X1 = Eigen::VectorXd::Zero(nx);
  p.X1[kConstant] = 1.0;
  p.S1 = Eigen::MatrixXd::Zero(nx, nx);
  p.Q.assign(static_cast<std::size_t>(p.T), Eigen::MatrixXd::Zero(nx, nx));
  return p;
}

// The hold's cost, the mean squared pointing error, linearised at the postures qbar[t] of the
// held points: e = s(qbar) + S(qbar) (q - qbar) - s*, written G x with the constant state.
void set_pointing_cost(FeedbackProblem& p, const WristPlant& plant, const std::vector<Eigen::Vector3d>& qbar,
                       const Target& target) {
  for (int h = 0; h < p.hold; ++h) {
    const Eigen::Vector3d& q = qbar[static_cast<std::size_t>(h)];
    const Eigen::Matrix<double, 2, 3> S = screen_jacobian(q);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, p.A.rows());
    G.leftCols(3) = S;
    G.col(kConstant) = screen_coordinates(q) - S * (q - plant.linear.posture) - target.screen;
    p.Q[static_cast<std::size_t>(p.T - p.hold + h)] = G.transpose() * G / static_cast<double>(p.hold);
  }
}

// A nominal movement of the augmented problem: the states (nx x T) and the commands (3 x T-1).
struct FeedbackNominal {
  Eigen::MatrixXd x, u;
};

// The time-varying affine plant along the nominal: x_{t+1} = F(xbar_t, ubar_t) + A_t (x_t - xbar_t)
// + B_t (u_t - ubar_t) of the nonlinear plant (study/stochastic_plant.hpp's wrist_step), the
// offset F - A_t xbar_t - B_t ubar_t in the column of the constant state, the delay chain as in
// the time-invariant problem; the signal-dependent noise c_sdn B_t e_j e_j' on the whole command.
struct FeedbackDynamics {
  std::vector<Eigen::MatrixXd> A, B;
  std::vector<std::vector<Eigen::MatrixXd>> C;
};

void linearize_along(const FeedbackProblem& p, const DynamicsModel& model, const WristPlant& plant,
                     const FeedbackNominal& nominal, double c_sdn, FeedbackDynamics& d) {
  const auto steps = static_cast<std::size_t>(p.T - 1);
  d.A.assign(steps, p.A);
  d.B.assign(steps, p.B);
  d.C.assign(c_sdn > 0.0 ? steps : 0, {});
  for (std::size_t k = 0; k < steps; ++k) {
    const auto t = static_cast<Eigen::Index>(k);
    const WristState xbar = nominal.x.col(t).head<9>();
    const Eigen::Vector3d ubar = nominal.u.col(t);
    const WristStep step = wrist_step_linearized(model, plant, xbar, ubar);
    d.A[k].topLeftCorner(9, 9) = step.A;
    d.A[k].block(0, kConstant, 9, 1) = step.next - step.A * xbar - step.B * ubar;
    d.B[k].topRows(9) = step.B;
    if (c_sdn > 0.0) {
      d.C[k].assign(3, Eigen::MatrixXd::Zero(p.A.rows(), 3));
      for (Eigen::Index j = 0; j < 3; ++j) d.C[k][static_cast<std::size_t>(j)].col(j) = c_sdn * d.B[k].col(j);
    }
  }
}

// The deterministic closed loop of the controller L on the nonlinear plant (no noise, the state
// known): u_t = ubar_t + alpha (-L_t xbar_t - ubar_t) - L_t (x_t - xbar_t) about the previous
// nominal (alpha = 1: u_t = -L_t x_t), the delay chain and the constant state as in p.A.
FeedbackNominal closed_loop(const FeedbackProblem& p, const DynamicsModel& model, const WristPlant& plant,
                            const std::vector<Eigen::MatrixXd>& L, const FeedbackNominal& previous, double alpha) {
  FeedbackNominal n;
  n.x.resize(p.A.rows(), p.T);
  n.u.resize(3, p.T - 1);
  n.x.col(0) = p.X1;
  for (Eigen::Index t = 0; t + 1 < p.T; ++t) {
    const Eigen::MatrixXd& Lt = L[static_cast<std::size_t>(t)];
    const Eigen::Vector3d feedforward = -Lt * previous.x.col(t);
    const Eigen::Vector3d u = previous.u.col(t) + alpha * (feedforward - previous.u.col(t)) -
                              Lt * (n.x.col(t) - previous.x.col(t));
    n.u.col(t) = u;
    n.x.col(t + 1) = p.A * n.x.col(t);
    n.x.col(t + 1).head<9>() = wrist_step(model, plant, n.x.col(t).head<9>(), u);
  }
  return n;
}

// A nominal that stays finite and within the joints' range, |q - q0| <= pi.
bool bounded_nominal(const FeedbackNominal& n) {
  return n.x.allFinite() && n.u.allFinite() && n.x.topRows(3).cwiseAbs().maxCoeff() <= std::numbers::pi;
}

Eigen::VectorXd flat(const Eigen::MatrixXd& u) { return Eigen::Map<const Eigen::VectorXd>(u.data(), u.size()); }

// The commands' open loop on the nonlinear plant from X1 (the delay chain and the constant state
// as in p.A).
FeedbackNominal open_loop(const FeedbackProblem& p, const DynamicsModel& model, const WristPlant& plant,
                          const Eigen::VectorXd& commands) {
  FeedbackNominal n;
  n.u = Eigen::Map<const Eigen::MatrixXd>(commands.data(), 3, p.T - 1);
  n.x.resize(p.A.rows(), p.T);
  n.x.col(0) = p.X1;
  for (Eigen::Index t = 0; t + 1 < p.T; ++t) {
    n.x.col(t + 1) = p.A * n.x.col(t);
    n.x.col(t + 1).head<9>() = wrist_step(model, plant, n.x.col(t).head<9>(), n.u.col(t));
  }
  return n;
}

// One closed-loop trial on the nonlinear plant: the command u_t = -L_t xhat_t with its
// signal-dependent noise, u_j (1 + c_sdn eps_j), drives wrist_step (the delay chain and the
// constant state as in p.A); the observation and the estimator are those of the design
// (xhat_{t+1} = A_t xhat_t + B_t u_t + K_t (y_t - H xhat_t) + E0 eta_t on the plant of the last
// linearisation). The normals are drawn in kalman_lqg's order (the initial state's, then per step
// the control noise, the sensory, the process and the estimator's), so with the same seed a
// trial sees the same noise as kalman_lqg's trial on the linearised plant.
struct FeedbackTrial {
  Eigen::MatrixXd x;  ///< the augmented states, nx x T
  double cost = 0.0;  ///< sum x'Q x + u'R u, as kalman_lqg's simulated cost
};

FeedbackTrial nonlinear_trial(const FeedbackProblem& p, const FeedbackDynamics& dyn, bool varying,
                              const DynamicsModel& model, const WristPlant& plant, const KalmanLqgResult& r,
                              double c_sdn, std::uint64_t seed) {
  RandomStream g(seed);
  const Eigen::Index nx = p.A.rows(), ny = p.H.rows();
  auto normals = [&g](Eigen::Index m) {
    Eigen::VectorXd v(m);
    for (Eigen::Index i = 0; i < m; ++i) v[i] = g.normal();
    return v;
  };
  FeedbackTrial trial;
  trial.x.resize(nx, p.T);
  Eigen::VectorXd x = p.X1;
  normals(nx);  // the initial state's draws (S1 = 0)
  Eigen::VectorXd xhat = p.X1;
  for (Eigen::Index t = 0; t + 1 < p.T; ++t) {
    const auto k = static_cast<std::size_t>(t);
    const Eigen::MatrixXd& A = varying ? dyn.A[k] : p.A;
    const Eigen::MatrixXd& B = varying ? dyn.B[k] : p.B;
    trial.x.col(t) = x;
    const Eigen::Vector3d u = -r.L[k] * xhat;
    trial.cost += x.dot(p.Q[k] * x) + u.dot(p.R * u);
    Eigen::Vector3d noisy = u;
    if (!p.C.empty())
      for (Eigen::Index j = 0; j < 3; ++j) noisy[j] += c_sdn * u[j] * g.normal();
    const Eigen::VectorXd y = p.H * x + p.D0 * normals(ny);
    normals(nx);  // the process noise's draws (C0 = 0)
    xhat = A * xhat + B * u + r.K[k] * (y - p.H * xhat) + p.E0 * normals(nx);
    Eigen::VectorXd next = p.A * x;
    next.head<9>() = wrist_step(model, plant, x.head<9>(), noisy);
    x = std::move(next);
  }
  trial.x.col(p.T - 1) = x;
  trial.cost += x.dot(p.Q.back() * x);
  return trial;
}

class OptimalFeedback final : public Hypothesis {
 public:
  explicit OptimalFeedback(const OptimalFeedbackOptions& o) : o_(o) {}

  Prediction predict(const Parameters& params, const Target& target, const PredictionRequest& request) const override {
    Prediction pred;
    const DynamicsModel model(params);
    const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), o_.dt_s, o_.tau_muscle_s);
    FeedbackProblem p = feedback_problem(plant, o_);
    const bool iterative = o_.linearization == FeedbackLinearization::kMean;
    std::vector<Eigen::Vector3d> qbar(static_cast<std::size_t>(p.hold), plant.linear.posture);
    // The iteration's first pointing linearisation: at the posture without PS that points at the
    // target (Eqs. 3-7/3-8 at alpha = 0), near where the movement ends; "start" keeps q0.
    if (iterative)
      if (const auto q_guess = pointing_curve_posture(0.0, target)) qbar.assign(qbar.size(), *q_guess);
    KalmanLqgOptions lo;
    lo.tolerance = o_.lqg_tolerance;
    lo.max_iterations = o_.lqg_max_iterations;
    KalmanLqgResult r;
    FeedbackDynamics dyn;
    // The first nominal: at rest at the start posture, no command.
    FeedbackNominal nominal;
    nominal.x = p.X1.replicate(1, p.T);
    nominal.u = Eigen::MatrixXd::Zero(3, p.T - 1);
    int linearizations = 0, lqg_iterations = 0, line_search_steps = 0;
    bool settled = !iterative;
    Eigen::Vector3d last_final = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    auto solve = [&](const KalmanLqgOptions& opts) {
      if (iterative) return kalman_lqg(dyn.A, dyn.B, dyn.C, p.C0, p.H, p.D, p.D0, p.E0, p.Q, p.R, p.X1, p.S1, opts);
      return kalman_lqg(p.A, p.B, p.C, p.C0, p.H, p.D, p.D0, p.E0, p.Q, p.R, p.X1, p.S1, opts);
    };
    // While the nominal still moves, each linearisation gets a few controller-filter passes
    // warm-started from the last controller (inexact inner solves); once the mean settles, the
    // same linearisation is solved to lqg_tolerance, and the iteration goes on with full solves
    // if that moved the mean final posture by more than the tolerance.
    bool exact = !iterative || o_.lqg_passes_while_moving >= o_.lqg_max_iterations;
    const double tolerance = o_.linearization_tolerance_deg * kDeg;
    AndersonMixing anderson(o_.anderson_memory);
    Eigen::VectorXd last_commands = flat(nominal.u);
    for (;;) {
      set_pointing_cost(p, plant, qbar, target);
      if (iterative) linearize_along(p, model, plant, nominal, o_.c_sdn, dyn);
      lo.max_iterations = exact ? o_.lqg_max_iterations : o_.lqg_passes_while_moving;
      r = solve(lo);
      lo.initial_L = r.L;  // the next solve starts from this controller
      ++linearizations;
      lqg_iterations += r.iterations;
      Eigen::Vector3d final = plant.linear.posture + r.mean.col(p.T - 1).head<3>();
      if (!iterative) break;
      settled = (final - last_final).cwiseAbs().maxCoeff() <= tolerance;
      if (settled && !exact) {
        exact = true;
        if (!r.converged) {
          lo.max_iterations = o_.lqg_max_iterations;
          const Eigen::Vector3d inexact_final = final;
          r = solve(lo);
          lo.initial_L = r.L;
          lqg_iterations += r.iterations;
          final = plant.linear.posture + r.mean.col(p.T - 1).head<3>();
          settled = (final - inexact_final).cwiseAbs().maxCoeff() <= tolerance;
        }
      }
      if (settled || linearizations >= o_.max_linearizations) break;
      last_final = final;
      // The new nominal: the controller's deterministic closed loop on the nonlinear plant, its
      // commands extrapolated by Anderson mixing over the last iterates (the plain iteration
      // converges linearly, each step ~0.3 of the last), the states the open loop of the
      // mixed commands on the nonlinear plant.
      // A closed loop that leaves the joints' range (|q| > pi) halves the step of the
      // feedforward change (a line search, Todorov & Li 2005) until it stays; a mixed nominal
      // that leaves it restarts the mixing from the closed loop's.
      double alpha = 1.0;
      FeedbackNominal next = closed_loop(p, model, plant, r.L, nominal, alpha);
      for (int halvings = 0; !bounded_nominal(next) && halvings < 20; ++halvings) {
        alpha *= 0.5;
        next = closed_loop(p, model, plant, r.L, nominal, alpha);
      }
      if (!bounded_nominal(next)) {
        pred.status = PredictionStatus::kFailed;
        pred.reason = "the closed loop on the nonlinear plant leaves the joints' range at every step size (re-linearisation " +
                      std::to_string(linearizations) + ")";
        return pred;
      }
      line_search_steps += alpha < 1.0;
      nominal = std::move(next);
      if (o_.anderson_memory > 0) {
        FeedbackNominal mixed = open_loop(p, model, plant, anderson.next(last_commands, flat(nominal.u)));
        if (bounded_nominal(mixed)) nominal = std::move(mixed);
        else anderson.reset();
      }
      last_commands = flat(nominal.u);
      for (int h = 0; h < p.hold; ++h)
        qbar[static_cast<std::size_t>(h)] = plant.linear.posture + nominal.x.col(p.T - p.hold + h).head<3>();
    }
    const Eigen::Vector3d q = plant.linear.posture + r.mean.col(p.T - 1).head<3>();
    pred.posture = q;
    pred.delta_ps = q.x();
    pred.cost = r.cost;
    pred.pointing_error = angle_between(pointing_direction(q), target.direction);
    pred.diagnostics["linearizations"] = linearizations;
    pred.diagnostics["lqg_iterations"] = lqg_iterations;
    if (iterative) pred.diagnostics["line_search_steps"] = line_search_steps;
    std::ostringstream why;
    if (!r.converged) why << "kalman_lqg reached lqg_max_iterations = " << o_.lqg_max_iterations << "; ";
    if (!settled) why << "the mean movement did not converge in max_linearizations = " << o_.max_linearizations << "; ";
    if (!why.str().empty()) {
      pred.status = PredictionStatus::kWarning;
      pred.reason = why.str().substr(0, why.str().size() - 2);
    }
    // Its own closed-loop trials ([trials]): the controller and filter of the last linearisation
    // with the hypothesis's noise on the nonlinear plant (trial_plant = "nonlinear"), or on the
    // plant of that linearisation (with "mean" the time-varying plant along the last nominal),
    // trial k drawing from the request's trial_seed(k).
    if (request.trials && request.trials->count > 0) {
      std::vector<Eigen::MatrixXd> xs;
      if (o_.trial_plant == TrialPlant::kNonlinear) {
        double cost = 0.0;
        for (int n = 0; n < request.trials->count; ++n) {
          FeedbackTrial trial = nonlinear_trial(p, dyn, iterative, model, plant, r, o_.c_sdn, request.trials->trial_seed(n));
          cost += trial.cost;
          xs.push_back(std::move(trial.x));
        }
        pred.diagnostics["trial_cost"] = cost / request.trials->count;
      } else {
        KalmanLqgOptions so = lo;
        so.simulate = request.trials->count;
        so.seed = request.trials->seed;
        KalmanLqgResult sim = solve(so);
        pred.diagnostics["trial_cost"] = sim.simulated_cost;
        xs = std::move(sim.x);
      }
      auto trials = std::make_shared<TrialSet>();
      for (const Eigen::MatrixXd& x : xs) {
        Trial trial;
        for (int t = 0; t < p.T; ++t) {
          trial.t.push_back(t * o_.dt_s);
          trial.q.push_back(plant.linear.posture + x.col(t).head<3>());
        }
        trials->push_back(std::move(trial));
      }
      pred.trials = std::move(trials);
    }
    if (request.movement) pred.movement = std::make_shared<PredictedMovement>(plant_movement(plant, r.mean));
    return pred;
  }

 private:
  OptimalFeedbackOptions o_;
};

}  // namespace

HypothesisInfo optimal_feedback_hypothesis() {
  return declared_hypothesis<OptimalFeedbackOptions>(
    "optimal_feedback",
    "optimal feedback control with signal-dependent noise, delayed noisy feedback and a pointing cost during the hold (Todorov & Jordan 2002)",
    OptimalFeedbackOptions{},
    [](const OptimalFeedbackOptions& o) -> std::unique_ptr<Hypothesis> { return std::make_unique<OptimalFeedback>(o); },
    [](const OptimalFeedbackOptions&) { return HypothesisTraits{false, MovementPath::kFree}; });
}

}  // namespace wristlab
