#include "wristlab/study/predicted_movement.hpp"

#include <algorithm>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {

const char* to_string(MovementPath path) {
  return spelling(path).data();
}

PredictedMovement minimum_jerk_movement_to(const Parameters& p, const Eigen::Vector3d& q_final,
                                           double duration_s, int samples) {
  if (!(duration_s > 0.0)) throw InputError("minimum-jerk movement: the duration must be positive");
  if (samples < 2) throw InputError("minimum-jerk movement: at least 2 samples");
  const DynamicsModel model(p);
  PredictedMovement m;
  m.path = MovementPath::kMinimumJerk;
  for (int k = 0; k < samples; ++k) {
    const double t = duration_s * k / (samples - 1);
    const MinimumJerkProfile s = minimum_jerk_profile(t, duration_s);
    m.t.push_back(t);
    m.q.push_back(s.s * q_final);
    m.qd.push_back(s.sd * q_final);
    m.tau.push_back(inverse_dynamics_total(model, m.q.back(), m.qd.back(), Eigen::Vector3d(s.sdd * q_final)));
  }
  return m;
}

double largest_distance_from_minimum_jerk(const PredictedMovement& m) {
  if (m.t.empty()) return 0.0;
  const double duration = m.t.back();
  const Eigen::Vector3d q_end = m.q.back();
  double worst = 0.0;
  for (std::size_t k = 0; k < m.t.size(); ++k)
    worst = std::max(worst, (m.q[k] - minimum_jerk_profile(m.t[k], duration).s * q_end).norm());
  return worst;
}

}  // namespace wristlab
