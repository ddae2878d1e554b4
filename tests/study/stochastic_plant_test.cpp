// The nonlinear wrist step of the stochastic control hypotheses (study/stochastic_plant.hpp):
// its Jacobians against central differences of the step itself, its rest states as fixed points,
// and its linearisation at rest against the zero-order-hold plant of the matrix exponential.
#include <gtest/gtest.h>

#include <cmath>

#include "wristlab/model/dynamics.hpp"
#include "wristlab/study/stochastic_plant.hpp"

namespace wristlab {
namespace {

// A state in mid-movement: away from rest in every joint, moving, with a filtered torque.
WristState moving_state() {
  WristState x;
  x << 0.3, -0.2, 0.15, 1.5, -2.0, 0.8, 0.05, -0.03, 0.02;
  return x;
}

// The mean parameters holding a tool with an off-axis centre of mass and a full inertia tensor
// (the general body of the kernel).
Parameters wrist_step_tool_parameters() {
  Parameters p = mean_parameters();
  p.tool.mass_kg = 0.25;
  p.tool.com_m = Eigen::Vector3d(0.012, -0.085, 0.02);
  p.tool.inertia_kg_m2 << 4e-4, 3e-5, -2e-5, 3e-5, 1e-4, 4e-5, -2e-5, 4e-5, 3.6e-4;
  return p;
}

TEST(WristStep, JacobiansAreTheCentralDifferencesOfTheStep) {
  for (bool tool : {false, true}) {
    const Parameters p = tool ? wrist_step_tool_parameters() : mean_parameters();
    const DynamicsModel model(p);
    const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), 0.025, 0.04);
    const WristState x = moving_state();
    const Eigen::Vector3d u(0.1, -0.05, 0.08);
    const WristStep s = wrist_step_linearized(model, plant, x, u);
    EXPECT_LT((s.next - wrist_step(model, plant, x, u)).cwiseAbs().maxCoeff(), 1e-15);
    // Central differences with h = 1e-6: truncation h^2 |F'''| ~ 1e-12 and rounding
    // eps |F| / h ~ 1e-10 on entries of order 1; 1e-7 of the largest entry leaves a margin of
    // 1000 and still catches a wrong term (the smallest nonzero entries are ~1e-4 of the largest).
    const double h = 1e-6;
    Eigen::Matrix<double, 9, 12> fd;
    for (int j = 0; j < 12; ++j) {
      WristState xp = x, xm = x;
      Eigen::Vector3d up = u, um = u;
      if (j < 9) xp[j] += h, xm[j] -= h;
      else up[j - 9] += h, um[j - 9] -= h;
      fd.col(j) = (wrist_step(model, plant, xp, up) - wrist_step(model, plant, xm, um)) / (2 * h);
    }
    const double scale = fd.cwiseAbs().maxCoeff();
    EXPECT_LT((s.A - fd.leftCols<9>()).cwiseAbs().maxCoeff(), 1e-7 * scale) << "tool " << tool;
    EXPECT_LT((s.B - fd.rightCols<3>()).cwiseAbs().maxCoeff(), 1e-7 * scale) << "tool " << tool;
  }
}

TEST(WristStep, RestStatesAreFixedPointsAndAtRestItIsTheZeroOrderHoldPlant) {
  const DynamicsModel model(mean_parameters());
  const WristPlant plant = wrist_plant(model, Eigen::Vector3d::Zero(), 0.025, 0.04);
  // A rest state under the command that the filter already holds stays put: the right-hand side
  // is zero in every RK4 stage (rounding of the torques, ~1e-16 N m, moves it by ~1e-15).
  const WristState rest = nonlinear_rest_state(model, plant, Eigen::Vector3d(0.4, -0.3, 0.2));
  const WristState next = wrist_step(model, plant, rest, rest.tail<3>());
  EXPECT_LT((next - rest).cwiseAbs().maxCoeff(), 1e-13);
  // At the start posture's rest the step's Jacobians are RK4's approximation of the exponential
  // of the linearised generator: per substep (|lambda| h)^5 / 120 relative, with |lambda| h <=
  // 0.3 (kWristMaxSubstep_s) ~2e-5, times 5 substeps: 1e-4 of the largest entry.
  const WristStep s = wrist_step_linearized(model, plant, WristState::Zero(), Eigen::Vector3d::Zero());
  EXPECT_LT((s.A - plant.A).cwiseAbs().maxCoeff(), 1e-4 * plant.A.cwiseAbs().maxCoeff());
  EXPECT_LT((s.B - plant.B).cwiseAbs().maxCoeff(), 1e-4 * plant.B.cwiseAbs().maxCoeff());
  EXPECT_LT(s.next.cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace wristlab
