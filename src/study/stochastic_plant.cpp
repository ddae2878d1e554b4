#include "wristlab/study/stochastic_plant.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "wristlab/common/error.hpp"

namespace wristlab {

WristPlant wrist_plant(const DynamicsModel& model, const Eigen::Vector3d& q0, double dt_s, double tau_muscle_s) {
  if (!(dt_s > 0.0) || !(tau_muscle_s > 0.0)) throw InputError("wrist_plant: dt_s and tau_muscle_s must be > 0");
  WristPlant p;
  p.linear = linearize_at_rest(model, q0);
  p.dt_s = dt_s;
  const Eigen::Matrix3d Minv = p.linear.M.inverse();
  // The continuous system and its input, as one 12 x 12 generator: exp([[Ac, Bc], [0, 0]] dt)
  // = [[A, B], [0, I]] for a command held over the step.
  Eigen::Matrix<double, 12, 12> G = Eigen::Matrix<double, 12, 12>::Zero();
  G.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  G.block<3, 3>(3, 0) = -Minv * p.linear.K;
  G.block<3, 3>(3, 3) = -Minv * p.linear.B;
  G.block<3, 3>(3, 6) = Minv;
  G.block<3, 3>(6, 6) = -Eigen::Matrix3d::Identity() / tau_muscle_s;
  G.block<3, 3>(6, 9) = Eigen::Matrix3d::Identity() / tau_muscle_s;
  const Eigen::Matrix<double, 12, 12> E = (G * dt_s).exp();
  p.A = E.block<9, 9>(0, 0);
  p.B = E.block<9, 3>(0, 9);
  return p;
}

Eigen::Matrix<double, 9, 1> rest_state(const WristPlant& plant, const Eigen::Vector3d& q) {
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  const Eigen::Vector3d dq = q - plant.linear.posture;
  x.head<3>() = dq;
  x.tail<3>() = plant.linear.K * dq;
  return x;
}

}  // namespace wristlab
