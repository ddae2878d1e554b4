#include "wristlab/numerics/sine_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "wristlab/common/units.hpp"

namespace wristlab {
namespace {

constexpr double kHalfTurn = std::numbers::pi;
// Exact data: the fit is a least-squares optimum refined to 1e-9 cycles/rev, so the parameters
// come back to round-off scaled by the conditioning of a 72-sample fit.
constexpr double kFitTol = 1e-6;
// Noisy data (sigma 0.1 on amplitude 3, 72 samples): the standard error of A and D is about
// sigma sqrt(2/72) = 0.017, of B about 0.003 cycles/rev, of C about 0.5 deg; 5 standard errors.
constexpr double kNoisyAmplitudeTol = 0.1;
constexpr double kNoisyFrequencyTol = 0.02;
constexpr double kNoisyPhaseTol = 3.0 * kDeg;

std::vector<double> angles(int n) {
  std::vector<double> th;
  for (int k = 0; k < n; ++k) th.push_back(2.0 * kHalfTurn * k / n);
  return th;
}

std::vector<double> sine(const std::vector<double>& th, double a, double b, double c, double d) {
  std::vector<double> y;
  for (double t : th) y.push_back(a * std::sin(b * t + c) + d);
  return y;
}

// Difference of two angles wrapped to (-pi, pi].
double angle_diff(double x, double y) { return std::remainder(x - y, 2.0 * kHalfTurn); }

TEST(SineFit, RecoversExactSinusoidsAcrossFrequencies) {
  const auto th = angles(72);
  for (double b : {0.9, 1.0, 1.12, 1.5, 2.0, 2.5, 3.0}) {
    const double a = 5.9, c = 131.0 * kDeg;
    const SineFit f = fit_sine(th, sine(th, a, b, c, 0.0));
    ASSERT_TRUE(f.ok()) << f.message;
    EXPECT_NEAR(f.amplitude, a, kFitTol) << "B = " << b;
    EXPECT_NEAR(f.frequency, b, kFitTol) << "B = " << b;
    EXPECT_NEAR(angle_diff(f.phase, c), 0.0, kFitTol) << "B = " << b;
    EXPECT_NEAR(f.rms_residual, 0.0, kFitTol);
    EXPECT_NEAR(f.r_squared, 1.0, kFitTol);
  }
}

TEST(SineFit, NegativeAmplitudeBecomesPhaseShiftOfHalfATurn) {
  // -A sin(x + c) = A sin(x + c + pi): A stays >= 0, C moves by 180 deg and wraps into [0, 360).
  const auto th = angles(72);
  const SineFit f = fit_sine(th, sine(th, -2.0, 1.0, 250.0 * kDeg, 0.0));
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f.amplitude, 2.0, kFitTol);
  EXPECT_NEAR(f.phase, 70.0 * kDeg, kFitTol);
}

TEST(SineFit, PhaseWrapsIntoZeroToTwoPi) {
  const auto th = angles(72);
  for (double c_deg : {0.0, 1.0, 179.0, 359.5, -10.0, 370.0, 720.0 - 0.25}) {
    const SineFit f = fit_sine(th, sine(th, 1.0, 1.0, c_deg * kDeg, 0.0));
    ASSERT_TRUE(f.ok());
    EXPECT_GE(f.phase, 0.0);
    EXPECT_LT(f.phase, 2.0 * kHalfTurn);
    EXPECT_NEAR(angle_diff(f.phase, c_deg * kDeg), 0.0, kFitTol) << c_deg;
  }
}

TEST(SineFit, RecoversNoisySinusoidsNearOneAndTwoCycles) {
  std::mt19937 rng(20130601);
  std::normal_distribution<double> noise(0.0, 0.1);
  const auto th = angles(72);
  for (double b : {0.97, 1.0, 1.04, 1.95, 2.0, 2.08}) {
    for (bool offset : {false, true}) {
      const double a = 3.0, c = 115.0 * kDeg, d = offset ? 0.7 : 0.0;
      std::vector<double> y = sine(th, a, b, c, d);
      for (double& v : y) v += noise(rng);
      SineFitOptions o;
      o.fit_offset = offset;
      o.min_frequency = 0.5;
      const SineFit f = fit_sine(th, y, o);
      ASSERT_TRUE(f.ok()) << f.message;
      EXPECT_NEAR(f.amplitude, a, kNoisyAmplitudeTol) << "B " << b << " offset " << offset;
      EXPECT_NEAR(f.frequency, b, kNoisyFrequencyTol) << "B " << b << " offset " << offset;
      EXPECT_NEAR(angle_diff(f.phase, c), 0.0, kNoisyPhaseTol) << "B " << b;
      EXPECT_NEAR(f.offset, d, kNoisyAmplitudeTol);
      if (!offset) {
        EXPECT_EQ(f.offset, 0.0);
      }
      // The residual is the noise: its RMS is near sigma, far below the signal.
      EXPECT_GT(f.rms_residual, 0.05);
      EXPECT_LT(f.rms_residual, 0.15);
      EXPECT_GT(f.r_squared, 0.99);
    }
  }
}

TEST(SineFit, ScanFindsGlobalMinimumWhereLocalSearchWouldNot) {
  // Two cycles per revolution: a local search started at 1 cycle/rev sits in a different basin.
  const auto th = angles(72);
  const SineFit f = fit_sine(th, sine(th, 1.0, 2.0, kHalfTurn, 0.0));
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f.frequency, 2.0, kFitTol);
  EXPECT_NEAR(angle_diff(f.phase, kHalfTurn), 0.0, kFitTol);
}

TEST(SineFit, OffsetIsFittedOnlyWhenAsked) {
  const auto th = angles(72);
  const std::vector<double> y = sine(th, 1.5, 1.0, 0.3, 2.0);
  SineFitOptions with;
  with.fit_offset = true;
  const SineFit a = fit_sine(th, y, with);
  EXPECT_NEAR(a.offset, 2.0, kFitTol);
  EXPECT_NEAR(a.amplitude, 1.5, kFitTol);
  EXPECT_NEAR(a.r_squared, 1.0, kFitTol);
  // Without the offset the constant part cannot be explained: the residual stays large.
  const SineFit b = fit_sine(th, y);
  EXPECT_EQ(b.offset, 0.0);
  EXPECT_GT(b.rms_residual, 0.5);
}

TEST(SineFit, ResidualAndRSquaredMatchTheirDefinitions) {
  // Evaluate the fitted curve independently and recompute RMS residual and R^2.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto th = angles(36);
  std::vector<double> y = sine(th, 2.0, 1.2, 1.0, 0.0);
  for (double& v : y) v += u(rng);
  const SineFit f = fit_sine(th, y);
  ASSERT_TRUE(f.ok());
  double ss = 0.0, mean = 0.0, tot = 0.0;
  for (double v : y) mean += v / y.size();
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double r = y[k] - f.amplitude * std::sin(f.frequency * th[k] + f.phase);
    ss += r * r;
    tot += (y[k] - mean) * (y[k] - mean);
    EXPECT_DOUBLE_EQ(f(th[k]), f.amplitude * std::sin(f.frequency * th[k] + f.phase));
  }
  constexpr double kRoundOff = 1e-12;  // the same sums in a different order
  EXPECT_NEAR(f.rms_residual, std::sqrt(ss / y.size()), kRoundOff);
  EXPECT_NEAR(f.r_squared, 1.0 - ss / tot, kRoundOff);
}

TEST(SineFit, ReportsBadInputAsStatus) {
  const auto th = angles(3);
  EXPECT_EQ(fit_sine(th, {1.0, 2.0, 3.0}).status, SineFitStatus::kTooFewPoints);
  EXPECT_EQ(fit_sine(angles(8), {1.0}).status, SineFitStatus::kInvalidInput);
  std::vector<double> y(8, 1.0);
  y[3] = std::nan("");
  EXPECT_EQ(fit_sine(angles(8), y).status, SineFitStatus::kInvalidInput);
  SineFitOptions bad;
  bad.max_frequency = 0.1;
  const SineFit f = fit_sine(angles(8), std::vector<double>(8, 0.0), bad);
  EXPECT_EQ(f.status, SineFitStatus::kInvalidInput);
  EXPECT_NE(f.message.find("max_frequency"), std::string::npos) << f.message;
}

TEST(SineFit, ZeroCurveHasZeroAmplitude) {
  const SineFit f = fit_sine(angles(72), std::vector<double>(72, 0.0));
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f.amplitude, 0.0);
  EXPECT_EQ(f.r_squared, 0.0);
}

TEST(PeakAbs, IsTheLargestMagnitude) {
  EXPECT_EQ(peak_abs({}), 0.0);
  EXPECT_EQ(peak_abs({1.0, -3.5, 2.0}), 3.5);
  EXPECT_EQ(peak_abs({-0.0, 0.25}), 0.25);
}

}  // namespace
}  // namespace wristlab
