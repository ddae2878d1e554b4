#include "wristlab/study/stochastic_plant.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"

namespace wristlab {

WristPlant wrist_plant(const DynamicsModel& model, const Eigen::Vector3d& q0, double dt_s, double tau_muscle_s) {
  if (!(dt_s > 0.0) || !(tau_muscle_s > 0.0)) throw InputError("wrist_plant: dt_s and tau_muscle_s must be > 0");
  WristPlant p;
  p.linear = linearize_at_rest(model, q0);
  p.dt_s = dt_s;
  p.tau_muscle_s = tau_muscle_s;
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

namespace {

using Jacobian912 = Eigen::Matrix<double, 9, 12>;

// The continuous right-hand side f(x, u) and, with J, its Jacobian d f / d(x, u) (9 x 12).
WristState wrist_rhs(const DynamicsModel& model, const WristPlant& plant, const WristState& x, const Eigen::Vector3d& u,
                     Jacobian912* J) {
  const Eigen::Vector3d q = plant.linear.posture + x.head<3>();
  const Eigen::Vector3d qd = x.segment<3>(3);
  const Eigen::Vector3d tau = x.tail<3>();
  const Eigen::Vector3d torque = plant.linear.holding_torque + tau;
  ForwardAccelerationDerivatives fd;
  if (J) fd = forward_acceleration_derivatives(model, q, qd, torque);
  else fd.qdd = forward_acceleration(model, q, qd, torque);
  WristState f;
  f << qd, fd.qdd, (u - tau) / plant.tau_muscle_s;
  if (J) {
    J->setZero();
    J->block<3, 3>(0, 3).setIdentity();
    J->block<3, 6>(3, 0) = fd.d_state;
    J->block<3, 3>(3, 6) = fd.d_torque;
    J->block<3, 3>(6, 6) = -Eigen::Matrix3d::Identity() / plant.tau_muscle_s;
    J->block<3, 3>(6, 9) = Eigen::Matrix3d::Identity() / plant.tau_muscle_s;
  }
  return f;
}

int substeps(const WristPlant& plant) {
  return std::max(1, static_cast<int>(std::ceil(plant.dt_s / kWristMaxSubstep_s - 1e-9)));
}

// RK4 over dt in substeps; with D, the Jacobian of the step, d next / d(x, u) (9 x 12).
WristState rk4_step(const DynamicsModel& model, const WristPlant& plant, const WristState& x0, const Eigen::Vector3d& u,
                    Jacobian912* D) {
  const int n = substeps(plant);
  const double h = plant.dt_s / n;
  WristState x = x0;
  // dz/dz0 of the stage states: [dx/d(x0, u); du/d(x0, u) = [0 I]].
  Jacobian912 Dx;
  if (D) Dx << Eigen::Matrix<double, 9, 9>::Identity(), Eigen::Matrix<double, 9, 3>::Zero();
  Eigen::Matrix<double, 3, 12> Du = Eigen::Matrix<double, 3, 12>::Zero();
  Du.rightCols<3>().setIdentity();
  Jacobian912 J1, J2, J3, J4;
  auto chain = [&Du](const Jacobian912& J, const Jacobian912& dstage) {
    // d f(stage(z0)) / d z0 = J_x dstage + J_u du/dz0
    return Jacobian912(J.leftCols<9>() * dstage + J.rightCols<3>() * Du);
  };
  for (int s = 0; s < n; ++s) {
    const WristState k1 = wrist_rhs(model, plant, x, u, D ? &J1 : nullptr);
    const WristState x2 = x + 0.5 * h * k1;
    const WristState k2 = wrist_rhs(model, plant, x2, u, D ? &J2 : nullptr);
    const WristState x3 = x + 0.5 * h * k2;
    const WristState k3 = wrist_rhs(model, plant, x3, u, D ? &J3 : nullptr);
    const WristState x4 = x + h * k3;
    const WristState k4 = wrist_rhs(model, plant, x4, u, D ? &J4 : nullptr);
    if (D) {
      const Jacobian912 d1 = chain(J1, Dx);
      const Jacobian912 d2 = chain(J2, Jacobian912(Dx + 0.5 * h * d1));
      const Jacobian912 d3 = chain(J3, Jacobian912(Dx + 0.5 * h * d2));
      const Jacobian912 d4 = chain(J4, Jacobian912(Dx + h * d3));
      Dx += (h / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
    }
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if (D) *D = Dx;
  return x;
}

}  // namespace

WristState wrist_step(const DynamicsModel& model, const WristPlant& plant, const WristState& x, const Eigen::Vector3d& u) {
  return rk4_step(model, plant, x, u, nullptr);
}

WristStep wrist_step_linearized(const DynamicsModel& model, const WristPlant& plant, const WristState& x,
                                const Eigen::Vector3d& u) {
  Jacobian912 D;
  WristStep s;
  s.next = rk4_step(model, plant, x, u, &D);
  s.A = D.leftCols<9>();
  s.B = D.rightCols<3>();
  return s;
}

WristState nonlinear_rest_state(const DynamicsModel& model, const WristPlant& plant, const Eigen::Vector3d& q) {
  WristState x = WristState::Zero();
  x.head<3>() = q - plant.linear.posture;
  x.tail<3>() = static_torque<double>(model, q) - plant.linear.holding_torque;
  return x;
}

Eigen::Matrix<double, 9, 1> rest_state(const WristPlant& plant, const Eigen::Vector3d& q) {
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  const Eigen::Vector3d dq = q - plant.linear.posture;
  x.head<3>() = dq;
  x.tail<3>() = plant.linear.K * dq;
  return x;
}

PredictedMovement plant_movement(const WristPlant& plant, const Eigen::MatrixXd& states) {
  PredictedMovement mv;
  mv.path = MovementPath::kFree;
  for (Eigen::Index t = 0; t < states.cols(); ++t) {
    mv.t.push_back(static_cast<double>(t) * plant.dt_s);
    mv.q.push_back(plant.linear.posture + states.col(t).head<3>());
    mv.qd.push_back(states.col(t).segment<3>(3));
    mv.tau.push_back(plant.linear.holding_torque + states.col(t).segment<3>(6));
  }
  return mv;
}

}  // namespace wristlab
