#include "wristlab/study/self_linearized_plans.hpp"

#include <algorithm>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

// The plant linearised along the nominal (x[t], u[t]) for the moving steps and at the goal's rest
// (x_goal, u_goal) for the steps of the hold, where the plan keeps the state at the goal: then
// x_goal is an equilibrium of the linearised plant to rounding, as the constraints need.
void linearize_plan(const DynamicsModel& model, const WristPlant& plant, const std::vector<WristState>& x,
                    const std::vector<Eigen::Vector3d>& u, const WristState& x_goal, int first_held, LinearizedPlan& lp) {
  const std::size_t steps = u.size();
  lp.A.resize(steps);
  lp.B.resize(steps);
  lp.c.resize(steps);
  for (std::size_t t = 0; t < steps; ++t) {
    const bool held = static_cast<int>(t) >= first_held;
    const WristState xbar = held ? x_goal : x[t];
    const Eigen::Vector3d ubar = held ? Eigen::Vector3d(x_goal.tail<3>()) : u[t];
    const WristStep step = wrist_step_linearized(model, plant, xbar, ubar);
    lp.A[t] = step.A;
    lp.B[t] = step.B;
    lp.c[t] = step.next - step.A * xbar - step.B * ubar;
  }
}

}  // namespace

SelfLinearizedPlans::SelfLinearizedPlans(const DynamicsModel& model, const WristPlant& plant, double k, int T, int hold,
                                         double step_rad, const NewtonKrylovOptions& newton)
    : model_(model), plant_(plant), k_(k), T_(T), hold_(hold), step_rad_(step_rad), newton_(newton) {
  planned_.push_back({Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(3 * (T - 1))});
}

std::optional<LinearizedPlan> SelfLinearizedPlans::plan(const Eigen::Vector3d& q) {
  ++plans_;
  const Planned* from = &planned_.front();
  for (const Planned& p : planned_)
    if ((p.q - q).cwiseAbs().maxCoeff() < (from->q - q).cwiseAbs().maxCoeff()) from = &p;
  const Eigen::Vector3d q0 = from->q;
  const double distance = (q - q0).cwiseAbs().maxCoeff();
  const double longest = distance > step_rad_ ? step_rad_ / distance : 1.0;  // of the path's parameter s
  Eigen::VectorXd v = from->u, v_before;
  double s = 0.0, s_before = 0.0, ds = longest;
  for (;;) {
    const double s_next = std::min(1.0, s + ds);
    Eigen::VectorXd guess = v;
    if (v_before.size()) guess += (v - v_before) * ((s_next - s) / (s - s_before));
    const NewtonKrylovResult r = fixed_point(q0 + s_next * (q - q0), guess);
    newton_steps_ += r.newton_steps;
    evaluations_ += r.evaluations;
    if (r.converged) {
      v_before = v, s_before = s;
      v = r.x, s = s_next;
      if (distance > 0.0) planned_.push_back({q0 + s * (q - q0), v});  // `from` is not used after this
      if (s >= 1.0) break;
      ds = std::min(2.0 * ds, longest);
    } else {
      ds *= 0.5;
      if (ds < 0.25 * longest) {
        ++unreached_;
        return std::nullopt;
      }
    }
  }
  LinearizedPlan lp;
  ++evaluations_;
  if (!evaluate(nonlinear_rest_state(model_, plant_, q), v, lp)) {
    ++unreached_;
    return std::nullopt;
  }
  return lp;
}

std::optional<Eigen::VectorXd> SelfLinearizedPlans::plan_map(const Eigen::Vector3d& q, const Eigen::VectorXd& v) const {
  if (v.size() != 3 * (T_ - 1)) throw InputError("SelfLinearizedPlans::plan_map: v must hold 3 (T-1) commands");
  LinearizedPlan lp;
  if (!evaluate(nonlinear_rest_state(model_, plant_, q), v, lp)) return std::nullopt;
  return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(lp.plan.u.data(), lp.plan.u.size()));
}

// G(v): the movement of v on the nonlinear plant, the plant linearised along it, the plan to
// x_goal on that plant. False when the movement diverges or the plan is not defined there.
bool SelfLinearizedPlans::evaluate(const WristState& x_goal, const Eigen::VectorXd& v, LinearizedPlan& lp) const {
  const auto steps = static_cast<std::size_t>(T_ - 1);
  std::vector<WristState> x(steps + 1, WristState::Zero());
  std::vector<Eigen::Vector3d> u(steps);
  for (std::size_t t = 0; t < steps; ++t) {
    u[t] = v.segment<3>(3 * static_cast<Eigen::Index>(t));
    x[t + 1] = wrist_step(model_, plant_, x[t], u[t]);
    if (!x[t + 1].allFinite() || x[t + 1].head<3>().cwiseAbs().maxCoeff() > 10.0) return false;
  }
  linearize_plan(model_, plant_, x, u, x_goal, T_ - hold_, lp);
  try {
    lp.plan = minimum_variance(lp.A, lp.B, lp.c, k_, Eigen::VectorXd::Zero(9), Eigen::VectorXd(x_goal), T_, hold_);
  } catch (const NumericalError&) {
    return false;
  } catch (const InputError&) {  // a linearised plant on which the goal cannot be held
    return false;
  }
  return true;
}

NewtonKrylovResult SelfLinearizedPlans::fixed_point(const Eigen::Vector3d& q, const Eigen::VectorXd& guess) const {
  const WristState x_goal = nonlinear_rest_state(model_, plant_, q);
  LinearizedPlan lp;
  const ResidualFunction F = [&](const Eigen::VectorXd& v, Eigen::VectorXd& f) {
    if (!evaluate(x_goal, v, lp)) return false;
    f = Eigen::Map<const Eigen::VectorXd>(lp.plan.u.data(), lp.plan.u.size()) - v;
    return true;
  };
  return newton_krylov(F, guess, newton_);
}

}  // namespace wristlab
