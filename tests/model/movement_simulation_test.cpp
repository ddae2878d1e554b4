// Whole simulated movements: the torque series' interpolation and checks, a planned movement
// reproduced by its own inverse-dynamics torques, a held static torque keeping the hand still.
#include <gtest/gtest.h>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/movement_simulation.hpp"

namespace wristlab {
namespace {

TEST(TorqueSeries, IsLinearBetweenSamplesAndHeldOutside) {
  const TorqueSeries s{{0.0, 1.0, 3.0}, {{0, 0, 0}, {2, 4, -2}, {0, 0, 0}}};
  EXPECT_EQ(s.at(-1.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(s.at(0.5), Eigen::Vector3d(1, 2, -1));
  EXPECT_EQ(s.at(2.0), Eigen::Vector3d(1, 2, -1));
  EXPECT_EQ(s.at(7.0), Eigen::Vector3d(0, 0, 0));
}

TEST(TorqueSeries, ValidationNamesTheProblem) {
  EXPECT_EQ(validate(TorqueSeries{{0.0, 1.0}, {{0, 0, 0}, {0, 0, 0}}}), "");
  EXPECT_EQ(validate(TorqueSeries{{0.0}, {{0, 0, 0}}}), "a torque series needs at least two samples");
  EXPECT_EQ(validate(TorqueSeries{{0.0, 1.0}, {{0, 0, 0}}}),
            "a torque series needs as many torques (1) as times (2)");
  EXPECT_EQ(validate(TorqueSeries{{0.0, 0.0}, {{0, 0, 0}, {0, 0, 0}}}),
            "torque series sample 1: time must increase strictly");
  EXPECT_EQ(validate(TorqueSeries{{0.0, 1.0}, {{0, 0, 0}, {0, NAN, 0}}}), "torque series sample 1 is not finite");
}

TEST(MovementSimulation, PlannedMovementIsReproducedByItsInverseDynamicsTorques) {
  const Parameters p = mean_parameters();
  MovementSimulationOptions o;
  o.settle_s = 0.2;
  const Eigen::Vector3d q0(0.0, 0.0, 0.0), q1(0.2, -0.25, 0.1);
  const SimulatedMovement m = simulate_planned_movement(p, q0, q1, 0.5, o);
  ASSERT_EQ(m.t.size(), 701u);  // 1 ms samples over 0.7 s, both ends
  ASSERT_EQ(m.planned.size(), m.t.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < m.t.size(); ++k) worst = std::max(worst, (m.q[k] - m.planned[k]).cwiseAbs().maxCoeff());
  // Open-loop tracking error is of the order of the integrator tolerances (rtol 1e-8, atol 1e-10).
  EXPECT_LT(worst, 1e-6);
  // The recorded accelerations are the forward dynamics of the recorded torques: inverse
  // dynamics of the state gives those torques back to round-off.
  for (std::size_t k = 0; k < m.t.size(); k += 50)
    EXPECT_LT((inverse_dynamics_total(DynamicsModel(p), m.q[k], m.qd[k], m.qdd[k]) - m.tau[k]).norm(), 1e-12);
}

TEST(MovementSimulation, HeldStaticTorqueKeepsTheHandStill) {
  const Parameters p = mean_parameters();
  const Eigen::Vector3d q(0.1, -0.2, 0.15), tau = static_torque(DynamicsModel(p), q);
  MovementSimulationOptions o;
  o.settle_s = 0.5;
  const SimulatedMovement m = simulate_torque_series(p, q, TorqueSeries{{0.0, 0.5}, {tau, tau}}, o);
  EXPECT_TRUE(m.planned.empty());
  EXPECT_DOUBLE_EQ(m.t.back(), 1.0);
  EXPECT_LT((m.q.back() - q).norm(), 1e-8);  // at equilibrium; the integrator's atol is 1e-10
}

TEST(MovementSimulation, BadInputIsAnInputError) {
  const Parameters p = mean_parameters();
  MovementSimulationOptions o;
  o.settle_s = -1.0;
  EXPECT_THROW(simulate_planned_movement(p, {0, 0, 0}, {0.1, 0, 0}, 0.5, o), InputError);
  o.settle_s = 0.0;
  EXPECT_THROW(simulate_planned_movement(p, {0, 0, 0}, {0.1, 0, 0}, 0.0, o), InputError);
  EXPECT_THROW(simulate_torque_series(p, {0, 0, 0}, TorqueSeries{{0.0}, {{0, 0, 0}}}, o), InputError);
}

}  // namespace
}  // namespace wristlab
