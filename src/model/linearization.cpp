#include "wristlab/model/linearization.hpp"

#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"

namespace wristlab {

std::string validate_rest_posture(const Eigen::Vector3d& q0) {
  constexpr double kPi = 3.14159265358979323846;
  const char* names[3] = {"alpha", "beta", "gamma"};
  const double limit[3] = {kPi, kPi / 2, kPi / 2};
  for (int i = 0; i < 3; ++i) {
    std::ostringstream os;
    if (!std::isfinite(q0[i])) {
      os << "posture " << names[i] << " is not a finite number";
      return os.str();
    }
    if (std::abs(q0[i]) > limit[i]) {
      os << "posture " << names[i] << " = " << q0[i] * 180.0 / kPi << " deg lies beyond +-"
         << (i == 0 ? 180 : 90) << " deg";
      return os.str();
    }
  }
  return {};
}

LinearizedModel linearize_at_rest(const DynamicsModel& m, const Eigen::Vector3d& q0) {
  if (const std::string problem = validate_rest_posture(q0); !problem.empty()) throw InputError(problem);
  LinearizedModel lin;
  lin.posture = q0;
  lin.holding_torque = static_torque(m, q0);
  lin.M = mass_matrix(m, q0);
  lin.B = m.damping;
  lin.K = stiffness_matrix(m, q0) + gravity_stiffness(m, q0);
  lin.pointing = pointing_jacobian(q0);
  return lin;
}

}  // namespace wristlab
