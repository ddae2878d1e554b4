#pragma once
/// \file study/free_trajectory.hpp
/// Free-trajectory hypotheses: the whole movement is optimal for a cost, not only its final
/// posture. A movement of duration T from rest at neutral to rest at a free final posture q_f
/// that points exactly at the target,
///
///     q(0) = 0, qdot(0) = 0, q(T) = q_f, qdot(T) = 0, screen(q_f) = target's screen point,
///
/// minimising one of
///  - torque        integral tau^T tau dt, tau the full 3-DOF inverse dynamics of q(t) (Eq. 2-2);
///                  qddot free at the ends unless zero_end_acceleration;
///  - torque change integral taudot^T taudot dt (Uno, Kawato and Suzuki 1989), qddot(0) =
///                  qddot(T) = 0, so the torque starts and ends at the static holding torques;
///  - jerk          integral qdddot^T qdddot dt, qddot(0) = qddot(T) = 0: the minimum-jerk
///                  straight line in joint space to the pointing posture nearest neutral.
/// Transcription (numerics/collocation.hpp): for torque and jerk the joint angles as a chain of
/// integrators, states (q, qdot) with control qddot, or states (q, qdot, qddot) with control the
/// jerk; their dynamics enter through inverse dynamics in the cost (an implicit form, so the
/// defects are linear). For torque change the torque is a state, its rate the control, and
/// qddot = M^-1 (tau - c - B qdot - K q - g) the defect's dynamics (the cost is then quadratic).
/// Exact first and second derivatives by AD of the model's dynamics kernel.
///
/// plan = "two_dof": the trajectory is optimal for the 2-DOF FE/RUD model with PS ignored (rows
/// 2-3 of Eq. 2-2 at alpha = alpha_dot = alpha_ddot = 0, as the interaction hypothesis plans),
/// ending at posture_for_screen_point(0, target); the 3-DOF model is then simulated with CVODE
/// under those FE/RUD torques and PS at its baseline torque, the planned final posture's static
/// torques held after T until the hand settles; Delta-PS is the settled PS angle.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/simulator.hpp"
#include "wristlab/numerics/collocation.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/interaction_plan.hpp"
#include "wristlab/study/predicted_movement.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {

/// The cost a free trajectory minimises.
enum class FreeTrajectoryCost {
  kTorque,        ///< min_torque
  kTorqueChange,  ///< min_torque_change
  kJerk,          ///< min_jerk_free
};

/// Which model the trajectory is optimal for.
enum class FreeTrajectoryPlan {
  kThreeDof,  ///< "three_dof": the full model; Delta-PS is alpha(T) (default)
  kTwoDof,    ///< "two_dof": FE/RUD only, then the 3-DOF model simulated (see the file comment)
};
constexpr std::array<Spelling<FreeTrajectoryPlan>, 2> option_spellings(FreeTrajectoryPlan) {
  return {{{FreeTrajectoryPlan::kThreeDof, "three_dof", "the full model; Delta-PS is alpha(T)"},
           {FreeTrajectoryPlan::kTwoDof, "two_dof", "FE/RUD only, then the 3-DOF model simulated to rest"}}};
}

/// Options of the free-trajectory hypotheses (TOML keys in brackets).
struct FreeTrajectoryOptions {
  double duration_s = 0.5;  ///< [duration_s] T [s]; Section 3.2.2: 0.5 s; (0, 100]
  /// [intervals] N of the collocation grid, >= 4; the defaults (free_trajectory_defaults) are
  /// set by the convergence test: Delta-PS within 1e-3 deg of the grid twice as fine at every
  /// one of the 72 targets.
  int intervals = 40;
  Transcription transcription = Transcription::kHermiteSimpson;  ///< [transcription]
  /// [grading] node spacing towards the ends (numerics/collocation.hpp), in [0, 0.95]: the
  /// qddot boundary layers of min_torque are resolved with fewer intervals.
  double grading = 0.0;
  FreeTrajectoryPlan plan = FreeTrajectoryPlan::kThreeDof;      ///< [plan]
  /// [zero_end_acceleration] min_torque only: also qddot(0) = qddot(T) = 0 (no torque jump).
  /// This problem has no minimiser (the cost involves qddot, not its rate, so the constraint can
  /// be met by ever steeper ramps at no cost): the discrete answers converge at first order to
  /// the free-end solution, with a boundary layer one interval wide. See docs/hypotheses.md.
  bool zero_end_acceleration = false;
  double fe_limit_deg = 30.0;   ///< [fe_limit_deg] |beta| bound along the path; Section 3.2.2
  double rud_limit_deg = 30.0;  ///< [rud_limit_deg] |gamma| bound along the path; Section 3.2.2
  double ps_limit_deg = 80.0;   ///< [ps_limit_deg] |alpha| bound along the path; Section 3.2.2
  /// [hessian] "exact" (AD) or "limited-memory" (L-BFGS: 30-60 times more iterations, tested).
  HessianMode hessian = HessianMode::kExact;
  SparseNlpOptions nlp;         ///< [tolerance, constraint_tolerance, max_iterations]
  /// two_dof: the settling simulation, as the interaction hypothesis's; CVODE at 1e-7 / 1e-9
  /// (Delta-PS within 1e-6 deg of tight tolerances), samples 10 ms apart.
  SettleOptions settle = default_settle();

  /// The keys of every free-trajectory cost (min_torque adds zero_end_acceleration).
  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", duration_s, Range{1e-3, 100.0}, "s", "movement duration T (Section 3.2.2: 0.5 s)");
    f("intervals", intervals, Range{4, 5000}, "", "collocation intervals N (defaults from the convergence test)");
    f("transcription", transcription, "the collocation scheme");
    f("grading", grading, Range{0.0, 0.95}, "", "node spacing towards the ends (0: even)");
    f("plan", plan, "which model the trajectory is optimised on");
    f("fe_limit_deg", fe_limit_deg, Range{1.0, 89.0}, "deg", "|beta| bound along the path (Section 3.2.2)");
    f("rud_limit_deg", rud_limit_deg, Range{1.0, 89.0}, "deg", "|gamma| bound along the path (Section 3.2.2)");
    f("ps_limit_deg", ps_limit_deg, Range{1.0, 89.0}, "deg", "|alpha| bound along the path (Section 3.2.2)");
    f("hessian", hessian, "the Lagrangian's Hessian given to Ipopt");
    f("", nlp, "");
    f("", settle, "");
  }

 private:
  static SettleOptions default_settle() {
    SettleOptions s;
    s.simulator.relative_tolerance = 1e-7;
    s.simulator.absolute_tolerance = 1e-9;
    s.simulator.output_dt = 0.01;
    return s;
  }
};

/// The defaults of a cost: torque N = 50 with grading 0.5 (its qddot boundary layers), torque
/// change N = 30, jerk N = 20 (its Delta-PS does not depend on N).
FreeTrajectoryOptions free_trajectory_defaults(FreeTrajectoryCost cost);


/// The pointing posture nearest neutral in the Euclidean norm of q (min |q|^2 on the exact
/// pointing curve of Eq. 3-7/3-8, scan + Brent); nothing if no posture reaches the target.
std::optional<Eigen::Vector3d> nearest_pointing_posture(const Target& target);

/// A solved free trajectory, sampled at the collocation points.
struct FreeTrajectory {
  FreeTrajectoryCost cost_kind = FreeTrajectoryCost::kTorque;
  FreeTrajectoryPlan plan = FreeTrajectoryPlan::kThreeDof;
  std::vector<double> t;              ///< [s]
  std::vector<Eigen::Vector3d> q;     ///< [rad]
  std::vector<Eigen::Vector3d> qd;    ///< [rad/s]
  std::vector<Eigen::Vector3d> qdd;   ///< [rad/s^2]
  std::vector<Eigen::Vector3d> tau;   ///< inverse-dynamics torque of the plan's model [N m]
  OptimalTrajectory solution;         ///< the collocation solution and its interpolants
  double cost = 0.0;                  ///< the transcribed cost
  SolverSummary summary;              ///< Ipopt's
  double max_violation = 0.0;         ///< largest defect, bound or pointing violation
  /// q, qdot, qddot at any t in [0, T] from the interpolants [rad, rad/s, rad/s^2].
  void sample(const DynamicsModel& m, double time, Eigen::Vector3d& q, Eigen::Vector3d& qd,
              Eigen::Vector3d& qdd) const;
  /// The torque of the plan's model at t [N m]: inverse dynamics of the interpolants (torque,
  /// jerk) or the torque state (torque change); for two_dof PS at its baseline.
  Eigen::Vector3d torque(const DynamicsModel& m, double time) const;
};

/// The optimal control problem of one target and its warm start (the minimum-jerk path to the
/// nearest pointing posture, or to the 2-DOF plan's posture), before transcription.
struct FreeTrajectoryProblem {
  OptimalControlProblem problem;
  std::function<Eigen::VectorXd(double t)> guess;
  std::shared_ptr<const DynamicsModel> model;  ///< the parameters the problem's functions use
};
FreeTrajectoryProblem free_trajectory_problem(const Parameters& p, const Target& target,
                                              FreeTrajectoryCost cost, const FreeTrajectoryOptions& o);

/// Solves the free-trajectory problem for one target (no simulation; see predict_free_trajectory).
FreeTrajectory solve_free_trajectory(const Parameters& p, const Target& target,
                                     FreeTrajectoryCost cost, const FreeTrajectoryOptions& o);

/// The prediction: Delta-PS, final posture, cost, pointing error, Ipopt's summary
/// (Prediction::solver), and the diagnostics constraint_violation (and for two_dof the planned posture and the
/// simulation's) and path_distance_from_minimum_jerk_deg (the optimal path's largest distance
/// from the minimum-jerk path to its own end). An Ipopt failure is a failed prediction with Ipopt's message. When
/// `trajectory` is given, the solved trajectory is stored there.
Prediction predict_free_trajectory(const Parameters& p, const Target& target, FreeTrajectoryCost cost,
                                   const FreeTrajectoryOptions& o, FreeTrajectory* trajectory = nullptr);

/// A solved trajectory as the movement it predicts, at its collocation points: q, qdot and
/// the torque of the plan's model (for two_dof the 2-DOF plan, PS at rest at its baseline).
PredictedMovement predicted_movement(const FreeTrajectory& trajectory);

}  // namespace wristlab
