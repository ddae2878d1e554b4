// Trials in studies (study/trials.hpp): open-loop noisy trials from a planned torque, the c_sdn^2
// scaling of the final posture's variance, the same trial sets on any thread count, a
// hypothesis's own trials, and the [trials] table's checks.
#include "wristlab/study/trials.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "study_fixture.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"
#include "wristlab/study/variability_report.hpp"

namespace wristlab {
namespace {

using TrialsConfigTest = test::StudyConfigTest;

const std::string kTrialStudy = R"(study = "trials"
[targets]
count = 4
[hypotheses]
run = ["work", "path_length"]
[trials]
count = 6
c_sdn = 0.1
bootstrap = 50
)";

PredictedMovement trial_plan() {
  return minimum_jerk_movement_to(mean_parameters(), Eigen::Vector3d(0.05, -0.2, 0.1), 0.5);
}

TEST(StudyTrials, SilentNoiseGivesIdenticalTrialsAndNanDv) {
  TrialRequest r;
  r.count = 5;
  r.seed = 7;
  const TrialSet set = open_loop_trials(mean_parameters(), trial_plan(), r);
  ASSERT_EQ(set.size(), 5u);
  for (const Trial& t : set) EXPECT_EQ(t.q, set[0].q);  // bit for bit the noise-free movement
  const TrialSummary s = summarise_trials(set, UcmOptions{});
  for (const UcmSums& u : s.series) {
    EXPECT_EQ(u.ss_tot, 0.0);
    EXPECT_TRUE(std::isnan(ucm_values(u).dv));
  }
}

TEST(StudyTrials, FinalPostureVarianceScalesAsCsdnSquared) {
  // The same seeds at each c_sdn: for small noise the final deviations are linear in c_sdn, so
  // their variance goes as c_sdn^2, a slope of 2 on a log-log plot. The quadratic term of the
  // response is O(c_sdn) relative to the linear one; 0.03 in the slope allows it at c_sdn <= 0.04.
  const PredictedMovement m = trial_plan();
  std::vector<double> lx, ly;
  for (const double c : {0.005, 0.01, 0.02, 0.04}) {
    TrialRequest r;
    r.count = 12;
    r.seed = 11;
    r.noise.c_sdn = c;
    const TrialSummary s = summarise_trials(open_loop_trials(mean_parameters(), m, r), UcmOptions{});
    lx.push_back(std::log(c));
    ly.push_back(std::log(ucm_values(s.series.back()).v_tot));
  }
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) mx += lx[k] / lx.size(), my += ly[k] / ly.size();
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) sxy += (lx[k] - mx) * (ly[k] - my), sxx += (lx[k] - mx) * (lx[k] - mx);
  EXPECT_NEAR(sxy / sxx, 2.0, 0.03);
}

TEST_F(TrialsConfigTest, SameTrialSetsOnOneAndTwoThreads) {
  const StudyConfig c = load(kTrialStudy);
  ASSERT_TRUE(c.trials);
  StudyRunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const StudyResult a = run_study(c, one), b = run_study(c, two);
  for (std::size_t i = 0; i < study_items(c); ++i) {
    ASSERT_TRUE(a.item(i).variability) << a.item(i).reason;
    ASSERT_TRUE(b.item(i).variability);
    EXPECT_EQ(a.item(i).variability->finals, b.item(i).variability->finals) << "item " << i;
    EXPECT_EQ(a.item(i).variability->trials, 6);
    EXPECT_FALSE(a.item(i).movement);  // not asked for by [output] trajectories: dropped
  }
  EXPECT_EQ(variability_end_csv(c, a), variability_end_csv(c, b));
  EXPECT_EQ(variability_csv(c, a), variability_csv(c, b));
  // Different targets draw different noise: no two items share final deviations.
  EXPECT_NE(a.item(0).variability->finals[1] - a.item(0).variability->finals[0],
            a.item(1).variability->finals[1] - a.item(1).variability->finals[0]);
  // The report's section and the pooled rows.
  EXPECT_NE(report_markdown(c, a).find("## Variability: uncontrolled-manifold analysis"), std::string::npos);
  EXPECT_NE(variability_end_csv(c, a).find("\n0,work,pooled,24,"), std::string::npos);
}

TEST(StudyTrials, HypothesisOwnTrialsAreUsedInsteadOfOpenLoopOnes) {
  // Trials lying wholly along a coordinate line: the runner must analyse these, not the movement.
  auto own = std::make_shared<TrialSet>();
  for (double z : {0.1, -0.1, 0.2}) {
    Trial t;
    t.t = {0.0, 1.0};
    t.q = {Eigen::Vector3d::Zero(), Eigen::Vector3d(z, 0.0, 0.0)};
    own->push_back(t);
  }
  Prediction pr;
  pr.trials = own;
  pr.movement = std::make_shared<const PredictedMovement>(trial_plan());
  TrialOptions o;
  o.count = 3;
  attach_trials(pr, mean_parameters(), o, trial_request(o, 0), false);
  ASSERT_TRUE(pr.variability) << pr.reason;
  EXPECT_EQ(pr.variability->trials, 3);
  EXPECT_EQ(pr.variability->finals[2], Eigen::Vector3d(0.2, 0.0, 0.0));
  EXPECT_FALSE(pr.trials);
  EXPECT_FALSE(pr.movement);
}

TEST_F(TrialsConfigTest, TrialsTableIsChecked) {
  EXPECT_NE(error_of(R"(study = "t"
[hypotheses]
run = ["work"]
[trials]
count = 1
)").find("count = 1"), std::string::npos);
  EXPECT_NE(error_of(R"(study = "t"
[hypotheses]
run = ["work"]
[trials]
count = 5
sigma_nm = [0.1, 0.2]
)").find("sigma_nm: 2 values"), std::string::npos);
  EXPECT_NE(error_of(R"(study = "t"
[hypotheses]
run = ["work"]
[trials]
count = 5
c_sdn = -1
)").find("cfg.toml:6:9"), std::string::npos);
  // The resolved config records every [trials] value and reads back the same.
  const StudyConfig c = load(kTrialStudy);
  const StudyConfig again = parse_study_config(c.resolved_toml(), "resolved.toml", "");
  ASSERT_TRUE(again.trials);
  EXPECT_EQ(again.trials->count, 6);
  EXPECT_EQ(again.trials->noise.c_sdn, 0.1);
  EXPECT_NE(c.resolved_toml().find("noise_dt_s"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
