#include "wristlab/model/stiffness_limits.hpp"

#include <cmath>
#include <sstream>

namespace wristlab {
namespace {

const char* const kJoints[3] = {"alpha", "beta", "gamma"};

// One rule over the three entries of an array: the first entry that breaks it.
template <class Rule>
StiffnessLimits::Problem check(const std::string& key, const std::vector<double>& v, Rule ok,
                               const char* rule, const char* unit) {
  if (v.size() != 3) return {key, -1, "must have 3 entries (alpha, beta, gamma), not " + std::to_string(v.size())};
  for (int j = 0; j < 3; ++j) {
    const double x = v[static_cast<std::size_t>(j)];
    if (std::isfinite(x) && ok(x)) continue;
    std::ostringstream os;
    os.precision(6);
    os << kJoints[j] << " = " << x << ' ' << unit << (std::isfinite(x) ? " must be " : " is not finite; it must be ")
       << rule;
    return {key, j, os.str()};
  }
  return {};
}

}  // namespace

StiffnessLimits::Problem StiffnessLimits::problem() const {
  const auto negative = [](double x) { return x < 0.0; };
  const auto positive = [](double x) { return x > 0.0; };
  for (const Problem& p : {check("theta_minus_deg", theta_minus_deg, negative, "below zero (a lower limit)", "deg"),
                           check("theta_plus_deg", theta_plus_deg, positive, "above zero (an upper limit)", "deg"),
                           check("k_minus", k_minus, positive, "positive", "N m/rad"),
                           check("k_plus", k_plus, positive, "positive", "N m/rad"),
                           check("width_deg", width_deg, positive, "positive", "deg")})
    if (!p.key.empty()) return p;
  return {};
}

std::string StiffnessLimits::validate() const {
  const Problem p = problem();
  return p.key.empty() ? std::string() : "stiffness_limits." + p.key + ": " + p.message;
}

std::string stiffness_limit_entry(const std::string& key, int joint) {
  const std::string name = kJoints[joint];
  if (key.size() > 4 && key.ends_with("_deg")) return key.substr(0, key.size() - 4) + "_" + name + "_deg";
  return key + "_" + name;
}

}  // namespace wristlab
