// Motor noise (model/motor_noise.hpp): held samples of the stated SD, reproducible by seed, and a
// silent noise that leaves the open-loop integration bit for bit as it is without noise.
#include "wristlab/model/motor_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/study/predicted_movement.hpp"

namespace wristlab {
namespace {

TEST(MotorNoise, SamplesAreHeldAndHaveTheStatedSpread) {
  MotorNoise n;
  n.c_sdn = 0.1;
  n.sigma_nm = {0.0, 0.02, 0.0};
  n.noise_dt_s = 0.01;
  const double duration = 200.0;  // 20000 intervals
  const HeldNoise held(n, duration, 42);
  const Eigen::Vector3d tau(2.0, 0.0, -1.0);
  // Held: the same inside an interval, different across its boundary.
  EXPECT_EQ(held.apply(0.0101, tau), held.apply(0.0199, tau));
  EXPECT_NE(held.apply(0.0199, tau), held.apply(0.0201, tau));
  // SD over the intervals: c |tau_j| in alpha and gamma, sigma in beta. With 20000 samples the
  // SD's sampling error is SD / sqrt(2 * 20000) = 0.5 %; 3 % is six of them.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  const int m = 20000;
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector3d d = held.apply((k + 0.5) * n.noise_dt_s, tau) - tau;
    sum += d;
    sq += d.cwiseProduct(d);
  }
  const Eigen::Vector3d sd = (sq / m - (sum / m).cwiseProduct(sum / m)).cwiseSqrt();
  EXPECT_NEAR(sd[0], 0.2, 0.03 * 0.2);
  EXPECT_NEAR(sd[1], 0.02, 0.03 * 0.02);
  EXPECT_NEAR(sd[2], 0.1, 0.03 * 0.1);
  // Reproducible by seed, different for another.
  EXPECT_EQ(HeldNoise(n, duration, 42).apply(3.3, tau), held.apply(3.3, tau));
  EXPECT_NE(HeldNoise(n, duration, 43).apply(3.3, tau), held.apply(3.3, tau));
}

TEST(MotorNoise, BadSigmaListIsRefused) {
  MotorNoise n;
  n.sigma_nm = {0.1, 0.2};
  EXPECT_NE(n.validate().find("sigma_nm: 2 values"), std::string::npos) << n.validate();
  n.sigma_nm = {0.1, 0.2, 0.3};
  EXPECT_EQ(n.validate(), "");
  EXPECT_EQ(n.sigma(2), 0.3);
}

TEST(MotorNoise, SilentNoiseIsTheNoiseFreeIntegrationBitForBit) {
  const Parameters p = mean_parameters();
  const PredictedMovement m = minimum_jerk_movement_to(p, Eigen::Vector3d(0.05, -0.2, 0.1), 0.5);
  const TorqueSeries plan{m.t, m.tau};
  SimulatorOptions o;
  o.output_dt = 0.005;
  Simulator sim;
  MotorNoise silent;  // c_sdn = 0, sigma = 0
  const SimulationResult trial = simulate_noisy_trial(sim, p, Eigen::Vector3d::Zero(), plan, silent, 99, o);
  // The noise-free integration of the plan, with the same breakpoints.
  SimulatorOptions ref = o;
  ref.t_end = 0.5;
  ref.breakpoints = noise_breakpoints(silent.noise_dt_s, 0.5);
  const TorqueLaw law = [&plan](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) { return plan.at(t); };
  const SimulationResult free = Simulator().run(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), law, ref);
  ASSERT_TRUE(trial.ok()) << trial.message;
  ASSERT_EQ(trial.q.size(), free.q.size());
  for (std::size_t k = 0; k < trial.q.size(); ++k) {
    EXPECT_EQ(trial.t[k], free.t[k]);
    EXPECT_EQ(trial.q[k], free.q[k]) << "sample " << k;
  }
  // Open loop, the inverse-dynamics torques replayed reach the planned posture: the error is
  // the linear interpolation of the torque between the plan's 101 samples (5 ms apart) and
  // CVODE's tolerance; 1e-3 rad (0.06 deg) bounds both with room.
  EXPECT_LT((trial.q.back() - m.q.back()).norm(), 1e-3);
}

}  // namespace
}  // namespace wristlab
