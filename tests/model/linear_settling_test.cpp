#include "wristlab/model/linear_settling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/simulator.hpp"

namespace wristlab {
namespace {

using Vec = Eigen::Vector3d;

Parameters with_tool(double mass_kg) {
  Parameters p = mean_parameters();
  p.tool.mass_kg = mass_kg;
  p.tool.com_m = Vec(0.0, -0.10, 0.0);
  return p;
}

// The largest distance, over samples every 0.01 s for 1 s, between the linear settling from
// q* + offset at rest and CVODE's integration of the full model under the same held torque.
double largest_deviation(const Parameters& p, const Vec& q_star, const Vec& offset) {
  const Vec tau = static_torque(DynamicsModel(p), q_star);
  const auto lin = linear_settling(DynamicsModel(p), tau, q_star + offset, 0.01);
  EXPECT_TRUE(lin.has_value());
  if (!lin) return INFINITY;
  SimulatorOptions o;
  o.t_end = 1.0;
  o.output_dt = 0.01;
  o.relative_tolerance = 1e-12;
  o.absolute_tolerance = 1e-14;
  const SimulationResult r = simulate(
      p, q_star + offset, Vec::Zero(), [&tau](double, const Vec&, const Vec&) { return tau; }, o);
  EXPECT_TRUE(r.ok()) << r.message;
  Vec q = q_star + offset, qd = Vec::Zero();
  double worst = 0.0;
  for (std::size_t k = 1; k < r.t.size(); ++k) {
    lin->advance(q, qd, r.t[k] - r.t[k - 1]);
    worst = std::max(worst, (q - r.q[k]).lpNorm<Eigen::Infinity>());
  }
  return worst;
}

TEST(LinearSettling, EquilibriumHoldsTheTorque) {
  for (const Parameters& p : {mean_parameters(), with_tool(0.5)}) {
    const Vec q_star(12 * kDeg, -20 * kDeg, 8 * kDeg);
    const auto lin = linear_settling(DynamicsModel(p), static_torque(DynamicsModel(p), q_star), q_star + Vec(1, -1, 1) * kDeg, 0.01);
    ASSERT_TRUE(lin.has_value());
    // Newton converges to rounding: angles of order 0.3 rad to a few ulp.
    EXPECT_LT((lin->equilibrium - q_star).lpNorm<Eigen::Infinity>(), 1e-13);
    EXPECT_GT(lin->min_stiffness, 0.0);
  }
}

// The linear motion is the full model's up to terms quadratic in the distance from q*: the
// deviation is small and grows four-fold when the offset doubles. A wrong equilibrium or system
// matrix would leave a first-order deviation (ratio 2). CVODE at rtol 1e-12 is accurate to
// ~1e-12 rad, far below the deviations compared (1e-4 rad).
TEST(LinearSettling, MatchesTheIntegratedModelToSecondOrder) {
  for (const Parameters& p : {mean_parameters(), with_tool(0.3)}) {
    const Vec q_star(5 * kDeg, 10 * kDeg, -12 * kDeg), direction(1.0, -0.5, 0.8);
    const double small = largest_deviation(p, q_star, 1.0 * kDeg * direction);
    const double twice = largest_deviation(p, q_star, 2.0 * kDeg * direction);
    // 1 deg away the motion is linear to about 1 % of the offset (gravity's curvature).
    EXPECT_LT(small, 0.02 * kDeg);
    EXPECT_GT(twice / small, 3.5) << small << " " << twice;
    EXPECT_LT(twice / small, 4.5) << small << " " << twice;
  }
}

// reach() bounds the later distance from q*: along the integrated motion from a state with an
// offset and a speed the distance stays below it, up to the neglected quadratic terms (a few
// per cent at 1 deg, hence the 5 %).
TEST(LinearSettling, ReachBoundsTheLaterDistance) {
  const Parameters p = mean_parameters();
  const Vec q_star(0.0, 15 * kDeg, 5 * kDeg), tau = static_torque(DynamicsModel(p), q_star);
  const Vec q0 = q_star + Vec(0.5, 0.3, -0.4) * kDeg, qd0(0.05, -0.1, 0.08);
  const auto lin = linear_settling(DynamicsModel(p), tau, q0, 0.01);
  ASSERT_TRUE(lin.has_value());
  const double bound = lin->reach(q0, qd0);
  EXPECT_GE(bound, (q0 - q_star).norm());
  SimulatorOptions o;
  o.t_end = 2.0;
  o.output_dt = 0.001;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  const SimulationResult r =
      simulate(p, q0, qd0, [&tau](double, const Vec&, const Vec&) { return tau; }, o);
  ASSERT_TRUE(r.ok()) << r.message;
  double farthest = 0.0;
  for (const Vec& q : r.q) farthest = std::max(farthest, (q - q_star).norm());
  EXPECT_LE(farthest, 1.05 * bound);
  EXPECT_GT(farthest, 0.2 * bound);  // and the bound is not vacuous
}

// Off the sample spacing (the last, shorter sample before t_end) advance() takes expm(A h):
// two half steps are one whole step, to rounding of states of order 1e-2.
TEST(LinearSettling, AdvanceComposes) {
  const Parameters p = mean_parameters();
  const Vec q_star(0.1, -0.2, 0.15);
  const auto lin = linear_settling(DynamicsModel(p), static_torque(DynamicsModel(p), q_star), q_star, 0.01);
  ASSERT_TRUE(lin.has_value());
  Vec q1 = q_star + Vec(0.01, -0.02, 0.005), qd1(0.03, 0.01, -0.02), q2 = q1, qd2 = qd1;
  lin->advance(q1, qd1, 0.01);
  lin->advance(q2, qd2, 0.005);
  lin->advance(q2, qd2, 0.005);
  EXPECT_LT((q1 - q2).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT((qd1 - qd2).lpNorm<Eigen::Infinity>(), 1e-13);
}

// The simulator switches at the first sample of the held torque whose reach is within the
// radius, not before: with a 0.5 kg tool the hand is still more than 1 deg out at T.
TEST(LinearSettling, SimulatorSwitchesAtTheFirstSampleWithinTheRadius) {
  const Parameters p = with_tool(0.5);
  const Vec q_star(10 * kDeg, -5 * kDeg, 8 * kDeg), tau = static_torque(DynamicsModel(p), q_star);
  const Vec q0 = q_star + Vec(4, -3, 2) * kDeg;
  SimulatorOptions o;
  o.t_end = 10.0;
  o.output_dt = 0.01;
  o.settling.enabled = true;
  o.settling.speed_threshold = 1e-5 * kDeg;
  o.settling.hold_s = 0.02;
  o.settling.held_torque = tau;
  o.settling.linear_radius = 1.0 * kDeg;
  const SimulationResult r =
      simulate(p, q0, Vec::Zero(), [&tau](double, const Vec&, const Vec&) { return tau; }, o);
  ASSERT_EQ(r.status, SimulationStatus::kSettled) << r.message;
  ASSERT_TRUE(std::isfinite(r.linear_from));
  const auto lin = linear_settling(DynamicsModel(p), tau, q0, 0.01);
  ASSERT_TRUE(lin.has_value());
  for (std::size_t k = 0; k < r.t.size() && r.t[k] <= r.linear_from; ++k) {
    const double reach = lin->reach(r.q[k], r.qd[k]);
    if (r.t[k] < r.linear_from) EXPECT_GT(reach, o.settling.linear_radius) << r.t[k];
    else EXPECT_LE(reach, o.settling.linear_radius);
  }
  EXPECT_GT(r.linear_from, 0.0);
  // The settled posture is the equilibrium, to the distance the rule leaves (1e-5 deg/s).
  EXPECT_LT((r.q.back() - q_star).lpNorm<Eigen::Infinity>(), 1e-5 * kDeg);
}

TEST(LinearSettling, RefusesWhatItCannotTrust) {
  const Parameters p = mean_parameters();
  EXPECT_FALSE(linear_settling(DynamicsModel(p), Vec(NAN, 0, 0), Vec::Zero(), 0.01));
  EXPECT_FALSE(linear_settling(DynamicsModel(p), Vec::Zero(), Vec::Zero(), 0.0));
  Parameters unstable = p;
  unstable.K = -p.K;  // a pushing spring: no stable rest
  EXPECT_FALSE(linear_settling(DynamicsModel(unstable), static_torque(DynamicsModel(unstable), Vec::Zero()), Vec::Zero(), 0.01));
}

}  // namespace
}  // namespace wristlab
