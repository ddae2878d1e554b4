#pragma once
/// \file model/stiffness_limits.hpp
/// The parameters of the large-angle stiffness (docs/model.md#large-angle-stiffness): per joint
/// j in (alpha, beta, gamma) the range-of-motion limits theta_j^- < 0 < theta_j^+, the stiffness
/// added at each limit k_j^-, k_j^+ and the transition width s_j, so that
///
///     f_j(q)   = s_j^2 (k_j^+ exp((q - theta_j^+) / s_j) + k_j^- exp(-(q - theta_j^-) / s_j))
///     phi_j(q) = f_j(q) - f_j(0) - f_j'(0) q - f_j''(0) q^2 / 2
///     V_el(q)  = q^T K q / 2 + sum_j phi_j(q_j)
///
/// holds the measured K at neutral to second order and stiffens toward the limits. A parameter
/// set without this table is the thesis's linear stiffness, bit for bit. The defaults are
/// illustrative: the AAOS normal ranges of motion, 10 N m/rad at each limit, 10 deg wide.

#include <string>
#include <vector>

#include "wristlab/common/options.hpp"

namespace wristlab {

/// The [stiffness_limits] table of a parameter file: five arrays of three values (alpha,
/// beta, gamma). Keys left out keep these defaults.
struct StiffnessLimits {
  /// The AAOS normal ranges, pronation, flexion and ulnar deviation positive: supination 80,
  /// extension 70, radial deviation 20 deg below zero; pronation 80, flexion 80, ulnar 30 above.
  std::vector<double> theta_minus_deg{-80.0, -70.0, -20.0};
  std::vector<double> theta_plus_deg{80.0, 80.0, 30.0};
  std::vector<double> k_minus{10.0, 10.0, 10.0};
  std::vector<double> k_plus{10.0, 10.0, 10.0};
  std::vector<double> width_deg{10.0, 10.0, 10.0};

  template <class Fields>
  void fields(Fields& f) {
    f("theta_minus_deg", theta_minus_deg, Range{-180.0, 180.0}, "deg",
      "lower range-of-motion limits (alpha, beta, gamma), each < 0");
    f("theta_plus_deg", theta_plus_deg, Range{-180.0, 180.0}, "deg",
      "upper range-of-motion limits (alpha, beta, gamma), each > 0");
    f("k_minus", k_minus, Range{0.0, 1e4}, "N m/rad", "stiffness added at the lower limits, each > 0");
    f("k_plus", k_plus, Range{0.0, 1e4}, "N m/rad", "stiffness added at the upper limits, each > 0");
    f("width_deg", width_deg, Range{0.0, 90.0}, "deg", "transition widths s_j, each > 0");
  }

  /// The first rule a value breaks: the array's key, the joint (0..2; -1 for the array's
  /// length) and what is wrong; an empty key when every value is valid.
  struct Problem {
    std::string key;
    int joint = -1;
    std::string message;
  };
  Problem problem() const;
  /// "" when valid, else "stiffness_limits.KEY: what is wrong".
  std::string validate() const;

  friend bool operator==(const StiffnessLimits&, const StiffnessLimits&) = default;
};

/// The name of one entry of an array key, for sweeps and draws: "k_plus" and joint 1 give
/// "k_plus_beta", "theta_plus_deg" gives "theta_plus_beta_deg" (the unit stays last).
std::string stiffness_limit_entry(const std::string& key, int joint);

}  // namespace wristlab
