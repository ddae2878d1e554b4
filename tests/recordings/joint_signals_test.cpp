#include "wristlab/recordings/joint_signals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wristlab/model/trajectory.hpp"

namespace wristlab {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 300.0;

TEST(ProcessJointAngles, VelocityAndAccelerationOfASlowSineMatchAnalytic) {
  std::vector<double> t;
  std::array<std::vector<double>, 3> q;
  const double w = 2 * kPi * 2.0, A = 0.2;  // 2 Hz: |H|^2 = 1 - 4e-16, below the tolerance
  for (int i = 0; i < 1500; ++i) {
    const double ti = i / kFs;
    t.push_back(ti);
    q[0].push_back(A * std::sin(w * ti));
    q[1].push_back(0.5 * A * std::cos(w * ti));
    q[2].push_back(0.0);
  }
  const ProcessedSignals s = process_joint_angles(t, q);
  EXPECT_NEAR(s.sample_rate_hz, kFs, 1e-9);
  // Central differences at 150 samples per period: relative error (w h)^2 / 6 = 3e-4.
  const double vel_tol = 1e-3 * A * w, acc_tol = 2e-3 * A * w * w;
  for (std::size_t i = 200; i < 1300; ++i) {
    ASSERT_NEAR(s.qd[0][i], A * w * std::cos(w * t[i]), vel_tol);
    ASSERT_NEAR(s.qdd[0][i], -A * w * w * std::sin(w * t[i]), acc_tol);
    ASSERT_NEAR(s.qdd[1][i], -0.5 * A * w * w * std::cos(w * t[i]), acc_tol);
  }
}

TEST(ProcessJointAngles, RefusesTooFewSamples) {
  std::vector<double> t{0, 1, 2};
  std::array<std::vector<double>, 3> q{t, t, t};
  EXPECT_ANY_THROW(process_joint_angles(t, q));
}

// Minimum-jerk speed 30 tau^2 (1 - tau)^2 / T peaks at tau = 1/2 with 1.875 / T; it is below
// 5 % of the peak for tau(1 - tau) < sqrt(0.05 * 1.875 / 30) = 0.0559, i.e. tau < 0.0593.
TEST(Segmentation, MinimumJerkSpeedProfileIsCutAtFivePercent) {
  const double T = 1.0, dt = 1.0 / 1000.0;
  std::vector<double> speed;
  for (double t = -0.2; t <= 1.2; t += dt) speed.push_back(minimum_jerk_profile(t, T).sd);
  const std::size_t peak = static_cast<std::size_t>(std::lround(0.7 / dt));
  const auto seg = segment_at_peak(speed, peak, 0.05, 0, speed.size());
  ASSERT_TRUE(seg);
  const double tau_lo = (1.0 - std::sqrt(1.0 - 4.0 * std::sqrt(0.05 * 1.875 / 30.0))) / 2.0;
  const double t_begin = -0.2 + seg->begin * dt, t_end = -0.2 + (seg->end - 1) * dt;
  EXPECT_NEAR(t_begin, tau_lo * T, 1.5 * dt);  // the first sample below the threshold
  EXPECT_NEAR(t_end, (1.0 - tau_lo) * T, 1.5 * dt);
  EXPECT_LT(speed[seg->begin], 0.05 * speed[peak]);
  EXPECT_GE(speed[seg->begin + 1], 0.05 * speed[peak]);
  // A limit inside the bell makes the movement incomplete.
  EXPECT_FALSE(segment_at_peak(speed, peak, 0.05, peak - 100, speed.size()));
}

TEST(Detection, FindsEachBellOnceAndDropsIncompleteOnes) {
  const double dt = 1.0 / kFs;
  std::vector<double> t, speed;
  // Bells at 0.5-1.0 s and 2.0-2.3 s, and one cut off by the end of the recording.
  for (double ti = 0.0; ti < 3.4; ti += dt) {
    t.push_back(ti);
    speed.push_back(0.3 * minimum_jerk_profile(ti - 0.5, 0.5).sd + 0.3 * minimum_jerk_profile(ti - 2.0, 0.3).sd +
                    0.3 * minimum_jerk_profile(ti - 3.2, 0.4).sd + 0.001);
  }
  const auto found = detect_movements(t, speed);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(t[found[0].peak], 0.75, dt);
  EXPECT_NEAR(t[found[1].peak], 2.15, dt);
}

}  // namespace
}  // namespace wristlab
