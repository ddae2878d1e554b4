#include "wristlab/study/minimum_jerk_counterpart.hpp"

#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "wristlab/common/error.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {
namespace {

// A scalar carrying its time derivative: the torque's rate along the path by the chain rule
// through the dynamics kernel, without a second derivation of the model.
using TimeDual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
using TimeDualVector = Eigen::Matrix<TimeDual, 3, 1>;

TimeDualVector with_rate(const Eigen::Vector3d& value, const Eigen::Vector3d& rate) {
  TimeDualVector v;
  for (int i = 0; i < 3; ++i) v[i] = TimeDual(value[i], Eigen::Matrix<double, 1, 1>(rate[i]));
  return v;
}

// The third derivative of the minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5.
double minimum_jerk_sddd(double t, double duration) {
  const double u = t / duration;
  return (60.0 - 360.0 * u + 360.0 * u * u) / (duration * duration * duration);
}

}  // namespace

double minimum_jerk_path_cost(const DynamicsModel& m, FreeTrajectoryCost cost,
                              const Eigen::Vector3d& q_final, const MovementQuadratureRule& rule) {
  const double T = rule.duration();
  // integral_0^T sddd^2 dt = 720 / T^5 for the quintic profile.
  if (cost == FreeTrajectoryCost::kJerk) return 720.0 / std::pow(T, 5) * q_final.squaredNorm();
  double sum = 0.0;
  for (std::size_t k = 0; k < rule.times().size(); ++k) {
    const double t = rule.times()[k];
    const MinimumJerkProfile s = minimum_jerk_profile(t, T);
    const Eigen::Vector3d q = s.s * q_final, qd = s.sd * q_final, qdd = s.sdd * q_final;
    if (cost == FreeTrajectoryCost::kTorque) {
      sum += rule.weights()[k] * inverse_dynamics_total(m, q, qd, qdd).squaredNorm();
    } else {
      const Eigen::Vector3d qddd = minimum_jerk_sddd(t, T) * q_final;
      const TimeDualVector tau =
          inverse_dynamics_total(m, with_rate(q, qd), with_rate(qd, qdd), with_rate(qdd, qddd));
      double rate2 = 0.0;
      for (int i = 0; i < 3; ++i) rate2 += tau[i].derivatives()[0] * tau[i].derivatives()[0];
      sum += rule.weights()[k] * rate2;
    }
  }
  return sum;
}

Prediction predict_minimum_jerk_counterpart(const Parameters& p, const Target& target,
                                            FreeTrajectoryCost cost, const MovementSolveOptions& o) {
  const DynamicsModel model(p);
  const MovementQuadratureRule rule(o.cost);
  FinalPostureCost c;
  c.value = [&](const Eigen::Vector3d& q) { return minimum_jerk_path_cost(model, cost, q, rule); };
  return minimize_movement_cost(c, target, o);
}

}  // namespace wristlab
