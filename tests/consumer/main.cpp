// Prints the total inverse-dynamics torque (Eq. 2-2) of one state with the male parameters
// (Table 2-3), and the number of hypotheses register_builtin_hypotheses() registers (the library
// is a plain archive: nothing registers itself).
#include <cstdio>

#include "wristlab/model/dynamics.hpp"
#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/study/hypothesis.hpp"

int main() {
  const Eigen::Vector3d q(0.1, 0.2, -0.1), qd(1, 2, 3), qdd(4, 5, 6);
  const Eigen::Vector3d tau = wristlab::inverse_dynamics(wristlab::DynamicsModel(wristlab::male_parameters()), q, qd, qdd).total;
  std::printf("%.17g %.17g %.17g\n", tau[0], tau[1], tau[2]);
  wristlab::register_builtin_hypotheses();
  std::printf("hypotheses %zu\n", wristlab::registered_hypotheses().size());
  return 0;
}
