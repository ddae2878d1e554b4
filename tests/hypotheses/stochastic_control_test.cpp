// The stochastic optimal control hypotheses (minimum_variance, optimal_feedback): the
// deterministic limit against an LQR written here, the minimum-variance posture against a scan,
// determinism across threads, and their options refused the project's way.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <thread>

#include "test_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/study/stochastic_plant.hpp"
#include "wristlab/study/targets.hpp"
#include "wristlab/study/trials.hpp"

namespace wristlab {
namespace {

// Two formulations of the same finite-horizon LQR (kalman_lqg's passes with the filter idle, and
// the Joseph-form Riccati recursion below): rounding only, ~1e-12 rad on postures of 0.3 rad.
constexpr double kLqrPostureTol = 1e-9;

// The final posture of the deterministic LQR of optimal_feedback's plant and cost with the
// pointing linearised at the start: state (x, 1), cost of the hold (1/hold) |S dq - s*|^2 and
// effort_weight |u|^2, written here from the plant alone.
Eigen::Vector3d lqr_final_posture(const Parameters& p, const Target& target, double effort_weight) {
  const double dt = 0.025;
  const int T = 25, hold = 5;  // 0.5 s movement, 0.1 s hold, the hypothesis's default step
  const WristPlant plant = wrist_plant(DynamicsModel(p), Eigen::Vector3d::Zero(), dt, 0.04);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(10, 10), B = Eigen::MatrixXd::Zero(10, 3);
  A.topLeftCorner(9, 9) = plant.A;
  B.topRows(9) = plant.B;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, 10);
  G.leftCols(3) = screen_jacobian(Eigen::Vector3d::Zero());
  G.col(9) = screen_coordinates(Eigen::Vector3d::Zero()) - target.screen;
  const Eigen::MatrixXd Qh = G.transpose() * G / hold;
  const Eigen::MatrixXd R = effort_weight * Eigen::MatrixXd::Identity(3, 3);
  std::vector<Eigen::MatrixXd> L(T - 1);
  Eigen::MatrixXd S = Qh;
  for (int t = T - 2; t >= 0; --t) {
    L[t] = (R + B.transpose() * S * B).ldlt().solve(B.transpose() * S * A);
    const Eigen::MatrixXd Acl = A - B * L[t];
    const Eigen::MatrixXd Qt = t >= T - hold ? Qh : Eigen::MatrixXd::Zero(10, 10);
    S = Qt + L[t].transpose() * R * L[t] + Acl.transpose() * S * Acl;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(10);
  x[9] = 1.0;
  for (int t = 0; t + 1 < T; ++t) x = (A - B * L[t]) * x;
  return x.head<3>();
}

TEST(OptimalFeedback, WithoutNoiseEndsAtTheDeterministicLqrPosture) {
  const Parameters p = mean_parameters();
  const auto h = test::make_hypothesis_with("optimal_feedback",
                                            "c_sdn = 0.0\nsigma_sensory = 0.0\nsigma_sensory_velocity = 0.0\n"
                                            "sigma_internal = 0.0\nlinearization = \"start\"\n");
  for (double angle : {0.0, 75.0, 200.0}) {
    const Target t = make_target(angle, 15.0);
    const Prediction pr = h->predict(p, t);
    ASSERT_NE(pr.status, PredictionStatus::kFailed) << pr.reason;
    const Eigen::Vector3d q = lqr_final_posture(p, t, 1e-4);
    EXPECT_LT((pr.posture - q).cwiseAbs().maxCoeff(), kLqrPostureTol) << "target " << angle;
  }
}

TEST(OptimalFeedback, ReLinearisedPointsCloserThanTheStartLinearisation) {
  // The plant and the exact pointing re-linearised along the mean (iterative LQG): the mean final
  // posture misses the target by less than when both are linearised at the start (a 15 deg
  // target is outside the start linearisation's accuracy by degrees).
  const Parameters p = mean_parameters();
  const auto mean = make_hypothesis("optimal_feedback");
  const auto start = test::make_hypothesis_with("optimal_feedback", "linearization = \"start\"\n");
  const Target t = make_target(150.0, 15.0);
  const Prediction a = mean->predict(p, t), b = start->predict(p, t);
  EXPECT_EQ(a.status, PredictionStatus::kOk) << a.reason;
  EXPECT_LT(a.pointing_error, b.pointing_error);
  EXPECT_GT(a.diagnostics.at("linearizations"), 1.0);
}

// The commands behind a mean movement of the plant with time step dt_s (torque filter 0.04 s),
// from its torque: the filter's component of the step, tau_{t+1} = a tau_t + b u_t, does not
// depend on the joints (its RK4 stages see only tau and u), so a and b are read off the step.
std::vector<Eigen::Vector3d> commands_of_mean_torque(const Parameters& p, const PredictedMovement& mv, double dt_s) {
  const DynamicsModel model(p);
  const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), dt_s, 0.04);
  WristState unit_tau = WristState::Zero();
  unit_tau.tail<3>().setOnes();
  const double a = wrist_step(model, plant, unit_tau, Eigen::Vector3d::Zero())[6];
  const double b = wrist_step(model, plant, WristState::Zero(), Eigen::Vector3d::Ones())[6];
  std::vector<Eigen::Vector3d> u;
  for (std::size_t t = 0; t + 1 < mv.tau.size(); ++t) {
    const Eigen::Vector3d tau = mv.tau[t] - plant.linear.holding_torque, next = mv.tau[t + 1] - plant.linear.holding_torque;
    u.push_back((next - a * tau) / b);
  }
  return u;
}

// The largest joint-angle difference between a mean movement and its commands' movement on the
// nonlinear plant (wrist_step from rest at the start, time step dt_s).
double nonlinear_rollout_difference(const Parameters& p, const PredictedMovement& mv, double dt_s) {
  const DynamicsModel model(p);
  const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), dt_s, 0.04);
  const std::vector<Eigen::Vector3d> u = commands_of_mean_torque(p, mv, dt_s);
  WristState x = WristState::Zero();
  double worst = 0.0;
  for (std::size_t t = 0; t < mv.q.size(); ++t) {
    worst = std::max(worst, (Eigen::Vector3d(x.head<3>()) - mv.q[t]).cwiseAbs().maxCoeff());
    if (t < u.size()) x = wrist_step(model, plant, x, u[t]);
  }
  return worst;
}

// The noiseless iterative LQG's mean movement and the commands behind it.
struct NoiselessIlqg {
  std::vector<Eigen::Vector3d> q, tau;  // the reported mean: postures, filtered torques beyond q0's holding torque
  std::vector<Eigen::Vector3d> u;       // the commands
};

NoiselessIlqg noiseless_ilqg(const Parameters& p, const Target& target, double effort_weight,
                             const std::string& linearization = "mean") {
  const auto h = test::make_hypothesis_with(
    "optimal_feedback", "c_sdn = 0.0\nsigma_sensory = 0.0\nsigma_sensory_velocity = 0.0\nsigma_internal = 0.0\n"
                        "linearization_tolerance_deg = 1e-10\nmax_linearizations = 200\nlqg_tolerance = 1e-14\n"
                        "linearization = \"" + linearization + "\"\neffort_weight = " + std::to_string(effort_weight) + "\n");
  PredictionRequest rq;
  rq.movement = true;
  const Prediction pr = h->predict(p, target, rq);
  EXPECT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
  NoiselessIlqg r;
  r.q = pr.movement->q;
  r.u = commands_of_mean_torque(p, *pr.movement, 0.025);
  return r;
}

// The deterministic discrete nonlinear problem: the commands' movement on the nonlinear plant
// (wrist_step) from rest at the start, the mean squared exact pointing error over the hold's 5
// points plus effort_weight sum |u|^2.
double nonlinear_cost(const Parameters& p, const Target& target, const std::vector<Eigen::Vector3d>& u, double w,
                      std::vector<Eigen::Vector3d>* q_out = nullptr) {
  const DynamicsModel model(p);
  const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), 0.025, 0.04);
  const int hold = 5;
  const std::size_t T = u.size() + 1;
  WristState x = WristState::Zero();
  double cost = 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    if (q_out) q_out->push_back(x.head<3>());
    if (t + hold >= T) cost += (screen_coordinates(Eigen::Vector3d(x.head<3>())) - target.screen).squaredNorm() / hold;
    if (t + 1 == T) break;
    cost += w * u[t].squaredNorm();
    x = wrist_step(model, plant, x, u[t]);
  }
  return cost;
}

// |gradient| / |2 w u| of the nonlinear cost at the commands u, by central differences.
double relative_gradient(const Parameters& p, const Target& t, const std::vector<Eigen::Vector3d>& u, double w) {
  const double h = 1e-5;
  double grad_sq = 0.0, effort_sq = 0.0;
  std::vector<Eigen::Vector3d> up = u, um = u;
  for (std::size_t k = 0; k < u.size(); ++k)
    for (int j = 0; j < 3; ++j) {
      up[k][j] += h, um[k][j] -= h;
      const double g = (nonlinear_cost(p, t, up, w) - nonlinear_cost(p, t, um, w)) / (2 * h);
      up[k][j] = um[k][j] = u[k][j];
      grad_sq += g * g;
      effort_sq += 4 * w * w * u[k][j] * u[k][j];
    }
  return std::sqrt(grad_sq / effort_sq);
}

TEST(OptimalFeedback, NoiselessIterativeLqgIsAStationaryPointOfTheNonlinearProblem) {
  const Parameters p = mean_parameters();
  const double w = 1e-4;
  for (double angle : {30.0, 160.0, 290.0}) {
    const Target t = make_target(angle, 15.0);
    const NoiselessIlqg r = noiseless_ilqg(p, t, w);
    ASSERT_EQ(r.u.size(), 24u);
    // The commands' movement on the nonlinear plant is the mean the LQG reports: the last
    // re-linearisation moved the final posture by < 1e-10 deg, and the affine model's error is
    // second order in that move; the recovered commands carry rounding of a / b (~1e-14).
    std::vector<Eigen::Vector3d> q;
    nonlinear_cost(p, t, r.u, w, &q);
    double worst = 0.0;
    for (std::size_t k = 0; k < q.size(); ++k) worst = std::max(worst, (q[k] - r.q[k]).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-10) << "target " << angle;
    // The gradient of the nonlinear cost with respect to the 72 commands, by central differences
    // (h = 1e-5 N m) through the nonlinear rollout, vanishes against the effort's gradient 2 w u
    // (which the pointing's gradient cancels at a stationary point): rounding (eps |J| / h, |J| ~
    // 1e-3) is ~1e-14 a component against |2 w u| ~ 1e-4, ~1e-9 in the norm over 72, the level
    // measured (2e-9 to 4e-9); 1e-6 leaves a factor of 250 above it, while the commands of the
    // start-linearised controller leave a gradient 160-210 times |2 w u| (checked below).
    const double g = relative_gradient(p, t, r.u, w);
    EXPECT_LT(g, 1e-6) << "target " << angle;
    const double g_start = relative_gradient(p, t, noiseless_ilqg(p, t, w, "start").u, w);
    EXPECT_GT(g_start, 1e-3) << "target " << angle;
  }
}

TEST(OptimalFeedback, MeanAndStartLinearisationsAgreeAsTheMovementShrinks) {
  // The plant's nonlinearity acts at second order in the movement: the relative difference of
  // the two linearisations' mean final postures shrinks with the target's eccentricity, down to
  // the floor of the two discretisations' difference (RK4 against the exponential, ~1e-4).
  const Parameters p = mean_parameters();
  const auto mean = make_hypothesis("optimal_feedback");
  const auto start = test::make_hypothesis_with("optimal_feedback", "linearization = \"start\"\n");
  std::vector<double> relative;
  for (double radius : {15.0, 1.5, 0.15}) {
    const Target t = make_target(70.0, radius);
    const Prediction a = mean->predict(p, t), b = start->predict(p, t);
    ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
    relative.push_back((a.posture - b.posture).norm() / b.posture.norm());
  }
  // Measured: 0.26, 0.060, 0.0066 (each tenfold smaller target about tenfold closer: the
  // difference is first order in the movement relative to it); 0.3 per decade leaves a factor
  // of three, and 0.02 at 0.15 deg bounds what the discretisations could add.
  EXPECT_LT(relative[1], 0.3 * relative[0]);
  EXPECT_LT(relative[2], 0.3 * relative[1]);
  EXPECT_LT(relative[2], 0.02);
}

TEST(MinimumVarianceHypothesis, PicksTheLeastVariancePostureOfAScanAlongThePointingCurve) {
  // A coarse independent check of the search: the predicted alpha's cost is no larger than the
  // cost at any of 19 alphas 10 deg apart (each a hypothesis run restricted to one point).
  const Parameters p = mean_parameters();
  const Target t = make_target(45.0, 15.0);
  const Prediction best = make_hypothesis("minimum_variance")->predict(p, t);
  ASSERT_EQ(best.status, PredictionStatus::kOk) << best.reason;
  EXPECT_LT(best.pointing_error, 1e-9);  // on the exact pointing curve
  for (int k = -9; k <= 9; ++k) {
    const double a = 10.0 * k;
    const auto one = test::make_hypothesis_with(
      "minimum_variance", "alpha_min_deg = " + std::to_string(std::min(a, -1e-3)) + "\nalpha_max_deg = " +
                            std::to_string(std::max(a, 1e-3)) + "\nscan_points = 3\n");
    const Prediction pr = one->predict(p, t);
    if (pr.status == PredictionStatus::kFailed) continue;
    EXPECT_GE(pr.cost, best.cost * (1.0 - 1e-9)) << "alpha " << a;
  }
}

TEST(MinimumVarianceHypothesis, MeanLinearisationIsAFixedPointAndAgreesWithTheStartForSmallMovements) {
  // Linearised along each plan's own movement: on a small target the least-variance posture is
  // inside the postures whose plans exist (they fold near PS -19 deg here), and it is a fixed point: its mean movement (the plan's, on the plant
  // linearised along it) is its commands' movement on the nonlinear plant, to what the command
  // tolerance (1e-8 relative, |u| ~ 0.1 N m) leaves, ~1e-9 rad; 1e-8 rad is the bound. The
  // start-linearised plan's movement misses its nonlinear one by the plant's nonlinearity over
  // a 2 deg movement (second order, ~1e-5 rad), so the check can fail. The prediction is the
  // start-linearised one up to that nonlinearity (~1e-2 of the posture) and the two
  // discretisations (RK4 against the exponential, ~1e-4).
  const Parameters p = mean_parameters();
  const std::string range = "alpha_min_deg = -20.0\nalpha_max_deg = 20.0\nscan_points = 9\n";
  const auto mean = test::make_hypothesis_with("minimum_variance", range + "linearization = \"mean\"\n");
  const auto start = test::make_hypothesis_with("minimum_variance", range);
  const Target t = make_target(45.0, 2.0);
  PredictionRequest rq;
  rq.movement = true;
  const Prediction a = mean->predict(p, t, rq), b = start->predict(p, t, rq);
  ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
  EXPECT_LT(a.pointing_error, 1e-9);
  EXPECT_EQ(a.diagnostics.at("at_fold"), 0.0);
  EXPECT_LT((a.movement->q.back() - a.posture).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(nonlinear_rollout_difference(p, *a.movement, 0.01), 1e-8);
  EXPECT_GT(nonlinear_rollout_difference(p, *b.movement, 0.01), 1e-6);
  EXPECT_LT((a.posture - b.posture).norm(), 0.05 * b.posture.norm());
}

TEST(MinimumVarianceHypothesis, MeanLinearisationFlagsAPredictionAtTheFoldOfItsPlans) {
  // At 15 deg the plans along their own movements fold (docs/hypotheses.md: an eigenvalue of
  // the plan map reaches 1): at target 240 deg the start-linearised least-variance posture
  // (alpha ~29 deg) lies past the fold, and the endpoint variance falls towards the fold, so the
  // search ends against it. That is no minimum and must say so; the plan it reports is still a
  // fixed point (bound as above, the commands being ~1 N m).
  const Parameters p = mean_parameters();
  // Brent to 1e-3 deg instead of 1e-6 (still far inside the 0.1 deg probes of the flag): its
  // last steps against the fold are the costly plans.
  const auto mean =
    test::make_hypothesis_with("minimum_variance", "linearization = \"mean\"\nalpha_tolerance_deg = 1e-3\n");
  PredictionRequest rq;
  rq.movement = true;
  const Prediction a = mean->predict(p, make_target(240.0, 15.0), rq);
  EXPECT_EQ(a.status, PredictionStatus::kWarning);
  EXPECT_NE(a.reason.find("a fold"), std::string::npos) << a.reason;
  EXPECT_EQ(a.diagnostics.at("at_fold"), 1.0);
  EXPECT_LT(a.diagnostics.at("alpha_to_fold_deg"), 0.1);
  EXPECT_LT(a.diagnostics.at("planned_alpha_max_deg"), 29.0);
  EXPECT_LT(nonlinear_rollout_difference(p, *a.movement, 0.01), 1e-7);
}

TEST(OptimalFeedback, ItsClosedLoopTrialsVaryAlongTheManifold) {
  // The minimal intervention principle: pooled over 8 targets, the final postures of 40
  // closed-loop trials each vary more along the postures that point at the target than across
  // them (dV > 0). A sampling margin is not needed: dV of this controller is far from 0
  // (docs/hypotheses.md), and the trials are seeded.
  const Parameters p = mean_parameters();
  const auto h = make_hypothesis("optimal_feedback");
  TrialOptions to;
  to.count = 40;
  UcmOptions ucm = to.ucm_options();
  ucm.bootstrap = 0;
  std::vector<TrialSummary> summaries;
  const std::vector<Target> targets = make_targets(8, 15.0);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const TrialRequest tr = trial_request(to, i);
    PredictionRequest rq;
    rq.trials = &tr;
    const Prediction pr = h->predict(p, targets[i], rq);
    ASSERT_TRUE(pr.trials) << pr.reason;
    ASSERT_EQ(pr.trials->size(), 40u);
    summaries.push_back(summarise_trials(*pr.trials, ucm));
  }
  std::vector<TargetTrialsRef> refs;
  for (std::size_t i = 0; i < targets.size(); ++i) refs.push_back({targets[i].angle_deg, &summaries[i]});
  const HypothesisVariability v = analyse_study_trials(refs, ucm);
  EXPECT_GT(ucm_values(v.pooled.end).dv, 0.0);
}

TEST(OptimalFeedback, ItsNonlinearTrialsAreItsLinearisedOnesToSecondOrder) {
  // The same controller, filter and noise (the same seeds, drawn in the same order) on the
  // nonlinear plant and on the plant linearised along the nominal: a trial's deviation from the
  // nominal is noise-driven (~the spread of the final postures, 0.016 rad here), and the
  // linearisation's error is second order in it, so the two final postures of a trial differ by
  // a small fraction of the spread (measured 6e-5 rad, 0.004 of it; bound 0.02). With the plant
  // linearised at the start instead, the controller's own plant is off by the nonlinearity over
  // 15 deg, a first-order error: measured 5e-3 rad, 84 times the other (bound 10 times).
  const Parameters p = mean_parameters();
  const Target t = make_target(75.0, 15.0);
  TrialOptions to;
  to.count = 30;
  const TrialRequest tr = trial_request(to, 3);
  PredictionRequest rq;
  rq.trials = &tr;
  auto finals = [&](const std::string& options) {
    const Prediction pr = test::make_hypothesis_with("optimal_feedback", options)->predict(p, t, rq);
    EXPECT_TRUE(pr.trials) << pr.reason;
    std::vector<Eigen::Vector3d> q;
    for (const Trial& trial : *pr.trials) q.push_back(trial.q.back());
    return q;
  };
  const auto nonlinear = finals(""), linearised = finals("trial_plant = \"linearized\"\n");
  const auto start_nonlinear = finals("linearization = \"start\"\n");
  const auto start_linear = finals("linearization = \"start\"\ntrial_plant = \"linearized\"\n");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : nonlinear) mean += q / nonlinear.size();
  double spread = 0.0, differ = 0.0, differ_start = 0.0;
  for (std::size_t k = 0; k < nonlinear.size(); ++k) {
    spread = std::max(spread, (nonlinear[k] - mean).cwiseAbs().maxCoeff());
    differ = std::max(differ, (nonlinear[k] - linearised[k]).cwiseAbs().maxCoeff());
    differ_start = std::max(differ_start, (start_nonlinear[k] - start_linear[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(differ, 0.02 * spread);
  EXPECT_GT(differ_start, 10.0 * differ);
}

TEST(StochasticHypotheses, AreDeterministicAcrossThreads) {
  const Parameters p = mean_parameters();
  for (const char* name : {"minimum_variance", "optimal_feedback"}) {
    const auto h = make_hypothesis(name);
    const std::vector<Target> targets = make_targets(4, 15.0);
    std::vector<double> serial;
    for (const Target& t : targets) serial.push_back(h->predict(p, t).delta_ps);
    const std::vector<double> parallel = test::delta_ps_on_two_threads(*h, p, targets);
    for (std::size_t i = 0; i < targets.size(); ++i) EXPECT_EQ(serial[i], parallel[i]) << name;
  }
}

TEST(StochasticHypotheses, RefuseBadOptionsWithFileLineAndKey) {
  test::expect_options_refused({
      {"optimal_feedback", "c_sdn = -0.1\n", "key 'hypotheses.optimal_feedback.c_sdn' must be a number in"},
      {"optimal_feedback", "sigma_sensory = -1.0\n", "key 'hypotheses.optimal_feedback.sigma_sensory' must be a number in"},
      {"optimal_feedback", "linearization = \"end\"\n", "inline.toml:1:17: key 'hypotheses.optimal_feedback.linearization': 'end' is not one of"},
      {"optimal_feedback", "\neffort = 1\n", "inline.toml:2:1: unknown key 'hypotheses.optimal_feedback.effort'"},
      {"minimum_variance", "c_sdn = 0.0\n", "key 'hypotheses.minimum_variance.c_sdn' must be a number in"},
      {"minimum_variance", "duration_s = 0.05\ndt_s = 0.05\n", "duration_s must be at least 2 time steps"},
      {"minimum_variance", "continuation_step_deg = 0.0\n", "key 'hypotheses.minimum_variance.continuation_step_deg' must be a number in"},
      {"minimum_variance", "\nanderson_memory = 2\n", "inline.toml:2:1: unknown key 'hypotheses.minimum_variance.anderson_memory'"},
  });
}

}  // namespace
}  // namespace wristlab
