#include "wristlab/study/free_trajectory.hpp"

#include <cmath>
#include <memory>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/pointing_kernel.hpp"
#include "wristlab/model/trajectory.hpp"
#include "wristlab/numerics/local_function.hpp"
#include "wristlab/numerics/scalar_search.hpp"
#include "wristlab/study/interaction_plan.hpp"

namespace wristlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <int NIn, int NOut, bool SecondOrder = true, class F>
std::shared_ptr<const LocalFunction> local(F f, bool affine = false) {
  return std::make_shared<AutoDiffFunction<NIn, NOut, F, SecondOrder>>(std::move(f), affine);
}

// The states and controls, z per collocation point:
//   torque        (q, qdot | qddot)
//   jerk          (q, qdot, qddot | jerk)
//   torque change (q, qdot, tau | taudot)
// The running cost of each problem, on z = (q, qdot, qddot) or (q, qdot, qddot, jerk).
std::shared_ptr<const LocalFunction> running_cost(const DynamicsModel* m, FreeTrajectoryCost c,
                                                  bool two_dof) {
  switch (c) {
    case FreeTrajectoryCost::kTorque: {
      // |tau|^2 with tau = M(q) qddot + h(q, qdot) affine in qddot (the last three inputs): the
      // squared-residual form takes second derivatives over (q, qdot) only, and the mixed
      // (q, qddot) block from M(q) in first-order duals.
      const auto residual = [m, two_dof](const auto& z, auto& r) {
        using S = typename std::decay_t<decltype(z)>::Scalar;
        const Eigen::Matrix<S, 3, 1> q = z.template segment<3>(0), qd = z.template segment<3>(3),
                                     qdd = z.template segment<3>(6);
        r = inverse_dynamics_total(*m, q, qd, qdd);
        if (two_dof) r[0] = S(0.0);
      };
      const auto coefficient = [m, two_dof](const auto& x, auto& a) {
        using S = typename std::decay_t<decltype(x)>::Scalar;
        const Eigen::Matrix<S, 3, 1> q = x.template head<3>();
        a = mass_matrix(*m, q);
        if (two_dof) a.row(0).setConstant(S(0.0));
      };
      return std::make_shared<SquaredResidualFunction<9, 3, 6, decltype(residual), decltype(coefficient)>>(
          residual, coefficient);
    }
    case FreeTrajectoryCost::kTorqueChange:
    case FreeTrajectoryCost::kJerk:
      // z = (q, qdot, tau, taudot) or (q, qdot, qddot, jerk): the cost is the control's square,
      // a constant quadratic.
      return std::make_shared<InputSquaresFunction<12>>(two_dof ? std::vector<int>{10, 11}
                                                                : std::vector<int>{9, 10, 11});
  }
  throw InputError("free trajectory: unknown cost");
}

// qddot of the plan's model from (q, qdot, tau): M^-1 (tau - tau(q, qdot, 0)) for the full model;
// for two_dof the FE/RUD rows with alpha held at 0 (the 2 x 2 block of M), and alpha_ddot = 0.
template <class S>
Eigen::Matrix<S, 3, 1> plan_acceleration(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q,
                                         const Eigen::Matrix<S, 3, 1>& qd,
                                         const Eigen::Matrix<S, 3, 1>& tau, bool two_dof) {
  const Eigen::Matrix<S, 3, 3> M = mass_matrix(m, q);
  const Eigen::Matrix<S, 3, 1> r = tau - inverse_dynamics_total(m, q, qd, Eigen::Matrix<S, 3, 1>::Zero().eval());
  Eigen::Matrix<S, 3, 1> a;
  if (two_dof) {
    const S det = M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
    a << S(0.0), (M(2, 2) * r[1] - M(1, 2) * r[2]) / det, (M(1, 1) * r[2] - M(2, 1) * r[1]) / det;
    return a;
  }
  // Cramer's rule (M is symmetric positive definite, well conditioned in the wrist's range).
  const Eigen::Matrix<S, 3, 1> c0 = M.col(0), c1 = M.col(1), c2 = M.col(2);
  const S det = c0.dot(c1.cross(c2));
  a << r.dot(c1.cross(c2)) / det, c0.dot(r.cross(c2)) / det, c0.dot(c1.cross(r)) / det;
  return a;
}

// d plan_acceleration / d tau, the plan's M^-1 (q) by the same Cramer's rule (rows of the
// cofactors over det); for two_dof the inverse of the FE/RUD block, PS row and column zero.
template <class S>
Eigen::Matrix<S, 3, 3> plan_inverse_mass(const DynamicsModel& m, const Eigen::Matrix<S, 3, 1>& q, bool two_dof) {
  const Eigen::Matrix<S, 3, 3> M = mass_matrix(m, q);
  Eigen::Matrix<S, 3, 3> w;
  if (two_dof) {
    const S det = M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
    w.row(0).setConstant(S(0.0));
    w(1, 0) = w(2, 0) = S(0.0);
    w(1, 1) = M(2, 2) / det;
    w(1, 2) = -M(1, 2) / det;
    w(2, 1) = -M(2, 1) / det;
    w(2, 2) = M(1, 1) / det;
    return w;
  }
  const Eigen::Matrix<S, 3, 1> c0 = M.col(0), c1 = M.col(1), c2 = M.col(2);
  const S det = c0.dot(c1.cross(c2));
  w.row(0) = (c1.cross(c2) / det).transpose();
  w.row(1) = (c2.cross(c0) / det).transpose();
  w.row(2) = (c0.cross(c1) / det).transpose();
  return w;
}

// d/dt (q, qdot, tau) = (qdot, plan_acceleration(q, qdot, tau), taudot) on z = (q, qdot, tau,
// taudot): only the middle rows are nonlinear, and they do not depend on taudot, so AD runs on
// those 9 inputs only, and second-order AD on (q, qdot) alone (affine in tau).
struct PlanAcceleration {
  const DynamicsModel* m;
  bool two_dof;
  template <class X, class Y>
  void operator()(const X& x, Y& y) const {
    using S = typename X::Scalar;
    const Eigen::Matrix<S, 3, 1> q = x.template segment<3>(0), qd = x.template segment<3>(3),
                                 tau = x.template segment<3>(6);
    y = plan_acceleration(*m, q, qd, tau, two_dof);
  }
};

// The acceleration is affine in tau: its coefficient M^-1 (q), on x = (q, qdot).
struct PlanInverseMass {
  const DynamicsModel* m;
  bool two_dof;
  template <class X, class A>
  void operator()(const X& x, A& a) const {
    using S = typename X::Scalar;
    const Eigen::Matrix<S, 3, 1> q = x.template head<3>();
    a = plan_inverse_mass(*m, q, two_dof);
  }
};

class TorqueStateDynamics final : public LocalFunction {
 public:
  TorqueStateDynamics(const DynamicsModel* m, bool two_dof)
      : acc_(PlanAcceleration{m, two_dof}, PlanInverseMass{m, two_dof}) {}
  int inputs() const override { return 12; }
  int outputs() const override { return 9; }
  void evaluate(const double* z, double* y, double* jacobian) const override {
    double a[3], Ja[27];
    acc_.evaluate(z, a, jacobian ? Ja : nullptr);
    for (int i = 0; i < 3; ++i) {
      y[i] = z[3 + i];
      y[3 + i] = a[i];
      y[6 + i] = z[9 + i];
    }
    if (!jacobian) return;
    Eigen::Map<Eigen::Matrix<double, 9, 12>> J(jacobian);
    J.setZero();
    for (int i = 0; i < 3; ++i) {
      J(i, 3 + i) = 1.0;
      J(6 + i, 9 + i) = 1.0;
    }
    J.block<3, 9>(3, 0) = Eigen::Map<const Eigen::Matrix<double, 3, 9>>(Ja);
  }
  bool weighted_hessian(const double* z, const double* weights, double* hessian) const override {
    Eigen::Matrix<double, 9, 9> Ha;
    if (!acc_.weighted_hessian(z, weights + 3, Ha.data())) return false;
    Eigen::Map<Eigen::Matrix<double, 12, 12>> H(hessian);
    H.setZero();
    H.block<9, 9>(0, 0) = Ha;
    return true;
  }

 private:
  // Second derivatives over (q, qdot) only: the acceleration is affine in tau.
  AffineTailFunction<9, 3, 6, PlanAcceleration, PlanInverseMass> acc_;
};

// The chain of integrators: d/dt (q, qdot[, qddot]) = (qdot, qddot[, jerk]).
std::shared_ptr<const LocalFunction> plan_dynamics(const DynamicsModel* m, FreeTrajectoryCost c, bool two_dof) {
  if (c == FreeTrajectoryCost::kTorqueChange) return std::make_shared<TorqueStateDynamics>(m, two_dof);
  if (c == FreeTrajectoryCost::kJerk)
    return local<12, 9>([](const auto& z, auto& y) { y = z.template segment<9>(3); }, true);
  return local<9, 6>([](const auto& z, auto& y) { y = z.template segment<6>(3); }, true);
}

// At T: screen(q(T)) = the target's screen point; with the torque as a state (torque change)
// also tau(T) = K q(T) + g(q(T)), the holding torque (TorqueRows = 3, or 2 for FE/RUD only).
template <int NZ, int TorqueRows>
struct FinalConstraint {
  const DynamicsModel* m;
  Eigen::Vector2d screen;
  template <class Z, class Y>
  void operator()(const Z& z, Y& y) const {
    using S = typename Z::Scalar;
    const Eigen::Matrix<S, 3, 1> q = z.template head<3>();
    const Eigen::Matrix<S, 2, 1> s = screen_point_of(q);
    y[0] = s[0] - screen[0];
    y[1] = s[1] - screen[1];
    if constexpr (TorqueRows > 0) {
      const Eigen::Matrix<S, 3, 1> hold = static_torque(*m, q);
      for (int i = 0; i < TorqueRows; ++i) {
        const int row = 3 - TorqueRows + i;
        y[2 + i] = z[6 + row] - hold[row];
      }
    }
  }
};

std::shared_ptr<const LocalFunction> final_constraint(const DynamicsModel* m, const Eigen::Vector2d& screen,
                                                      FreeTrajectoryCost c, bool two_dof) {
  switch (c) {
    case FreeTrajectoryCost::kTorque:
      return std::make_shared<AutoDiffFunction<9, 2, FinalConstraint<9, 0>>>(FinalConstraint<9, 0>{m, screen});
    case FreeTrajectoryCost::kJerk:
      return std::make_shared<AutoDiffFunction<12, 2, FinalConstraint<12, 0>>>(FinalConstraint<12, 0>{m, screen});
    case FreeTrajectoryCost::kTorqueChange:
      if (two_dof)
        return std::make_shared<AutoDiffFunction<12, 4, FinalConstraint<12, 2>>>(FinalConstraint<12, 2>{m, screen});
      return std::make_shared<AutoDiffFunction<12, 5, FinalConstraint<12, 3>>>(FinalConstraint<12, 3>{m, screen});
  }
  throw InputError("free trajectory: unknown cost");
}

// s''' of the minimum-jerk profile [1/s^3].
double minimum_jerk_third(double t, double T) {
  const double u = std::clamp(t / T, 0.0, 1.0);
  return (60.0 - 360.0 * u + 360.0 * u * u) / (T * T * T);
}

}  // namespace

FreeTrajectoryOptions free_trajectory_defaults(FreeTrajectoryCost cost) {
  FreeTrajectoryOptions o;
  // From the convergence test (tests/study/free_trajectory_test.cpp): the largest Delta-PS
  // change on doubling N over the 72 targets is 5.6e-4 deg (torque), 1.2e-4 deg (torque change).
  switch (cost) {
    case FreeTrajectoryCost::kTorque:
      o.intervals = 50;
      o.grading = 0.5;
      break;
    case FreeTrajectoryCost::kTorqueChange: o.intervals = 30; break;
    case FreeTrajectoryCost::kJerk: o.intervals = 20; break;
  }
  return o;
}

std::optional<Eigen::Vector3d> nearest_pointing_posture(const Target& target) {
  const auto norm2 = [&](double alpha) {
    const auto q = posture_for_screen_point(alpha, target.screen);
    return q ? q->squaredNorm() : kInf;
  };
  ScanOptions so;
  so.scan_points = 181;
  so.x_tolerance = 1e-13;
  const ScalarMinimum m = minimize_scalar_global(norm2, -90.0 * kDeg, 90.0 * kDeg, so);
  if (!m.summary.ok()) return std::nullopt;
  return posture_for_screen_point(m.x, target.screen);
}

void FreeTrajectory::sample(const DynamicsModel& m, double time, Eigen::Vector3d& q, Eigen::Vector3d& qd,
                            Eigen::Vector3d& qdd) const {
  const Eigen::VectorXd x = solution.state(time);
  q = x.segment<3>(0);
  qd = x.segment<3>(3);
  switch (cost_kind) {
    case FreeTrajectoryCost::kTorque: qdd = solution.control(time); break;
    case FreeTrajectoryCost::kJerk: qdd = x.segment<3>(6); break;
    case FreeTrajectoryCost::kTorqueChange: {
      const Eigen::Vector3d tau = x.segment<3>(6);
      qdd = plan_acceleration(m, q, qd, tau, plan == FreeTrajectoryPlan::kTwoDof);
      break;
    }
  }
}

Eigen::Vector3d FreeTrajectory::torque(const DynamicsModel& m, double time) const {
  Eigen::Vector3d tau;
  if (cost_kind == FreeTrajectoryCost::kTorqueChange) {
    tau = solution.state(time).segment<3>(6);
  } else {
    Eigen::Vector3d q, qd, qdd;
    sample(m, time, q, qd, qdd);
    tau = inverse_dynamics_total(m, q, qd, qdd);
  }
  if (plan == FreeTrajectoryPlan::kTwoDof) tau[0] = ps_baseline_torque(m);
  return tau;
}

FreeTrajectoryProblem free_trajectory_problem(const Parameters& p, const Target& target, FreeTrajectoryCost cost,
                                              const FreeTrajectoryOptions& o) {
  if (!(o.duration_s > 0.0)) throw InputError("free trajectory: duration_s must be positive");
  const bool two_dof = o.plan == FreeTrajectoryPlan::kTwoDof;
  const int nx = cost == FreeTrajectoryCost::kTorque ? 6 : 9, nz = nx + 3;
  FreeTrajectoryProblem out;
  out.model = std::make_shared<const DynamicsModel>(p);
  const DynamicsModel& model = *out.model;

  // The warm start's final posture: the nearest pointing posture, or the 2-DOF plan's.
  const std::optional<Eigen::Vector3d> q_end =
      two_dof ? posture_for_screen_point(0.0, target.screen) : nearest_pointing_posture(target);
  if (!q_end) throw InputError("free trajectory: no posture points at the target");
  const Eigen::Vector3d qf0 = *q_end;

  OptimalControlProblem& ocp = out.problem;
  ocp.states = nx;
  ocp.controls = 3;
  ocp.duration = o.duration_s;
  ocp.dynamics = plan_dynamics(&model, cost, two_dof);
  ocp.running_cost = running_cost(&model, cost, two_dof);
  ocp.final_constraint = final_constraint(&model, target.screen, cost, two_dof);
  // Path bounds: the joint limits on q; with two_dof, every PS entry (angle, rates, torque) at 0.
  const Eigen::Vector3d lim(o.ps_limit_deg * kDeg, o.fe_limit_deg * kDeg, o.rud_limit_deg * kDeg);
  ocp.lower = Eigen::VectorXd::Constant(nz, -kInf);
  ocp.upper = Eigen::VectorXd::Constant(nz, kInf);
  ocp.lower.head<3>() = -lim;
  ocp.upper.head<3>() = lim;
  if (two_dof)
    for (int k = 0; k < nz; k += 3) ocp.lower[k] = ocp.upper[k] = 0.0;
  ocp.initial_lower = ocp.lower;
  ocp.initial_upper = ocp.upper;
  ocp.final_lower = ocp.lower;
  ocp.final_upper = ocp.upper;
  // Rest at neutral at t = 0 and rest at T; qddot = 0 at both ends where the problem asks for it
  // (a state for jerk, the control for torque; for torque change the torque at the holding
  // torque, which is the same, at T by the final constraint).
  const auto fix = [](Eigen::VectorXd& lo, Eigen::VectorXd& hi, int at, const Eigen::Vector3d& v) {
    lo.segment<3>(at) = v;
    hi.segment<3>(at) = v;
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  fix(ocp.initial_lower, ocp.initial_upper, 0, zero);
  fix(ocp.initial_lower, ocp.initial_upper, 3, zero);
  fix(ocp.final_lower, ocp.final_upper, 3, zero);
  if (cost == FreeTrajectoryCost::kJerk || (cost == FreeTrajectoryCost::kTorque && o.zero_end_acceleration)) {
    fix(ocp.initial_lower, ocp.initial_upper, 6, zero);
    fix(ocp.final_lower, ocp.final_upper, 6, zero);
  }
  if (cost == FreeTrajectoryCost::kTorqueChange) {
    Eigen::Vector3d tau0 = static_torque(model, zero);
    if (two_dof) tau0[0] = 0.0;
    fix(ocp.initial_lower, ocp.initial_upper, 6, tau0);
  }

  // Warm start: the minimum-jerk path to qf0.
  const double T = o.duration_s;
  const auto plan_torque = [two_dof, T, qf0, m = out.model](double t) {
    const MinimumJerkProfile s = minimum_jerk_profile(t, T);
    Eigen::Vector3d tau = inverse_dynamics_total(*m, Eigen::Vector3d(s.s * qf0), Eigen::Vector3d(s.sd * qf0),
                                                 Eigen::Vector3d(s.sdd * qf0));
    if (two_dof) tau[0] = 0.0;
    return tau;
  };
  out.guess = [nz, T, qf0, cost, plan_torque](double t) {
    const MinimumJerkProfile s = minimum_jerk_profile(t, T);
    Eigen::VectorXd z(nz);
    z.segment<3>(0) = s.s * qf0;
    z.segment<3>(3) = s.sd * qf0;
    z.segment<3>(6) = s.sdd * qf0;
    if (cost == FreeTrajectoryCost::kJerk) z.segment<3>(9) = minimum_jerk_third(t, T) * qf0;
    if (cost == FreeTrajectoryCost::kTorqueChange) {
      const double dt = 1e-6 * T;
      z.segment<3>(6) = plan_torque(t);
      z.segment<3>(9) = (plan_torque(std::min(t + dt, T)) - plan_torque(std::max(t - dt, 0.0))) /
                        (std::min(t + dt, T) - std::max(t - dt, 0.0));
    }
    return z;
  };
  return out;
}

FreeTrajectory solve_free_trajectory(const Parameters& p, const Target& target, FreeTrajectoryCost cost,
                                     const FreeTrajectoryOptions& o) {
  const FreeTrajectoryProblem fp = free_trajectory_problem(p, target, cost, o);
  const DynamicsModel& model = *fp.model;
  CollocationOptions co;
  co.intervals = o.intervals;
  co.transcription = o.transcription;
  co.grading = o.grading;
  SparseNlpOptions so = o.nlp;
  so.hessian = o.hessian;
  // Newton's first attempt: damped steps for min_torque (whole ones diverge at 10 of the 72
  // targets, measured: its Hessian, 2 J^T J + 2 sum r_i d2 r_i, need not be positive far from the
  // answer; damped: 5.2 iterations on average), whole steps for the others (damped ones take 13
  // and more iterations for min_torque_change; whole: 4.4).
  so.newton_whole_steps = cost == FreeTrajectoryCost::kTorque ? 0 : 10;
  // min_torque: the descent attempt first. The damped one stalled at 2 of the 72 targets (335,
  // 340 deg: at a point where the KKT residual has a local minimum that is not zero; the whole
  // steps diverged there too, and Ipopt answered); the descent attempt converges at all 72 in
  // 5.3 iterations on average, to the same answers (1.5e-7 deg from Ipopt's at those two).
  // min_torque_change keeps whole steps first (the descent attempt takes 16.8 iterations).
  so.newton_descent_first = cost == FreeTrajectoryCost::kTorque;
  const OptimalControlResult r = solve_optimal_control(fp.problem, fp.guess, co, so);

  FreeTrajectory tr;
  tr.cost_kind = cost;
  tr.plan = o.plan;
  tr.solution = r.trajectory;
  tr.cost = r.cost;
  tr.summary = r.summary;
  tr.max_violation = r.max_violation;
  for (double t : r.trajectory.t) {
    Eigen::Vector3d q, qd, qdd;
    tr.sample(model, t, q, qd, qdd);
    tr.t.push_back(t);
    tr.q.push_back(q);
    tr.qd.push_back(qd);
    tr.qdd.push_back(qdd);
    tr.tau.push_back(tr.torque(model, t));
  }
  return tr;
}

Prediction predict_free_trajectory(const Parameters& p, const Target& target, FreeTrajectoryCost cost,
                                   const FreeTrajectoryOptions& o, FreeTrajectory* trajectory) {
  Prediction pred;
  FreeTrajectory tr = solve_free_trajectory(p, target, cost, o);
  pred.cost = tr.cost;
  pred.solver = tr.summary;
  pred.diagnostics["constraint_violation"] = tr.max_violation;
  const Eigen::Vector3d q_end = tr.q.back();
  pred.diagnostics["path_distance_from_minimum_jerk_deg"] =
      largest_distance_from_minimum_jerk(predicted_movement(tr)) / kDeg;
  if (!tr.summary.ok()) {
    pred.status = PredictionStatus::kFailed;
    pred.reason = "ipopt: " + tr.summary.message;  // a Newton failure ends in Ipopt
    if (trajectory) *trajectory = std::move(tr);
    return pred;
  }
  if (o.plan == FreeTrajectoryPlan::kThreeDof) {
    pred.posture = q_end;
    pred.delta_ps = q_end[0];
    pred.pointing_error = angle_between(pointing_direction(q_end), target.direction);
    if (trajectory) *trajectory = std::move(tr);
    return pred;
  }

  // two_dof: the 3-DOF model under the planned FE/RUD torques, PS at its baseline, the planned
  // final posture's static torques held after T until the hand settles.
  const double T = o.duration_s;
  const DynamicsModel model(p);
  Eigen::Vector3d hold = static_torque(model, q_end);
  hold[0] = ps_baseline_torque(model);
  const SimulatorOptions so = o.settle.simulation(T, hold);
  const TorqueLaw law = [&](double t, const Eigen::Vector3d&, const Eigen::Vector3d&) {
    return t < T ? tr.torque(model, t) : hold;
  };
  thread_local Simulator simulator;
  const SimulationResult s = simulator.run(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), law, so);
  pred.diagnostics["planned_beta_deg"] = q_end[1] / kDeg;
  pred.diagnostics["planned_gamma_deg"] = q_end[2] / kDeg;
  pred.diagnostics["simulation_steps"] = static_cast<double>(s.steps);
  pred.diagnostics["settle_time_s"] = s.t.empty() ? 0.0 : s.t.back();
  if (trajectory) *trajectory = std::move(tr);
  return settled_prediction(s, target, std::move(pred));
}

PredictedMovement predicted_movement(const FreeTrajectory& tr) {
  PredictedMovement m;
  m.path = MovementPath::kFree;
  m.t = tr.t;
  m.q = tr.q;
  m.qd = tr.qd;
  m.tau = tr.tau;
  return m;
}

}  // namespace wristlab
