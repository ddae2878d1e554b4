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
  // The exact pointing re-linearised along the mean: the mean final posture misses the target by
  // less than when the pointing is linearised at the start (a 15 deg target is outside the
  // start linearisation's accuracy by a few tenths of a degree).
  const Parameters p = mean_parameters();
  const auto mean = make_hypothesis("optimal_feedback");
  const auto start = test::make_hypothesis_with("optimal_feedback", "linearization = \"start\"\n");
  const Target t = make_target(150.0, 15.0);
  const Prediction a = mean->predict(p, t), b = start->predict(p, t);
  EXPECT_EQ(a.status, PredictionStatus::kOk) << a.reason;
  EXPECT_LT(a.pointing_error, b.pointing_error);
  EXPECT_GT(a.diagnostics.at("linearizations"), 1.0);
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
  });
}

}  // namespace
}  // namespace wristlab
