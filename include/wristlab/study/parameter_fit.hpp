#pragma once
/// \file study/parameter_fit.hpp
/// Estimation of named model parameters that bring a prediction closest to data: minimises a
/// misfit over the parameters within bounds with NLopt (BOBYQA, derivative-free, since misfits
/// built on optimisers and simulations have no cheap gradient), then profiles the misfit around
/// the optimum one parameter at a time.

#include <functional>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// A parameter to estimate: a Table 2-3 name (its value) or a name with "_scale" (a factor on
/// the base value), with a start and bounds.
struct FittedParameter {
  std::string key;       ///< e.g. "K_aa_scale"
  double initial = 1.0;
  double lower = 0.1;
  double upper = 10.0;
};

/// Options of fit_parameters().
struct ParameterFitOptions {
  double relative_tolerance = 1e-4;  ///< NLopt xtol_rel on the parameters; (0, 0.1]
  int max_evaluations = 300;         ///< misfit evaluations for the optimisation; >= 1
  int profile_points = 21;           ///< points of each profile (odd: the optimum is one); >= 3
  double profile_relative_halfwidth = 0.5;  ///< profile over best * (1 +- this), within bounds

  template <class Fields>
  void fields(Fields& f) {
    f("relative_tolerance", relative_tolerance, Range{1e-12, 0.1}, "", "NLopt's xtol_rel on the parameters");
    f("max_evaluations", max_evaluations, Range{1, 100000}, "", "misfit evaluations of the optimisation");
    f("profile_points", profile_points, Range{3, 1001}, "", "points of each misfit profile");
    f("profile_relative_halfwidth", profile_relative_halfwidth, Range{1e-6, 10.0}, "", "profiles over best * (1 +- this), within the bounds");
  }
};

/// The misfit along one parameter with the others at their best values.
struct MisfitProfile {
  std::string key;
  std::vector<double> values;
  std::vector<double> misfit;
};

/// The outcome of fit_parameters().
struct ParameterFitResult {
  std::vector<double> best;  ///< one per FittedParameter
  double misfit = 0.0;       ///< at best
  double initial_misfit = 0.0;
  int evaluations = 0;       ///< of the optimisation (profiles not counted)
  bool converged = false;
  std::string message;       ///< NLopt's termination, in words
  std::vector<MisfitProfile> profiles;
  Parameters parameters;     ///< base with the best values applied
};

using MisfitFunction = std::function<double(const Parameters&)>;

/// Base with the fitted values applied (InputError for an unknown key or an invalid set).
Parameters apply_fitted(const Parameters& base, const std::vector<FittedParameter>& fitted,
                        const std::vector<double>& values);

/// Minimises misfit(apply_fitted(base, fitted, x)) over x within the bounds.
ParameterFitResult fit_parameters(const MisfitFunction& misfit, const Parameters& base,
                                  const std::vector<FittedParameter>& fitted,
                                  const ParameterFitOptions& options = {});

}  // namespace wristlab
