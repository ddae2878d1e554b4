#pragma once
/// \file study/self_linearized_plans.hpp
/// The minimum-variance plans of the nonlinear wrist linearised along their own movements
/// (minimum_variance with linearization = "mean"; docs/hypotheses.md). The plan to rest at a
/// posture q is a fixed point v = G(v) of the plan map
///
///     G: commands v -> the minimum-variance plan (numerics/minimum_variance.hpp) to the rest
///        state at q on the plant linearised along the movement of v on the nonlinear plant
///        (study/stochastic_plant.hpp: wrist_step), at the goal's rest over the hold,
///
/// so that the plan's mean movement is its own commands' movement on the nonlinear plant. G's
/// Jacobian has eigenvalues beyond -1, so the plain iteration v <- G(v) diverges; G(v) - v = 0
/// is solved by Newton-Krylov (numerics/newton_krylov.hpp), continued in the goal posture from
/// the nearest posture already planned (at first the start, where v = 0) in steps of at most
/// `step_rad` (max over the joints), a failed step halved down to a quarter of the first; the commands
/// of the path's last two postures extrapolate the first guess of the next. Where a real
/// eigenvalue of G's Jacobian reaches 1 the fixed points fold (two branches meet and end): the
/// continuation stops there and the posture counts as unreachable.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "wristlab/numerics/minimum_variance.hpp"
#include "wristlab/numerics/newton_krylov.hpp"
#include "wristlab/study/stochastic_plant.hpp"

namespace wristlab {

/// A plan with the time-varying plant it was made on: x_{t+1} = A[t] x_t + B[t] u_t + c[t].
struct LinearizedPlan {
  MinimumVarianceResult plan;
  std::vector<Eigen::MatrixXd> A, B;
  std::vector<Eigen::VectorXd> c;
};

/// The plans of one prediction; `model` and `plant` must outlive it. k: the signal-dependent
/// noise's variance per squared command; T time points, the last `hold` held (as
/// minimum_variance).
class SelfLinearizedPlans {
 public:
  SelfLinearizedPlans(const DynamicsModel& model, const WristPlant& plant, double k, int T, int hold, double step_rad,
                      const NewtonKrylovOptions& newton);

  /// The plan to rest at q, or nothing when the continuation cannot reach q.
  std::optional<LinearizedPlan> plan(const Eigen::Vector3d& q);
  /// G(v) for the rest at q (3 commands a step, step first), or nothing where it is not
  /// defined (a movement that diverges, a goal the linearised plant cannot hold).
  std::optional<Eigen::VectorXd> plan_map(const Eigen::Vector3d& q, const Eigen::VectorXd& v) const;

  int plans() const { return plans_; }          ///< calls of plan()
  int unreached() const { return unreached_; }  ///< of those, without a plan
  long newton_steps() const { return newton_steps_; }
  long evaluations() const { return evaluations_; }  ///< of G

 private:
  struct Planned {
    Eigen::Vector3d q;
    Eigen::VectorXd u;  // converged commands
  };
  bool evaluate(const WristState& x_goal, const Eigen::VectorXd& v, LinearizedPlan& lp) const;
  NewtonKrylovResult fixed_point(const Eigen::Vector3d& q, const Eigen::VectorXd& guess) const;

  const DynamicsModel& model_;
  const WristPlant& plant_;
  double k_;
  int T_, hold_;
  double step_rad_;
  NewtonKrylovOptions newton_;
  std::vector<Planned> planned_;
  int plans_ = 0, unreached_ = 0;
  long newton_steps_ = 0, evaluations_ = 0;
};

}  // namespace wristlab
