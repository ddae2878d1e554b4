#include "wristlab/model/frequency_response.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/simulator.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

TEST(FrequencyResponse, AtZeroFrequencyIsTheStaticCompliance) {
  // A small extra torque u at rest moves the equilibrium by Kt^-1 u to first order: solve the
  // nonlinear static balance static_torque(q) = hold + u by Newton's method (with central
  // differences for its Jacobian) and compare. u = 1e-4 N m: second-order error ~1e-8 rad
  // relative to a deflection ~1e-4 rad.
  const Parameters p = male_parameters();
  const Vec q0 = Vec(20, -10, 15) * kDeg;
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const Eigen::Matrix3cd H = joint_receptance(lin, 0.0);
  for (int i = 0; i < 3; ++i) {
    Vec u = Vec::Zero();
    u[i] = 1e-4;
    const Vec target = static_torque(DynamicsModel(p), q0) + u;
    Vec q = q0;
    for (int it = 0; it < 20; ++it) {
      Eigen::Matrix3d Jn;
      for (int j = 0; j < 3; ++j) {
        Vec e = Vec::Zero();
        e[j] = 1e-6;
        Jn.col(j) = (static_torque(DynamicsModel(p), q + e) - static_torque(DynamicsModel(p), q - e)) / 2e-6;
      }
      q -= Jn.partialPivLu().solve(static_torque(DynamicsModel(p), q) - target);
    }
    const Vec linear = H.col(i).real() * u[i];
    EXPECT_LT(H.col(i).imag().norm(), 1e-15);
    EXPECT_LT((q - q0 - linear).norm(), 1e-3 * linear.norm()) << "input " << i;
  }
}

// Amplitude and phase (relative to sin w t) of a signal over [from_s, to_s), a whole number
// of periods, by projection on sin and cos (exact for a sinusoid sampled evenly over whole
// periods; the end sample is left out, as it repeats the first).
std::pair<double, double> sinusoid_fit(const SimulationResult& r, int joint, double q0, double w,
                                       double from_s, double to_s) {
  double s = 0.0, c = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < from_s - 1e-9 || r.t[k] > to_s - 1e-9) continue;
    s += (r.q[k][joint] - q0) * std::sin(w * r.t[k]);
    c += (r.q[k][joint] - q0) * std::cos(w * r.t[k]);
    ++n;
  }
  s *= 2.0 / n;
  c *= 2.0 / n;
  return {std::hypot(s, c), std::atan2(c, s)};
}

TEST(FrequencyResponse, EqualsTheSteadyStateOfTheNonlinearModel) {
  // A 1e-3 N m sinusoid at one joint, the full model held at a posture away from neutral,
  // simulated with CVODE (rtol 1e-10) for 4 s of transient (the slowest mode decays as
  // e^{-zeta w t} ~ e^{-20} by then) and 1 s measured. The nonlinear terms are second order in a
  // deflection ~1e-3 rad, so amplitude and phase agree to ~0.1 %: the issue asks 1 % and 1 deg.
  const Parameters p = mean_parameters();
  const Vec q0 = Vec(25, -15, 10) * kDeg;
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(p), q0);
  const Vec hold = static_torque(DynamicsModel(p), q0);
  for (double f : {2.0, 6.0, 10.0}) {
    const double w = kTwoPi * f;
    const Eigen::Matrix3cd H = joint_receptance(lin, f);
    for (int input = 0; input < 3; ++input) {
      const double amplitude = 1e-3;
      SimulatorOptions o;
      o.t_end = 5.0;
      o.output_dt = 1.0 / (f * 40.0);
      o.relative_tolerance = 1e-10;
      o.absolute_tolerance = 1e-13;
      o.max_step = 0.05 / f;
      const SimulationResult r = simulate(
          p, q0, Vec::Zero(),
          [&](double t, const Vec&, const Vec&) {
            Vec u = hold;
            u[input] += amplitude * std::sin(w * t);
            return u;
          },
          o);
      ASSERT_TRUE(r.ok()) << r.message;
      for (int out = 0; out < 3; ++out) {
        const auto [amp, phase] = sinusoid_fit(r, out, q0[out], w, 4.0, 5.0);
        const double lin_amp = std::abs(H(out, input)) * amplitude;
        const double lin_phase = std::arg(H(out, input));
        if (lin_amp < 1e-3 * std::abs(H(input, input)) * amplitude) continue;  // a near-zero coupling
        EXPECT_NEAR(amp, lin_amp, 0.01 * lin_amp) << f << " Hz, input " << input << " output " << out;
        EXPECT_NEAR(std::remainder(phase - lin_phase, kTwoPi), 0.0, 1.0 * kDeg)
            << f << " Hz, input " << input << " output " << out;
      }
    }
  }
}

TEST(FrequencyResponse, PointingExcursionIsTheEllipsesSemiMajorAxis) {
  // A real vector traces a segment of half-length |a|; a + i b with a perpendicular to b an
  // ellipse of semi-axes |a| and |b|; a brute-force maximum over the cycle for a general one.
  EXPECT_DOUBLE_EQ(peak_excursion(Eigen::Vector3cd(3.0, 4.0, 0.0)), 5.0);
  const Eigen::Vector3cd z(std::complex<double>(2.0, 0.0), std::complex<double>(0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(peak_excursion(z), 2.0);
  const Eigen::Vector3cd g(std::complex<double>(0.3, -1.2), std::complex<double>(0.7, 0.4),
                           std::complex<double>(-0.5, 0.9));
  double brute = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const std::complex<double> e = std::polar(1.0, kTwoPi * k / 200000.0);
    brute = std::max(brute, (g * e).real().norm());
  }
  EXPECT_NEAR(peak_excursion(g), brute, 1e-9);  // the grid's 1.6e-5 rad step: error ~1e-10
}

TEST(FrequencyResponse, PointingRowFollowsTheJointResponse) {
  // The pointing column is dp/dq H e_i's ellipse; at neutral dp/dq maps beta and gamma to the
  // two screen axes with unit gain and alpha to nothing, so it is at most the joints' norm.
  const LinearizedModel lin = linearize_at_rest(DynamicsModel(mean_parameters()), Vec::Zero());
  for (const FrequencyResponsePoint& r : frequency_response(lin, log_spaced_frequencies(0.5, 20, 50)))
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(r.pointing[i], peak_excursion(lin.pointing.cast<std::complex<double>>() * r.joint.col(i)), 0.0);
      EXPECT_LE(r.pointing[i], r.joint.col(i).norm() * (1 + 1e-12));
    }
}

TEST(FrequencyResponse, FrequencyRangesAreChecked) {
  const std::vector<double> f = log_spaced_frequencies(0.5, 20.0, 200);
  ASSERT_EQ(f.size(), 200u);
  EXPECT_EQ(f.front(), 0.5);
  EXPECT_EQ(f.back(), 20.0);
  EXPECT_NEAR(f[1] / f[0], std::pow(40.0, 1.0 / 199.0), 1e-12);
  EXPECT_THROW(log_spaced_frequencies(5.0, 5.0, 10), InputError);
  EXPECT_THROW(log_spaced_frequencies(10.0, 5.0, 10), InputError);
  EXPECT_THROW(log_spaced_frequencies(0.0, 5.0, 10), InputError);
  EXPECT_THROW(log_spaced_frequencies(-1.0, 5.0, 10), InputError);
  EXPECT_THROW(log_spaced_frequencies(1.0, std::nan(""), 10), InputError);
  EXPECT_THROW(log_spaced_frequencies(1.0, 5.0, 1), InputError);
}

}  // namespace
}  // namespace wristlab
