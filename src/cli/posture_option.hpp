#pragma once
// A posture given on the command line in degrees (--start-deg, --posture-deg, ...).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"

namespace wristlab::cli {

/// alpha,beta,gamma in degrees to radians; `option` names the option in the error.
inline Eigen::Vector3d posture_from_degrees(const std::vector<double>& v, const std::string& option) {
  if (v.size() != 3) throw InputError(option + " takes three angles: alpha,beta,gamma [deg]");
  return Eigen::Vector3d(v[0], v[1], v[2]) * kDeg;
}

}  // namespace wristlab::cli
