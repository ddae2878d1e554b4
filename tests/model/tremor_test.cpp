#include "wristlab/model/tremor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/frequency_response.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;

TEST(Tremor, SmallSinusoidAgreesWithTheLinearPrediction) {
  // 2e-3 N m at 6 Hz in FE and RUD together: the nonlinear steady state (after 3 s, the
  // transient decays to e^{-15}) and |H u| agree to the second-order terms, ~0.2 % at this
  // deflection; the test allows 1 %.
  const Parameters p = male_parameters();
  const Vec q0 = Vec(10, 20, -10) * kDeg;
  TremorInput in;
  in.amplitude_nm = Vec(0.0, 2e-3, 2e-3);
  in.frequency_hz = 6.0;
  const TremorSimulation s = simulate_tremor(p, q0, in, 2.0, 3.0, 1.0 / 600.0);
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const Eigen::Vector3cd x = joint_receptance(lin, 6.0) * in.amplitude_nm.cast<std::complex<double>>();
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(s.steady.joint_peak[j], std::abs(x[j]), 0.01 * std::abs(x[j])) << "joint " << j;
  const double pointing = peak_excursion(lin.pointing.cast<std::complex<double>>() * x);
  EXPECT_NEAR(s.steady.pointing_peak, pointing, 0.01 * pointing);
  // A sinusoid's RMS is its peak over sqrt 2 (sampled at 100 points a period: ~1e-4 off).
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(s.steady.joint_rms[j], s.steady.joint_peak[j] / std::sqrt(2.0), 2e-3 * s.steady.joint_peak[j]);
}

TEST(Tremor, BandLimitedTorqueIsSeededAndHasTheSinusoidsRms) {
  TremorInput in;
  in.amplitude_nm = Vec(0.01, 0.0, 0.02);
  in.band_low_hz = 4.0;
  in.band_high_hz = 12.0;
  const TremorTorque a(in), b(in);
  in.seed = 2;
  const TremorTorque c(in);
  double sq0 = 0.0, sq2 = 0.0, diff = 0.0;
  const int n = 40000;  // 400 s at 100 Hz (no band frequency is a multiple of the 50 Hz Nyquist)
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-2;
    const Vec u = a(t);
    EXPECT_EQ(u, b(t));
    diff = std::max(diff, (u - c(t)).norm());
    EXPECT_EQ(u[1], 0.0);
    sq0 += u[0] * u[0];
    sq2 += u[2] * u[2];
  }
  EXPECT_GT(diff, 1e-3);  // another seed, other phases
  // Mean square = sum of a_k^2 / 2 = A^2 / 2; the cross terms average out as 1 / (dw T) ~ 3e-3.
  EXPECT_NEAR(std::sqrt(sq0 / n), 0.01 / std::sqrt(2.0), 0.02 * 0.01 / std::sqrt(2.0));
  EXPECT_NEAR(std::sqrt(sq2 / n), 0.02 / std::sqrt(2.0), 0.02 * 0.02 / std::sqrt(2.0));
}

TEST(Tremor, ExcursionGrowthIsTheRatioOfTheHalvesRms) {
  // q_beta = A e^{r t} sin(w t), sampled 200 times a period over [1, 3] s (from_s = 1): over
  // whole periods the mean of sin^2 is 1/2, so the halves' RMS are those of A e^{r t} / sqrt 2,
  // whose ratio over [2, 3] and [1, 2] is e^{r} exactly; the envelope's change within a period
  // (r / f, 15 %) and the sampling leave it within 2 %.
  const double f = 10.0, w = 2 * 3.14159265358979323846 * f;
  for (const double rate : {0.0, 0.2, 1.5}) {
    SimulationResult r;
    for (int k = 0; k <= 6000; ++k) {
      const double t = k / (200.0 * f);
      r.t.push_back(t);
      r.q.push_back(Vec(0.0, 1e-3 * std::exp(rate * t) * std::sin(w * t), 0.0));
      r.qd.push_back(Vec::Zero());
    }
    EXPECT_NEAR(excursion_growth(r, Vec::Zero(), 1.0), std::exp(rate), 0.02 * std::exp(rate)) << rate;
  }
}

TEST(Tremor, ExcursionOffsetIsTheMeanOverTheOscillationsRms) {
  // q_beta = d + A sin(w t) over [1, 3] s, 20 whole periods sampled 200 times each: mean d to
  // round-off, RMS about it A / sqrt 2 (the rectangle rule over whole periods of a sinusoid is
  // exact), so the offset is d sqrt 2 / A.
  const double f = 10.0, w = 2 * 3.14159265358979323846 * f, a = 1e-3;
  for (const double d : {0.0, 2e-4, 5e-3}) {
    SimulationResult r;
    for (int k = 0; k < 6000; ++k) {  // the last sample, t = 3, would add a 21st period's start
      const double t = k / (200.0 * f);
      r.t.push_back(t);
      r.q.push_back(Vec(0.0, d + a * std::sin(w * t), 0.0));
      r.qd.push_back(Vec::Zero());
    }
    EXPECT_NEAR(excursion_offset(r, Vec::Zero(), 1.0), d * std::sqrt(2.0) / a, 1e-9) << d;
  }
}

TEST(Tremor, SteadyStateRepeatsItsPeakAndAFallingHandDoesNot) {
  TremorInput in;
  in.amplitude_nm = Vec(0.0, 0.01, 0.01);
  // A stable rest under a sinusoid: each half of the window repeats the peak to the sampling
  // (50 samples a period: 1 - cos(pi / 50) = 0.2 %).
  const TremorSimulation steady = simulate_tremor(mean_parameters(), Vec::Zero(), in, 2.0, 3.0);
  EXPECT_TRUE(steady.steady_state);
  EXPECT_NEAR(steady.growth, 1.0, 0.005);
  EXPECT_LT(steady.offset, 0.01);  // second order in a ~0.2 deg excursion
  EXPECT_EQ(steady_state_problem(steady), "");
  // Past the collapse (a 0.7 kg point tool 10 cm out) the hand falls away from neutral.
  Parameters collapsed = mean_parameters();
  collapsed.tool.mass_kg = 0.7;
  collapsed.tool.com_m = Vec(0.0, -0.10, 0.0);
  const TremorSimulation falling = simulate_tremor(collapsed, Vec::Zero(), in, 2.0, 1.0);
  EXPECT_FALSE(falling.steady_state);
  EXPECT_GT(falling.growth, kSteadyStateGrowthLimit);
  EXPECT_NE(steady_state_problem(falling).find("keeps growing"), std::string::npos);
  // After the default 3 s transient it has fallen to another posture: drifted, not growing.
  const TremorSimulation fallen = simulate_tremor(collapsed, Vec::Zero(), in, 5.0, 3.0);
  EXPECT_FALSE(fallen.steady_state);
  EXPECT_GT(fallen.offset, kSteadyStateOffsetLimit);
  EXPECT_NE(steady_state_problem(fallen).find("has drifted from the rest"), std::string::npos);
  // A window whose halves are shorter than a period is not judged.
  const TremorSimulation short_window = simulate_tremor(collapsed, Vec::Zero(), in, 0.1, 0.0);
  EXPECT_TRUE(std::isnan(short_window.growth));
  EXPECT_TRUE(std::isnan(short_window.offset));
  EXPECT_TRUE(short_window.steady_state);
}

TEST(Tremor, BadInputIsRefused) {
  const Parameters p = mean_parameters();
  TremorInput in;
  EXPECT_NE(validate(in), "");  // no amplitude anywhere
  in.amplitude_nm = Vec(0.01, 0, 0);
  EXPECT_EQ(validate(in), "");
  TremorInput negative = in;
  negative.amplitude_nm[1] = -0.01;
  EXPECT_NE(validate(negative), "");
  TremorInput empty = in;
  empty.band_low_hz = 12;
  empty.band_high_hz = 4;
  EXPECT_NE(validate(empty).find("empty"), std::string::npos);
  TremorInput zero_f = in;
  zero_f.frequency_hz = 0;
  EXPECT_NE(validate(zero_f), "");
  EXPECT_THROW(simulate_tremor(p, Vec(0, 100 * kDeg, 0), in, 1, 1), InputError);
  EXPECT_THROW(simulate_tremor(p, Vec::Zero(), in, 0, 1), InputError);
  EXPECT_THROW(simulate_tremor(p, Vec::Zero(), in, 1, -1), InputError);
}

}  // namespace
}  // namespace wristlab
