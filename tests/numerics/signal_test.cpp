#include "wristlab/numerics/signal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

// Interleaving the channels' recursions reorders no operation within a channel, so the
// result must be bit-for-bit that of each channel filtered alone.
TEST(Filtfilt, ThreeChannelsInPlaceEqualEachChannelAloneExactly) {
  const SosFilter f = butterworth_lowpass(4, kFc, kFs);
  std::array<std::vector<double>, 3> x;
  for (std::size_t i = 0; i < 300; ++i) {
    const double t = static_cast<double>(i) / kFs;
    x[0].push_back(std::sin(2 * kPi * 3.0 * t));
    x[1].push_back(0.3 - 0.5 * t + 0.1 * std::sin(2 * kPi * 40.0 * t));
    x[2].push_back(t * t);
  }
  const std::size_t pad = default_pad_length(f);
  std::array<std::vector<double>, 3> y = x;
  filtfilt_in_place<3>(f, {&y[0], &y[1], &y[2]}, pad);
  for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(y[c], filtfilt(f, x[c], pad)) << "channel " << c;
}

// Butterworth filters (1 to 4 sections) run all sections in one sweep over the samples; other
// cascades section after section. Sections that pass their input through unchanged
// (y = 1 x + 0), added up to five, send the same filter down the second path: the same
// operations in the same order, so the results must agree bit for bit.
TEST(Filtfilt, SectionsInOneSweepEqualSectionAfterSectionExactly) {
  for (int order : {2, 4, 6, 8}) {
    const SosFilter f = butterworth_lowpass(order, kFc, kFs);
    SosFilter g = f;
    while (g.sections.size() < 5) g.sections.push_back(Biquad{1.0, 0.0, 0.0, 0.0, 0.0});
    std::vector<double> x;
    for (std::size_t i = 0; i < 500; ++i) {
      const double t = static_cast<double>(i) / kFs;
      x.push_back(0.2 + std::sin(2 * kPi * 3.0 * t) + 0.05 * std::sin(2 * kPi * 70.0 * t));
    }
    const std::size_t pad = default_pad_length(f);
    EXPECT_EQ(filtfilt(f, x, pad), filtfilt(g, x, pad)) << "order " << order;
    EXPECT_EQ(filter_forward(f, x), filter_forward(g, x)) << "order " << order;
  }
}

// differentiate3() evaluates differentiate()'s expressions term for term.
TEST(Differentiate, ThreeChannelsEqualEachChannelAloneExactly) {
  std::vector<double> t;
  std::array<std::vector<double>, 3> x, d;
  for (int i = 0; i < 50; ++i) {
    const double ti = 0.01 * i + 0.003 * std::sin(1.3 * i);
    t.push_back(ti);
    x[0].push_back(std::sin(5.0 * ti));
    x[1].push_back(std::exp(ti) - 1.0);
    x[2].push_back(0.1 * ti * ti * ti);
  }
  differentiate3(t, x, d);
  for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(d[c], differentiate(t, x[c])) << "channel " << c;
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

}  // namespace
}  // namespace wristlab
