#pragma once
// The options of the analyses at a rest posture (modes, frequency-response, tremor): the
// parameters and the posture, checked the same way by each.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "posture_option.hpp"
#include "wristlab/model/linearization.hpp"
#include "wristlab/model/static_stability.hpp"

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

/// --allow-unstable of the analyses that assume a stable rest (frequency-response, tremor).
struct UnstableRestOption {
  bool allow = false;

  void add_to(CLI::App* sub) {
    sub->add_flag("--allow-unstable", allow,
                  "compute at a rest posture that is not a stable equilibrium (the output is marked)");
  }
  /// The stability of the linearised model's rest posture; an InputError naming the eigenvalue
  /// and the posture when it is not stable and --allow-unstable is not given. `what` names the
  /// result for the message ("a frequency response").
  StaticStability check(const LinearizedModel& lin, const std::string& what) const;
};

/// "UNSTABLE REST: <the stability>": the mark of an output computed with --allow-unstable.
std::string unstable_rest_mark(const StaticStability& s);

}  // namespace wristlab::cli
