#pragma once
// The options of the analyses at a rest posture (modes, frequency-response, tremor): the
// parameters and the posture, checked the same way by each.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "posture_option.hpp"
#include "wristlab/model/linearization.hpp"

namespace wristlab::cli {

struct RestOptions {
  std::string params = "mean";
  std::vector<double> posture_deg{0.0, 0.0, 0.0};

  void add_to(CLI::App* sub) {
    sub->add_option("--params", params, "male | female | mean | FILE.toml (with [tool], [orthosis])")
        ->capture_default_str();
    sub->add_option("--posture-deg", posture_deg, "rest posture alpha,beta,gamma [deg]")
        ->delimiter(',')->expected(3)->capture_default_str();
  }
  /// The posture in radians; an InputError naming --posture-deg when validate_rest_posture()
  /// refuses it.
  Eigen::Vector3d posture() const {
    const Eigen::Vector3d q0 = posture_from_degrees(posture_deg, "--posture-deg");
    if (const std::string problem = validate_rest_posture(q0); !problem.empty())
      throw InputError("--posture-deg: " + problem);
    return q0;
  }
};

}  // namespace wristlab::cli
