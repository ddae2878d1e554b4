#include "wristlab/model/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;

Vec zero_torque(double, const Vec&, const Vec&) { return Vec::Zero(); }

double energy(const Parameters& p, const Vec& q, const Vec& qd) {
  return kinetic_energy(DynamicsModel(p), q, qd) + potential_energy(DynamicsModel(p), q);
}

double max_energy_drift(double rtol) {
  Parameters p = mean_parameters();
  p.B.setZero();
  SimulatorOptions o;
  o.t_end = 2.0;
  o.relative_tolerance = rtol;
  o.absolute_tolerance = rtol * 1e-2;
  const Vec q0(20 * kDeg, -15 * kDeg, 10 * kDeg), qd0(1.0, -0.5, 2.0);
  const SimulationResult r = simulate(p, q0, qd0, zero_torque, o);
  EXPECT_TRUE(r.ok()) << r.message;
  const double e0 = energy(p, q0, qd0);
  double drift = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) drift = std::max(drift, std::abs(energy(p, r.q[k], r.qd[k]) - e0));
  return drift;
}

TEST(Simulator, EnergyIsConservedWithoutDampingOrTorque) {
  // Energy of the motion ~0.05 J. BDF's global error is a modest multiple of rtol times the
  // solution scale; the drift must fall as the tolerance tightens.
  const double loose = max_energy_drift(1e-6), tight = max_energy_drift(1e-10);
  EXPECT_LT(tight, 1e-8);
  EXPECT_LT(tight, loose / 100.0) << "loose " << loose << " tight " << tight;
}

TEST(Simulator, EnergyBalanceWithDampingAndTorque) {
  // dE/dt = qd . (tau - B qd): E(t) - E(0) equals the integral of the right side, taken by
  // Simpson's rule on 0.1 ms samples (quadrature error ~1e-13 J here).
  const Parameters p = male_parameters();
  const TorqueLaw tau = [](double t, const Vec&, const Vec&) {
    return Vec(0.1 * std::sin(7 * t), -0.2 * std::cos(5 * t), -0.3 + 0.1 * std::sin(11 * t));
  };
  SimulatorOptions o;
  o.t_end = 1.0;
  o.output_dt = 1e-4;
  o.relative_tolerance = 1e-11;
  o.absolute_tolerance = 1e-13;
  const SimulationResult r = simulate(p, Vec(0.1, 0.2, -0.1), Vec::Zero(), tau, o);
  ASSERT_TRUE(r.ok()) << r.message;
  auto power = [&](std::size_t k) { return r.qd[k].dot(tau(r.t[k], r.q[k], r.qd[k]) - p.B * r.qd[k]); };
  const double e0 = energy(p, r.q[0], r.qd[0]);
  double integral = 0.0, max_error = 0.0, scale = 0.0;
  for (std::size_t k = 2; k < r.t.size(); k += 2) {
    integral += (r.t[k] - r.t[k - 2]) / 6.0 * (power(k - 2) + 4 * power(k - 1) + power(k));
    max_error = std::max(max_error, std::abs(energy(p, r.q[k], r.qd[k]) - e0 - integral));
    scale = std::max(scale, std::abs(integral));
  }
  EXPECT_GT(scale, 1e-3);  // the check is not vacuous: energy changes by millijoules
  EXPECT_LT(max_error, 1e-8);
}

TEST(Simulator, InverseForwardRoundTripReproducesTheMovement) {
  const Parameters p = mean_parameters();
  const MinimumJerkMovement plan(Vec::Zero(), Vec(10 * kDeg, -15 * kDeg, 8 * kDeg), 0.5);
  const TorqueLaw law = [&](double t, const Vec&, const Vec&) {
    const JointSample s = plan.sample(t);
    return inverse_dynamics(DynamicsModel(p), s.q, s.qd, s.qdd).total;
  };
  SimulatorOptions o;
  o.t_end = 1.5;
  o.breakpoints = {0.5};
  const SimulationResult r = simulate(p, Vec::Zero(), Vec::Zero(), law, o);
  ASSERT_TRUE(r.ok()) << r.message;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) worst = std::max(worst, (r.q[k] - plan.sample(r.t[k]).q).norm());
  // Open-loop replay: errors are the integrator's (rtol 1e-8 on ~0.3 rad), not amplified since
  // the system is damped and stable.
  EXPECT_LT(worst, 1e-6);
}

TEST(Simulator, BdfAndAdamsAgree) {
  const Parameters p = female_parameters();
  SimulatorOptions o;
  o.t_end = 1.0;
  const SimulationResult a = simulate(p, Vec(0.3, -0.2, 0.1), Vec::Zero(), zero_torque, o);
  o.method = IntegrationMethod::kAdams;
  const SimulationResult b = simulate(p, Vec(0.3, -0.2, 0.1), Vec::Zero(), zero_torque, o);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.t.size(), b.t.size());
  for (std::size_t k = 0; k < a.t.size(); ++k) EXPECT_LT((a.q[k] - b.q[k]).norm(), 1e-6);
}

TEST(Simulator, SettlingStopsAtRestAtTheStaticEquilibrium) {
  const Parameters p = mean_parameters();
  SimulatorOptions o;
  o.t_end = 10.0;
  o.settling.enabled = true;
  o.settling.speed_threshold = 1e-5;
  o.settling.hold_s = 0.05;
  const SimulationResult r = simulate(p, Vec(0.2, 0.1, -0.1), Vec::Zero(), zero_torque, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.status, SimulationStatus::kSettled);
  EXPECT_LT(r.t.back(), 5.0);
  // At rest, the stiffness and gravity torques balance: K q + g(q) = 0.
  EXPECT_LT(static_torque(DynamicsModel(p), r.q.back()).norm(), 1e-4);
}

TEST(Simulator, FailureIsReportedWithWhatAndWhen) {
  const TorqueLaw bad = [](double t, const Vec&, const Vec&) {
    return t < 0.3 ? Vec::Zero() : Vec::Constant(std::nan(""));
  };
  const SimulationResult r = simulate(mean_parameters(), Vec::Zero(), Vec::Zero(), bad, SimulatorOptions{});
  EXPECT_EQ(r.status, SimulationStatus::kFailed);
  // CVODE names the last time it reached; the right-hand side names where it failed.
  EXPECT_NE(r.message.find("integrator failed at t = 0.29"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("CV_RHSFUNC_FAIL (non-finite acceleration at t = 0.30"), std::string::npos)
      << r.message;
}

TEST(Simulator, InvalidOptionsAreRefused) {
  SimulatorOptions o;
  o.t_end = -1.0;
  EXPECT_THROW(simulate(mean_parameters(), Vec::Zero(), Vec::Zero(), zero_torque, o), InputError);
  o = SimulatorOptions{};
  o.relative_tolerance = 0.0;
  EXPECT_NE(validate(o).find("relative_tolerance"), std::string::npos);
}

TEST(Simulator, ReusedWorkspaceGivesIdenticalResults) {
  Simulator sim;
  SimulatorOptions o;
  o.t_end = 0.5;
  const Parameters p = mean_parameters();
  const SimulationResult a = sim.run(p, Vec(0.1, 0.1, 0.1), Vec::Zero(), zero_torque, o);
  o.method = IntegrationMethod::kAdams;
  sim.run(p, Vec(-0.2, 0.0, 0.3), Vec::Zero(), zero_torque, o);
  o.method = IntegrationMethod::kBdf;
  const SimulationResult b = sim.run(p, Vec(0.1, 0.1, 0.1), Vec::Zero(), zero_torque, o);
  ASSERT_EQ(a.q.size(), b.q.size());
  for (std::size_t k = 0; k < a.q.size(); ++k) EXPECT_EQ(a.q[k], b.q[k]);
}

}  // namespace
}  // namespace wristlab
