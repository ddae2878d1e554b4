// Free paths beside minimum-jerk paths: the minimum-jerk counterparts of the free-trajectory
// costs (study/minimum_jerk_counterpart.hpp), named variants of a hypothesis in a study, the
// predicted movements and trajectories.csv, and report.md's side-by-side.

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/trajectory.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/free_trajectory.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/minimum_jerk_counterpart.hpp"
#include "wristlab/study/path_comparison.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {
namespace {

using test::make_hypothesis_with;

std::string config_error(const std::string& text) {
  try {
    parse_study_config(text, "inline.toml", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Composite Simpson on n (even) intervals of [0, T].
template <class F>
double simpson(F f, double T, int n) {
  const double h = T / n;
  double s = f(0.0) + f(T);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(k * h);
  return s * h / 3.0;
}

// The torque along the minimum-jerk movement to q_f, by the Parameters overload of the model.
Eigen::Vector3d torque_on_path(const Parameters& p, const MinimumJerkMovement& m, double t) {
  const JointSample s = m.sample(t);
  return inverse_dynamics_total(DynamicsModel(p), s.q, s.qd, s.qdd);
}

TEST(MinimumJerkCounterpart, CostsAreTheIntegralsAlongThePath) {
  // Against an independent integration: Simpson on 4000 intervals of the torques (and, for the
  // torque change, of central differences in time of them). Simpson's error at this step is
  // ~1e-13 relative for these smooth integrands; the central difference's (h = 1e-5 s) is
  // ~h^2 tau''' / tau' ~ 1e-9 relative, its rounding ~1e-16 / 1e-5 = 1e-11 absolute.
  const Parameters p = mean_parameters();
  const DynamicsModel model(p);
  MovementCostOptions o;
  o.quadrature = MovementQuadrature::kGaussLegendre;
  const MovementQuadratureRule rule(o);
  for (const Eigen::Vector3d& qf : {Eigen::Vector3d(0.05, 0.2, -0.1), Eigen::Vector3d(-0.3, -0.15, 0.25)}) {
    const MinimumJerkMovement m(Eigen::Vector3d::Zero(), qf, 0.5);
    const double torque = simpson([&](double t) { return torque_on_path(p, m, t).squaredNorm(); }, 0.5, 4000);
    EXPECT_NEAR(minimum_jerk_path_cost(model, FreeTrajectoryCost::kTorque, qf, rule), torque, 1e-9 * torque);
    const double h = 1e-5;
    const double change = simpson(
        [&](double t) {
          const double a = std::max(0.0, t - h), b = std::min(0.5, t + h);
          return ((torque_on_path(p, m, b) - torque_on_path(p, m, a)) / (b - a)).squaredNorm();
        },
        0.5, 4000);
    // At the ends the one-sided difference is first order, but taudot's change over h there is
    // M q''' h ~ 1e-5 relative of a term that weighs 1 / 4000 of the integral.
    EXPECT_NEAR(minimum_jerk_path_cost(model, FreeTrajectoryCost::kTorqueChange, qf, rule), change, 1e-7 * change);
    // integral of s'''^2 over [0, T] is 720 / T^5 exactly (the quintic's third derivative).
    const double jerk = simpson(
        [&](double t) {
          const double u = t / 0.5;
          const double sddd = (60.0 - 360.0 * u + 360.0 * u * u) / std::pow(0.5, 3);
          return sddd * sddd * qf.squaredNorm();
        },
        0.5, 4000);
    EXPECT_NEAR(minimum_jerk_path_cost(model, FreeTrajectoryCost::kJerk, qf, rule), jerk, 1e-10 * jerk);
  }
}

TEST(MinimumJerkCounterpart, OfMinimumJerkIsMinJerkFree) {
  // Both minimise |q_f|^2 over the pointing postures: the same posture by construction, one by
  // SLSQP with pointing to 1e-6 deg, the other by Ipopt pointing exactly. The posture moves
  // along the pointing curve by at most ~ the pointing tolerance: 1e-5 deg allows ten times it.
  const auto free = make_hypothesis("min_jerk_free");
  const auto counterpart = make_hypothesis_with("min_jerk_free", "path = \"minimum_jerk\"\n");
  for (double angle : {0.0, 75.0, 200.0, 315.0}) {
    const Target t = make_target(angle, 15.0);
    const Prediction a = free->predict(mean_parameters(), t), b = counterpart->predict(mean_parameters(), t);
    ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
    ASSERT_EQ(b.status, PredictionStatus::kOk) << b.reason;
    EXPECT_NEAR(a.delta_ps / kDeg, b.delta_ps / kDeg, 1e-5) << angle;
    EXPECT_LT((a.posture - b.posture).norm() / kDeg, 1e-5) << angle;
    EXPECT_LT(b.pointing_error / kDeg, 1.01e-6) << angle;
  }
}

TEST(MinimumJerkCounterpart, TheFreePathCostsNoMoreThanTheMinimumJerkPath) {
  // The minimum-jerk path to any pointing posture is feasible for the free problem (rest to rest,
  // qddot = 0 at the ends), so the free optimum cannot cost more, up to the discretisations:
  // the collocation's cost error at the default grid is below 1e-4 relative (convergence test
  // of free_trajectory_test), the counterpart's pointing tolerance of 1e-6 deg changes its cost
  // by less than that. A ratio above 1 + 1e-3 would be a wrong transcription or a local optimum.
  for (const char* name : {"min_torque", "min_torque_change"}) {
    const auto free = make_hypothesis(name);
    const auto counterpart = make_hypothesis_with(name, "path = \"minimum_jerk\"\n");
    for (double angle : {30.0, 150.0, 270.0}) {
      const Target t = make_target(angle, 15.0);
      const Prediction a = free->predict(mean_parameters(), t), b = counterpart->predict(mean_parameters(), t);
      ASSERT_EQ(a.status, PredictionStatus::kOk) << a.reason;
      ASSERT_EQ(b.status, PredictionStatus::kOk) << b.reason;
      EXPECT_LE(a.cost, b.cost * (1.0 + 1e-3)) << name << " at " << angle;
    }
  }
}

TEST(MinimumJerkCounterpart, RefusesOptionsItDoesNotHave) {
  struct Case {
    const char* toml;
    const char* expected;
  };
  for (const Case& c : {
           Case{"path = \"straight\"\n", "inline.toml:1:8: key 'hypotheses.min_torque.path'"},
           Case{"path = \"minimum_jerk\"\nintervals = 40\n", "inline.toml:2:1: unknown key 'hypotheses.min_torque.intervals'"},
           Case{"path = \"minimum_jerk\"\nquadrature = \"thesis_1ms\"\n", "inline.toml:2:1: unknown key 'hypotheses.min_torque.quadrature'"},
           Case{"path = \"minimum_jerk\"\ngradient = \"exact\"\n", "inline.toml:2:1: unknown key 'hypotheses.min_torque.gradient'"},
       }) {
    std::string e = "(no error)";
    try {
      make_hypothesis_with("min_torque", c.toml);
    } catch (const InputError& x) {
      e = x.what();
    }
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.toml << ": " << e;
  }
}

TEST(PathDistance, IsZeroForMinimumJerkAndLargeForMinimumTorque) {
  // min_jerk_free's path is the minimum-jerk line to within the collocation's interpolation
  // (3.9e-6 of |q_f| ~ 15 deg, free_trajectory_test): 1e-4 deg. The minimum-torque path strays
  // by degrees (the free optimum costs a quarter of the minimum-jerk one).
  const Target t = make_target(45.0, 15.0);
  const Prediction jerk = make_hypothesis("min_jerk_free")->predict(mean_parameters(), t);
  const Prediction torque = make_hypothesis("min_torque")->predict(mean_parameters(), t);
  EXPECT_LT(jerk.diagnostics.at("path_distance_from_minimum_jerk_deg"), 1e-4);
  EXPECT_GT(torque.diagnostics.at("path_distance_from_minimum_jerk_deg"), 1.0);
}

constexpr const char* kPathStudy = R"(
study = "paths"
[output]
trajectories = ["all"]
[targets]
count = 4
[hypotheses]
run = ["min_torque", "torque_on_min_jerk", "potential_energy", "work"]
[hypotheses.torque_on_min_jerk]
hypothesis = "min_torque"
path = "minimum_jerk"
)";

TEST(StudyConfig, RunsNamedVariantsOfAHypothesis) {
  const StudyConfig c = parse_study_config(kPathStudy, "inline.toml", ".");
  ASSERT_EQ(c.hypotheses.size(), 4u);
  EXPECT_EQ(c.hypotheses[1].name, "torque_on_min_jerk");
  EXPECT_EQ(c.hypotheses[1].hypothesis_name, "min_torque");
  EXPECT_EQ(c.hypotheses[0].hypothesis_name, "min_torque");
  EXPECT_EQ(c.hypotheses[1].traits.movement, MovementPath::kMinimumJerk);
  EXPECT_EQ(c.hypotheses[0].traits.movement, MovementPath::kFree);
  // `true`: every hypothesis that predicts a movement, in run order (not potential_energy).
  EXPECT_EQ(c.trajectories, (std::vector<std::string>{"min_torque", "torque_on_min_jerk", "work"}));
  const std::vector<PathPair> pairs = path_pairs(c);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].free, 0u);
  EXPECT_EQ(pairs[0].minimum_jerk, 1u);
  // The resolved config reads back the same.
  const StudyConfig back = parse_study_config(c.resolved_toml(), "resolved.toml", "");
  EXPECT_EQ(back.trajectories, c.trajectories);
  EXPECT_EQ(back.hypotheses[1].hypothesis_name, "min_torque");
}

TEST(StudyConfig, RefusesBadVariantsAndTrajectoriesWithFileLineAndKey) {
  const std::string head = "study = \"x\"\n[hypotheses]\n";
  struct Case {
    std::string text;
    const char* expected;
  };
  for (const Case& c : {
           Case{head + "run = [\"mine\"]\n", "inline.toml:3:8: key 'hypotheses.run': unknown hypothesis 'mine'"},
           Case{head + "run = [\"mine\"]\n[hypotheses.mine]\nhypothesis = \"nothing\"\n",
                "inline.toml:5:14: key 'hypotheses.mine.hypothesis': unknown hypothesis 'nothing'"},
           Case{head + "run = [\"work\"]\n[hypotheses.work]\nhypothesis = \"effort\"\n",
                "key 'hypotheses.work.hypothesis': 'work' is a registered hypothesis"},
           Case{head + "run = [\"mine\"]\n[hypotheses.mine]\nhypothesis = \"work\"\nintervals = 3\n",
                "inline.toml:6:1: unknown key 'hypotheses.mine.intervals'"},
           Case{"study = \"x\"\n[output]\ntrajectories = [\"effort\"]\n[hypotheses]\nrun = [\"work\"]\n",
                "inline.toml:3:16: key 'output.trajectories': 'effort' is not in hypotheses.run"},
           Case{"study = \"x\"\n[output]\ntrajectories = [\"potential_energy\"]\n[hypotheses]\nrun = [\"potential_energy\"]\n",
                "inline.toml:3:16: key 'output.trajectories': 'potential_energy' predicts a final posture only"},
           Case{"study = \"x\"\n[output]\ntrajectories = [\"all\"]\n[hypotheses]\nrun = [\"potential_energy\"]\n",
                "inline.toml:3:16: key 'output.trajectories': no hypothesis in hypotheses.run predicts a movement"},
           Case{"study = \"x\"\n[output]\ntrajectories = 3\n[hypotheses]\nrun = [\"work\"]\n",
                "inline.toml:3:16: key 'output.trajectories' must be an array of strings"},
       }) {
    const std::string e = config_error(c.text);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.text << "\n-> " << e;
  }
}

TEST(StudyMovements, AreThePredictedPathsAndTheirTorques) {
  const StudyConfig c = parse_study_config(kPathStudy, "inline.toml", ".");
  const StudyResult r = run_study(c);
  ASSERT_TRUE(r.complete);
  ASSERT_TRUE(r.movements);
  EXPECT_EQ(r.movements_missing, 0u);
  EXPECT_EQ(r.movements->size(), 3u * 4u);  // three movement hypotheses x four targets
  const Parameters& p = c.sweep[0].parameters;
  for (const StudyMovement& m : *r.movements) {
    const Prediction& pred = r.points[m.point].hypotheses[m.hypothesis].targets[m.target].prediction;
    const PredictedMovement& mv = *m.movement;
    ASSERT_GE(mv.t.size(), 21u);
    EXPECT_EQ(mv.t.front(), 0.0);
    EXPECT_NEAR(mv.t.back(), 0.5, 1e-15);
    // From rest at neutral (the free problem's boundary conditions hold to Ipopt's constraint
    // tolerance, 1e-10 rad) ...
    EXPECT_LT(mv.q.front().norm(), 1e-10);
    EXPECT_LT(mv.qd.front().norm(), 1e-10);
    // ... to rest at the predicted posture (the same solve gave both; 1e-12 rad leaves room for
    // nothing but rounding).
    EXPECT_LT((mv.q.back() - pred.posture).norm(), 1e-12) << c.hypotheses[m.hypothesis].name;
    EXPECT_LT(mv.qd.back().norm(), 1e-10);
    // At rest the torque is the static holding torque (Eq. 2-2 with qdot = 0), whether qddot is
    // zero there (minimum-jerk paths) or not (min_torque's free end, so only its velocity terms
    // vanish): compare the minimum-jerk ones, which must agree to rounding.
    if (mv.path == MovementPath::kMinimumJerk) {
      EXPECT_LT((mv.tau.back() - static_torque(DynamicsModel(p), pred.posture)).norm(), 1e-12);
    }
  }
}

TEST(StudyMovements, GoToTrajectoriesCsvAndTheReportPairsThePaths) {
  const StudyConfig c = parse_study_config(kPathStudy, "inline.toml", ".");
  const StudyResult r = run_study(c);
  const std::string csv = trajectories_csv(c, r);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kTrajectoryColumns);
  std::size_t rows = 0, samples = 0;
  while (std::getline(in, line)) ++rows;
  for (const StudyMovement& m : *r.movements) samples += m.movement->t.size();
  EXPECT_EQ(rows, samples);
  EXPECT_NE(csv.find("\n0,torque_on_min_jerk,minimum_jerk,90,"), std::string::npos);
  EXPECT_NE(csv.find("\n0,min_torque,free,0,0,"), std::string::npos);

  const std::string md = report_markdown(c, r);
  EXPECT_NE(md.find("## Free paths beside minimum-jerk paths"), std::string::npos);
  EXPECT_NE(md.find("| `min_torque` | `torque_on_min_jerk` |"), std::string::npos);
  EXPECT_NE(md.find("trajectories.csv: the movements of `min_torque`, `torque_on_min_jerk`, `work`"),
            std::string::npos);

  const PathComparison k = compare_paths(r.points[0].hypotheses[0], r.points[0].hypotheses[1]);
  EXPECT_EQ(k.targets, 4);
  EXPECT_LE(k.cost_ratio_max, 1.0 + 1e-3);  // as in TheFreePathCostsNoMoreThanTheMinimumJerkPath
  EXPECT_GT(k.path_distance_max_deg, 1.0);

  const auto dir = std::filesystem::temp_directory_path() / "wristlab-paths-test";
  std::filesystem::remove_all(dir);
  write_study_outputs(c, r, dir.string());
  std::ifstream f(dir / "trajectories.csv");
  std::stringstream written;
  written << f.rdbuf();
  EXPECT_EQ(written.str(), csv);
  std::filesystem::remove_all(dir);
}

TEST(StudyMovements, AreNotWrittenUnlessAsked) {
  std::string text = kPathStudy;
  text.replace(text.find("trajectories = [\"all\"]"), 22, "trajectories = []");
  const StudyConfig c = parse_study_config(text, "inline.toml", ".");
  EXPECT_TRUE(c.trajectories.empty());
  const StudyResult r = run_study(c);
  EXPECT_FALSE(r.movements);
  EXPECT_EQ(report_markdown(c, r).find("trajectories.csv:"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
