#pragma once
/// \file study/sensitivity.hpp
/// Local sensitivity of any scalar outputs of the model to its parameters, as normalised
/// elasticities: (dy / y) / (dp / p), the percent change of y per percent change of p, with
/// dy/dp by central differences.

#include <functional>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// Options of elasticities().
struct ElasticityOptions {
  /// Relative step h: p is evaluated at p (1 - h) and p (1 + h). The truncation error of the
  /// central difference is O(h^2); 1e-2 keeps it ~1e-4 relative while staying well above the
  /// outputs' solver noise (~1e-8). (0, 0.5].
  double relative_step = 1e-2;

  template <class Fields>
  void fields(Fields& f) {
    f("relative_step", relative_step, Range{1e-8, 0.5}, "", "relative step h of the central differences");
  }
};

/// Elasticities of each output with respect to one parameter.
struct ParameterElasticity {
  std::string parameter;       ///< e.g. "K_aa"
  std::vector<double> values;  ///< one per output; NaN where the output is zero at the base
};

/// The central-difference elasticity of one output from its values at p, p (1 + h) and p (1 - h):
///
///     e = (y(p (1 + h)) - y(p (1 - h))) / (2 h y(p))
///
/// i.e. (dy/dp) (p / y) with dy/dp by central differences; exact for y linear in p, O(h^2)
/// truncation error otherwise. NaN when y(p) is 0 (an elasticity is undefined there) or any value
/// is not finite. Shared by elasticities() and the study's [sensitivity] (analysis.hpp).
double central_elasticity(double y_base, double y_up, double y_down, double relative_step);

/// Outputs y(p) (e.g. a hypothesis's sine-fit amplitude, frequency and phase).
using OutputFunction = std::function<std::vector<double>(const Parameters&)>;

/// Elasticities of f's outputs with respect to each named parameter at `base`. A perturbed set
/// that fails validate() is an InputError naming the parameter. Calls f 2 * names + 1 times.
std::vector<ParameterElasticity> elasticities(const OutputFunction& f, const Parameters& base,
                                              const std::vector<std::string>& names,
                                              const ElasticityOptions& options = {});

}  // namespace wristlab
