// The free-trajectory hypotheses (study/free_trajectory.hpp; hypotheses min_torque,
// min_torque_change, min_jerk_free): closed form, convergence, feasibility, a second opinion,
// derivatives, options and failures.

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <toml++/toml.h>
#include <vector>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/model/trajectory.hpp"
#include "wristlab/numerics/collocation.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/free_trajectory.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/runner.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {
namespace {

using test::make_hypothesis_with;

std::string error_of(const std::string& name, const std::string& toml_text) {
  try {
    make_hypothesis_with(name, toml_text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<Target> every(double step_deg) {
  std::vector<Target> out;
  for (double a = 0.0; a < 360.0 - 1e-9; a += step_deg) out.push_back(make_target(a, 15.0));
  return out;
}

double delta_ps_deg(FreeTrajectoryCost c, const Target& t, FreeTrajectoryOptions o) {
  const Prediction pr = predict_free_trajectory(mean_parameters(), t, c, o);
  EXPECT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
  return pr.delta_ps / kDeg;
}

// ---------------------------------------------------------------------------------------------
// min_jerk_free: the closed form
// ---------------------------------------------------------------------------------------------

// The pointing posture nearest neutral, found here without the code under test: on the pointing
// curve q(alpha) the nearest point satisfies q . t = 0, t = grad x_s x grad y_s the curve's
// tangent (Lagrange's condition), solved by root finding; of several roots the smallest |q|.
Eigen::Vector3d nearest_by_lagrange(const Target& target) {
  const auto f = [&](double alpha) {
    const auto q = posture_for_screen_point(alpha, target.screen);
    if (!q) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Matrix3d J = pointing_jacobian(*q);
    const Eigen::Vector3d gx = -J.row(0).transpose(), gy = J.row(2).transpose();
    return q->dot(gx.cross(gy));
  };
  ScanOptions so;
  so.scan_points = 721;
  so.x_tolerance = 1e-14;
  const ScalarRoots roots = find_roots(f, -89.0 * kDeg, 89.0 * kDeg, so);
  EXPECT_TRUE(roots.summary.ok()) << roots.summary.message;
  Eigen::Vector3d best = Eigen::Vector3d::Constant(1e9);
  for (double a : roots.roots) {
    const Eigen::Vector3d q = *posture_for_screen_point(a, target.screen);
    if (q.norm() < best.norm()) best = q;
  }
  return best;
}

TEST(MinJerkFree, EqualsTheClosedForm) {
  const auto h = make_hypothesis("min_jerk_free");
  const double T = 0.5;
  for (const Target& t : every(30.0)) {
    SCOPED_TRACE(t.angle_deg);
    const Eigen::Vector3d q_star = nearest_by_lagrange(t);
    const Prediction pr = h->predict(mean_parameters(), t);
    ASSERT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
    // The discrete cost of the jerk problem is c_h |q_f|^2 with the same c_h for every joint
    // (linear, identical integrator chains), so its optimal q_f is the closed form's on any
    // grid: only Ipopt's tolerance (1e-10 on the scaled KKT error) and the root's (1e-14) remain,
    // far below 1e-6 deg.
    EXPECT_NEAR(pr.delta_ps / kDeg, q_star[0] / kDeg, 1e-6);
    EXPECT_LT((pr.posture - q_star).cwiseAbs().maxCoeff() / kDeg, 1e-6);
    EXPECT_LT(pr.pointing_error / kDeg, 1e-8);  // pointing is an equality
    // The cost is that of the minimum-jerk straight line, 720 |q_f|^2 / T^5, up to Simpson's
    // rule on the quadratic jerk of the discrete path (O(h^4), ~1e-4 relative at N = 20).
    EXPECT_NEAR(pr.cost, 720.0 * q_star.squaredNorm() / std::pow(T, 5), 1e-3 * pr.cost);
  }
}

TEST(MinJerkFree, ThePathIsTheMinimumJerkStraightLine) {
  const FreeTrajectoryOptions o = free_trajectory_defaults(FreeTrajectoryCost::kJerk);
  const Target t = make_target(45.0, 15.0);
  const FreeTrajectory tr = solve_free_trajectory(mean_parameters(), t, FreeTrajectoryCost::kJerk, o);
  ASSERT_TRUE(tr.summary.ok()) << tr.summary.message;
  const Eigen::Vector3d qf = tr.q.back();
  double worst = 0.0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const MinimumJerkProfile s = minimum_jerk_profile(tr.t[k], o.duration_s);
    worst = std::max(worst, (tr.q[k] - s.s * qf).cwiseAbs().maxCoeff());
  }
  // Hermite-Simpson's state error on a quintic is O(h^4) (h = 25 ms at N = 20); 1e-5 of |q_f|
  // bounds it and still fails for any other path shape (they differ by O(1) of q_f).
  std::printf("largest distance from the minimum-jerk line: %.2e of |q_f|\n", worst / qf.norm());
  EXPECT_LT(worst, 1e-5 * qf.norm());
}

// ---------------------------------------------------------------------------------------------
// Convergence
// ---------------------------------------------------------------------------------------------

// The observed order log2 |(d(N) - d(2N)) / (d(2N) - d(4N))| of Delta-PS on grids N, 2N, 4N.
double observed_order(FreeTrajectoryCost c, double angle, Transcription tr, int n0) {
  FreeTrajectoryOptions o = free_trajectory_defaults(c);
  o.transcription = tr;
  double d[3];
  for (int k = 0; k < 3; ++k) {
    o.intervals = n0 << k;
    d[k] = delta_ps_deg(c, make_target(angle, 15.0), o);
  }
  const double order = std::log2(std::abs((d[0] - d[1]) / (d[1] - d[2])));
  std::printf("cost %d target %g %s N = %d..%d: Delta-PS %.9f %.9f %.9f, observed order %.2f\n",
              static_cast<int>(c), angle, to_string(tr), n0, 4 * n0, d[0], d[1], d[2], order);
  return order;
}

TEST(FreeTrajectory, ErrorFallsAtTheTranscriptionsOrder) {
  const std::vector<double> angles = test::kSanitizerBuild ? std::vector<double>{0.0}
                                                           : std::vector<double>{0.0, 270.0};
  for (FreeTrajectoryCost c : {FreeTrajectoryCost::kTorque, FreeTrajectoryCost::kTorqueChange}) {
    for (double angle : angles) {
      SCOPED_TRACE(std::to_string(static_cast<int>(c)) + " " + std::to_string(angle));
      // Hermite-Simpson is fourth order: Delta-PS converges at least as h^4 (3.5 leaves room
      // for the pre-asymptotic ratios; torque change, whose cost is quadratic in the control,
      // is observed faster still, ~h^6, at its end point).
      EXPECT_GE(observed_order(c, angle, Transcription::kHermiteSimpson, 20), 3.5);
      // The trapezoidal rule is second order, and is seen to be: within 0.3 of 2 on 320..1280.
      EXPECT_NEAR(observed_order(c, angle, Transcription::kTrapezoidal, 320), 2.0, 0.3);
    }
  }
}

TEST(FreeTrajectory, DefaultGridIsConvergedAtEveryTarget) {
  // Delta-PS moves by less than 1e-3 deg when the default grid is doubled, at all 72 targets
  // (8 of them in the sanitizer build). (min_jerk_free's Delta-PS does not depend on the grid at
  // all, see above.)
  for (FreeTrajectoryCost c : {FreeTrajectoryCost::kTorque, FreeTrajectoryCost::kTorqueChange}) {
    FreeTrajectoryOptions coarse = free_trajectory_defaults(c), fine = coarse;
    fine.intervals = 2 * coarse.intervals;
    double worst = 0.0;
    for (const Target& t : every(test::kSanitizerBuild ? 45.0 : 5.0))
      worst = std::max(worst, std::abs(delta_ps_deg(c, t, coarse) - delta_ps_deg(c, t, fine)));
    std::printf("cost %d: largest Delta-PS change on doubling N = %d: %.2e deg\n", static_cast<int>(c),
                coarse.intervals, worst);
    EXPECT_LT(worst, 1e-3) << static_cast<int>(c);
  }
}

// ---------------------------------------------------------------------------------------------
// Feasibility: the optimal torques, applied to the model, produce the optimal movement
// ---------------------------------------------------------------------------------------------

TEST(FreeTrajectory, ForwardSimulationLandsOnTheOptimalPosture) {
  const Parameters p = mean_parameters();
  struct Case {
    FreeTrajectoryCost cost;
    bool zero_end_acceleration;
  };
  for (const Case c : {Case{FreeTrajectoryCost::kTorque, false}, Case{FreeTrajectoryCost::kTorque, true},
                       Case{FreeTrajectoryCost::kTorqueChange, false}, Case{FreeTrajectoryCost::kJerk, false}}) {
    FreeTrajectoryOptions o = free_trajectory_defaults(c.cost);
    o.zero_end_acceleration = c.zero_end_acceleration;
    for (double angle : {0.0, 135.0, 250.0}) {
      SCOPED_TRACE(std::to_string(static_cast<int>(c.cost)) + " " + std::to_string(angle));
      const FreeTrajectory tr = solve_free_trajectory(p, make_target(angle, 15.0), c.cost, o);
      ASSERT_TRUE(tr.summary.ok()) << tr.summary.message;
      SimulatorOptions so;
      so.t_end = o.duration_s;
      so.output_dt = o.duration_s / 10;
      so.relative_tolerance = 1e-10;
      so.absolute_tolerance = 1e-12;
      const DynamicsModel model(p);
      const TorqueLaw law = [&](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
        return tr.torque(model, t);
      };
      const SimulationResult r = simulate(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), law, so);
      ASSERT_TRUE(r.ok()) << r.message;
      // The criterion: within 0.01 deg of the optimal final posture (CVODE's own error
      // at these tolerances is ~1e-8 deg; the rest is the interpolants' O(h^3..h^4) torque error).
      const double miss = (r.q.back() - tr.q.back()).cwiseAbs().maxCoeff() / kDeg;
      EXPECT_LT(miss, 0.01);
      EXPECT_LT(r.qd.back().cwiseAbs().maxCoeff() / kDeg, 1.0);  // and nearly at rest [deg/s]
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Second opinion: another transcription
// ---------------------------------------------------------------------------------------------

TEST(FreeTrajectory, TrapezoidalTranscriptionAgreesOnDeltaPs) {
  // The second opinion: the trapezoidal rule (other defects, quadrature and interpolants) on
  // N = 640 and 1280, Richardson-extrapolated for its h^2 error (order shown above), against
  // Hermite-Simpson on the default grid. Both approximate the same optimum; the default grid's
  // own error is below 1e-3 deg (the convergence test), which bounds the spread.
  double spread = 0.0;
  const std::vector<double> angles = test::kSanitizerBuild ? std::vector<double>{90.0}
                                                           : std::vector<double>{0.0, 90.0, 200.0};
  for (FreeTrajectoryCost c : {FreeTrajectoryCost::kTorque, FreeTrajectoryCost::kTorqueChange}) {
    for (double angle : angles) {
      FreeTrajectoryOptions hs = free_trajectory_defaults(c), tz = hs;
      tz.grading = 0.0;
      tz.transcription = Transcription::kTrapezoidal;
      const Target t = make_target(angle, 15.0);
      tz.intervals = 640;
      const double t1 = delta_ps_deg(c, t, tz);
      tz.intervals = 1280;
      const double t2 = delta_ps_deg(c, t, tz);
      const double d = std::abs(delta_ps_deg(c, t, hs) - (t2 + (t2 - t1) / 3.0));
      spread = std::max(spread, d);
      EXPECT_LT(d, 1e-3) << static_cast<int>(c) << " " << angle;
    }
  }
  std::printf("largest Delta-PS spread, Hermite-Simpson (default N) vs extrapolated trapezoidal: %.2e deg\n",
              spread);
}

// ---------------------------------------------------------------------------------------------
// Derivatives of the real NLPs
// ---------------------------------------------------------------------------------------------

TEST(FreeTrajectory, NlpDerivativesMatchFiniteDifferences) {
  for (FreeTrajectoryCost c : {FreeTrajectoryCost::kTorque, FreeTrajectoryCost::kTorqueChange,
                               FreeTrajectoryCost::kJerk}) {
    for (FreeTrajectoryPlan plan : {FreeTrajectoryPlan::kThreeDof, FreeTrajectoryPlan::kTwoDof}) {
      FreeTrajectoryOptions o = free_trajectory_defaults(c);
      o.plan = plan;
      const FreeTrajectoryProblem fp = free_trajectory_problem(mean_parameters(), make_target(30.0, 15.0), c, o);
      CollocationOptions co;
      co.intervals = 4;
      CollocationNlp nlp(fp.problem, co);
      Eigen::VectorXd x = nlp.variables_of(fp.guess);
      // Off the warm start (which is a special path), with arbitrary multipliers.
      for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += 0.05 * std::sin(1.3 * i) * std::max(1.0, std::abs(x[i]));
      Eigen::VectorXd lambda(nlp.constraints());
      for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] = std::cos(0.7 * i);
      ASSERT_TRUE(nlp.has_hessian());
      const DerivativeCheck d = check_derivatives(nlp, x, lambda, 1e-6);
      // Central differences (step 1e-6 relative) resolve derivatives to ~1e-8 of their scale;
      // a wrong AD entry would be off by O(1) of it.
      SCOPED_TRACE(std::to_string(static_cast<int>(c)) + " " + std::to_string(static_cast<int>(plan)));
      EXPECT_LT(d.jacobian, 1e-6 * std::max(1.0, d.jacobian_scale));
      EXPECT_LT(d.hessian, 1e-5 * std::max(1.0, d.hessian_scale));
      Eigen::VectorXd g;
      nlp.gradient(x, g);
      EXPECT_LT(d.gradient, 1e-6 * std::max(1.0, g.cwiseAbs().maxCoeff()));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// two_dof: the plan of the interaction hypothesis with optimal paths
// ---------------------------------------------------------------------------------------------

TEST(FreeTrajectory, TwoDofMinimumJerkIsTheInteractionHypothesis) {
  // With plan = "two_dof" the minimum-jerk path is the interaction hypothesis's plan exactly
  // (the straight line to posture_for_screen_point(0, target)): the same settled Delta-PS.
  const auto free = make_hypothesis_with("min_jerk_free", "plan = \"two_dof\"\n");
  const auto interaction = make_hypothesis("interaction");
  for (const Target& t : every(60.0)) {
    const Prediction a = free->predict(mean_parameters(), t), b = interaction->predict(mean_parameters(), t);
    ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
    // Both stop at a settling speed of 1e-5 deg/s; the interaction tests show Delta-PS is then
    // within 1e-6 deg of the equilibrium, so 1e-5 deg covers both.
    EXPECT_NEAR(a.delta_ps / kDeg, b.delta_ps / kDeg, 1e-5) << t.angle_deg;
  }
}

TEST(FreeTrajectory, TwoDofSettledPsDoesNotDependOnThePath) {
  // After T the planned posture's static torques are held, so the hand settles at the same
  // equilibrium whatever path led there: the three costs agree on the settled Delta-PS.
  const Target t = make_target(30.0, 15.0);
  const double jerk = make_hypothesis_with("min_jerk_free", "plan = \"two_dof\"\n")->predict(mean_parameters(), t).delta_ps;
  for (const char* name : {"min_torque", "min_torque_change"}) {
    const Prediction pr = make_hypothesis_with(name, "plan = \"two_dof\"\n")->predict(mean_parameters(), t);
    ASSERT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
    EXPECT_NEAR(pr.delta_ps / kDeg, jerk / kDeg, 1e-5) << name;  // the settling tolerance, as above
  }
}

// ---------------------------------------------------------------------------------------------
// Options and failures
// ---------------------------------------------------------------------------------------------

TEST(FreeTrajectory, RefuseBadOptionsWithFileLineAndKey) {
  struct Case {
    const char* name;
    const char* toml;
    const char* expected;
  };
  for (const Case& c : {
           Case{"min_torque", "\nduration_s = 0\n", "inline.toml:2:14: key 'hypotheses.min_torque.duration_s'"},
           Case{"min_torque_change", "intervals = 2\n", "inline.toml:1:13: key 'hypotheses.min_torque_change.intervals'"},
           Case{"min_jerk_free", "plan = \"three-dof\"\n", "inline.toml:1:8: key 'hypotheses.min_jerk_free.plan'"},
           Case{"min_torque", "hessian = \"bfgs\"\n", "inline.toml:1:11: key 'hypotheses.min_torque.hessian'"},
           Case{"min_jerk_free", "zero_end_acceleration = true\n", "inline.toml:1:1: unknown key 'hypotheses.min_jerk_free.zero_end_acceleration'"},
       }) {
    const std::string e = error_of(c.name, c.toml);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
  }
}

TEST(FreeTrajectory, IpoptFailureIsAFailedPredictionWithTheReason) {
  const Prediction pr = make_hypothesis_with("min_torque", "max_iterations = 1\nsolver = \"ipopt\"\n")->predict(mean_parameters(), make_target(0, 15));
  EXPECT_EQ(pr.status, PredictionStatus::kFailed);
  EXPECT_NE(pr.reason.find("Ipopt Maximum_Iterations_Exceeded"), std::string::npos) << pr.reason;
  ASSERT_TRUE(pr.solver);
  EXPECT_EQ(pr.solver->iterations, 1);
  EXPECT_EQ(pr.solver->status, SolverStatus::kMaxIterations);
}

TEST(FreeTrajectory, AStudyCompletesAroundFailedTargets) {
  const StudyConfig c = parse_study_config(R"(
study = "free-failing"
[targets]
count = 4
[hypotheses]
run = ["min_torque", "potential_energy"]
[hypotheses.min_torque]
max_iterations = 2
solver = "ipopt"
)", "inline.toml", ".");
  const StudyResult r = run_study(c);
  ASSERT_TRUE(r.complete);
  for (const TargetResult& t : r.points[0].hypotheses[0].targets) {
    EXPECT_EQ(t.prediction.status, PredictionStatus::kFailed);
    EXPECT_NE(t.prediction.reason.find("ipopt: Ipopt"), std::string::npos) << t.prediction.reason;
  }
  EXPECT_EQ(r.points[0].hypotheses[1].usable_targets, 4);
}

TEST(FreeTrajectory, NewtonAndIpoptAgree) {
  // Two solvers of the same discrete problems at the default grids, 8 targets 45 deg apart:
  // Newton's method on the KKT conditions (the default; no fallback to Ipopt is taken at these targets) and
  // Ipopt's interior point. Both meet the KKT conditions to 1e-10, which moves the posture by
  // ~1e-9 deg on these well-conditioned problems; 1e-6 deg is the tolerance issue 25 set for
  // "unchanged" predictions. The costs agree to 1e-8 relative: Ipopt stops with a constraint
  // violation up to 1e-10, which moves the cost at first order (measured: at most 1.3e-9).
  for (FreeTrajectoryCost cost : {FreeTrajectoryCost::kTorque, FreeTrajectoryCost::kTorqueChange,
                                  FreeTrajectoryCost::kJerk}) {
    FreeTrajectoryOptions newton = free_trajectory_defaults(cost), ipopt = newton;
    ipopt.nlp.solver = SparseSolver::kIpopt;
    for (const Target& t : every(45.0)) {
      const Prediction a = predict_free_trajectory(mean_parameters(), t, cost, newton);
      const Prediction b = predict_free_trajectory(mean_parameters(), t, cost, ipopt);
      ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
      ASSERT_EQ(b.status, PredictionStatus::kOk) << b.reason;
      ASSERT_TRUE(a.solver && b.solver);
      EXPECT_EQ(a.solver->message.rfind("newton: converged", 0), 0u) << a.solver->message;
      EXPECT_EQ(b.solver->message, "Ipopt Solve_Succeeded") << t.angle_deg;
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.posture[j] / kDeg, b.posture[j] / kDeg, 1e-6) << t.angle_deg;
      EXPECT_NEAR(a.cost, b.cost, 1e-8 * b.cost) << t.angle_deg;
    }
  }
}

TEST(FreeTrajectory, ReportsIpoptsNumbersPerTarget) {
  for (const char* name : {"min_torque", "min_torque_change", "min_jerk_free"}) {
    const Prediction pr = make_hypothesis(name)->predict(mean_parameters(), make_target(120, 15));
    ASSERT_EQ(pr.status, PredictionStatus::kOk) << pr.reason;
    ASSERT_TRUE(pr.solver) << name;
    EXPECT_EQ(pr.solver->status, SolverStatus::kConverged) << name;
    EXPECT_GE(pr.solver->iterations, 1) << name;
    EXPECT_LE(pr.diagnostics.at("constraint_violation"), 1e-10) << name;
    EXPECT_GT(pr.cost, 0.0) << name;
  }
}

TEST(FreeTrajectory, NewtonsDescentAttemptReachesIpoptsAnswerWhereDampedStepsStalled) {
  // min_torque at 335 and 340 deg, mean parameters: halved Newton steps on the KKT residual
  // stalled there (a nonzero local minimum of the residual) and whole steps diverged, so Ipopt
  // used to answer. The descent attempt (regularised SQP on the l1 merit, min_torque's first)
  // must converge there itself, with no Ipopt fallback, to Ipopt's minimum: 1e-6 deg, issue
  // 25's tolerance for unchanged predictions (measured: 1.5e-7 deg, Ipopt's own tolerance).
  const FreeTrajectoryOptions newton = free_trajectory_defaults(FreeTrajectoryCost::kTorque);
  FreeTrajectoryOptions ipopt = newton;
  ipopt.nlp.solver = SparseSolver::kIpopt;
  for (double angle : {335.0, 340.0}) {
    const Target t = make_target(angle, 15.0);
    const Prediction a = predict_free_trajectory(mean_parameters(), t, FreeTrajectoryCost::kTorque, newton);
    const Prediction b = predict_free_trajectory(mean_parameters(), t, FreeTrajectoryCost::kTorque, ipopt);
    ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
    ASSERT_EQ(b.status, PredictionStatus::kOk) << b.reason;
    EXPECT_EQ(a.solver->message, "newton: converged") << angle;
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.posture[j] / kDeg, b.posture[j] / kDeg, 1e-6) << angle;
  }
}

}  // namespace
}  // namespace wristlab
