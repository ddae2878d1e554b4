#include "wristlab/signal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wristlab/trajectory.hpp"

namespace wristlab {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 300.0;
constexpr double kFc = 20.0;
// Floating-point evaluation of a 4-section cascade: far below any physical effect.
constexpr double kResponseTol = 1e-12;
// Steady-state sinusoids measured away from the edges (start-up transients decay by then).
constexpr double kSteadyTol = 1e-6;

// Bilinear-transform Butterworth: |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2N)),
// an independent closed form of the design.
double analytic_gain2(double f, int order) {
  const double r = std::tan(kPi * f / kFs) / std::tan(kPi * kFc / kFs);
  return 1.0 / (1.0 + std::pow(r, 2 * order));
}

TEST(Butterworth, GainMatchesClosedFormAtDcCutoffAndAbove) {
  for (int order : {2, 4, 6}) {
    const SosFilter f = butterworth_lowpass(order, kFc, kFs);
    EXPECT_NEAR(std::abs(frequency_response(f, 0.0, kFs)), 1.0, kResponseTol);
    EXPECT_NEAR(std::abs(frequency_response(f, kFc, kFs)), std::sqrt(0.5), kResponseTol);
    for (double fr : {5.0, 15.0, 30.0, 60.0, 120.0})
      EXPECT_NEAR(std::norm(frequency_response(f, fr, kFs)), analytic_gain2(fr, order), kResponseTol)
          << "order " << order << " at " << fr << " Hz";
  }
}

TEST(Butterworth, RefusesCutoffAboveNyquistAndOddOrder) {
  EXPECT_ANY_THROW(butterworth_lowpass(4, 160.0, kFs));
  EXPECT_ANY_THROW(butterworth_lowpass(3, kFc, kFs));
}

// Zero phase: a steady sinusoid comes out as |H|^2 times itself, with no shift at all.
TEST(Filtfilt, SinusoidsComeOutScaledByGainSquaredWithZeroPhase) {
  const SosFilter f = butterworth_lowpass(4, kFc, kFs);
  for (double fr : {2.0, 10.0, kFc, 35.0}) {
    std::vector<double> x(3000);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * kPi * fr * i / kFs + 0.3);
    const std::vector<double> y = filtfilt(f, x, default_pad_length(f));
    const double g2 = std::norm(frequency_response(f, fr, kFs));
    if (fr == kFc) {
      EXPECT_NEAR(g2, 0.5, kResponseTol);  // -6 dB at the cut-off after two passes
    }
    for (std::size_t i = 600; i < 2400; ++i) ASSERT_NEAR(y[i], g2 * x[i], kSteadyTol) << fr << " Hz";
  }
}

TEST(Filtfilt, ConstantsAndStraightLinesPassUnchangedUpToTheEdges) {
  const SosFilter f = butterworth_lowpass(4, kFc, kFs);
  std::vector<double> x(200);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.7 - 0.01 * static_cast<double>(i);
  const std::vector<double> y = filtfilt(f, x, default_pad_length(f));
  // Odd reflection continues a line exactly; what remains is the start-up transient of the
  // ramp (slope x group delay ~ 0.03), decayed by e^-12 within the padding.
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(y[i], x[i], 1e-6) << i;
}

TEST(Differentiate, ExactForQuadraticsOnNonUniformTimesIncludingEnds) {
  std::vector<double> t, x;
  for (int i = 0; i < 20; ++i) {
    const double ti = 0.01 * i + 0.002 * std::sin(1.7 * i);
    t.push_back(ti);
    x.push_back(3.0 - 2.0 * ti + 5.0 * ti * ti);
  }
  const std::vector<double> d = differentiate(t, x);
  // Second-order differences are exact for quadratics; only rounding of 1/h^2 terms remains.
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(d[i], -2.0 + 10.0 * t[i], 1e-9) << i;
}

TEST(Differentiate, SecondOrderConvergenceOnASine) {
  auto max_error = [](double h) {
    std::vector<double> t, x;
    for (double ti = 0.0; ti <= 1.0; ti += h) {
      t.push_back(ti);
      x.push_back(std::sin(3.0 * ti));
    }
    const std::vector<double> d = differentiate(t, x);
    double e = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) e = std::max(e, std::abs(d[i] - 3.0 * std::cos(3.0 * t[i])));
    return e;
  };
  const double ratio = max_error(0.01) / max_error(0.005);
  EXPECT_GT(ratio, 3.5);  // second order: halving h quarters the error
  EXPECT_LT(ratio, 4.5);
}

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
