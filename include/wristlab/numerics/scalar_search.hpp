#pragma once
/// \file numerics/scalar_search.hpp
/// Searches over one variable on an interval, each returning a summary (status, message,
/// iterations, evaluations):
///  - global minimisation (dense scan, then Brent's parabolic/golden-section refinement of
///    every scanned local minimum);
///  - all roots (scan for sign changes, then Brent's zeroin on each bracket).

#include <functional>
#include <string>
#include <vector>

#include "wristlab/numerics/solver_summary.hpp"

namespace wristlab {

/// A function of one variable. It may return NaN or +inf where it is undefined (e.g. a posture
/// that cannot reach the target); such points are skipped by the scans.
using ScalarFunction = std::function<double(double)>;

/// Options of the scan-and-refine methods.
struct ScanOptions {
  int scan_points = 181;       ///< grid points on [lo, hi] including both ends; >= 3
  double x_tolerance = 1e-12;  ///< absolute tolerance on x of each Brent refinement; > 0
  int max_iterations = 200;    ///< Brent iterations per refinement; >= 1
};
/// "" when valid, else the option, its value and the rule it broke.
std::string validate(const ScanOptions& o);

/// The result of a scalar minimisation.
struct ScalarMinimum {
  double x = 0.0;      ///< argument of the minimum
  double value = 0.0;  ///< f(x)
  int local_minima = 0;  ///< local minima of the scan that were refined
  SolverSummary summary;
};

/// Brent's local minimisation (parabolic interpolation + golden section) on [a, b].
ScalarMinimum brent_minimize(const ScalarFunction& f, double a, double b, double x_tolerance,
                             int max_iterations);

/// Global minimum on [lo, hi]: evaluates f on scan_points equally spaced points, refines every
/// local minimum of the scan (interior or at an end) with Brent on its two neighbouring
/// intervals, and returns the lowest. Deterministic. Fails if f is nowhere finite.
ScalarMinimum minimize_scalar_global(const ScalarFunction& f, double lo, double hi,
                                     const ScanOptions& options = {});

/// One root of a bracketing interval.
struct ScalarRoot {
  double x = 0.0;
  double value = 0.0;  ///< f(x) (near 0)
  SolverSummary summary;
};

/// Brent's zeroin on [a, b] given f(a) fa and f(b) fb of opposite signs (or one of them 0).
ScalarRoot brent_root(const ScalarFunction& f, double a, double b, double fa, double fb,
                      double x_tolerance, int max_iterations);

/// All roots found on [lo, hi].
struct ScalarRoots {
  std::vector<double> roots;  ///< ascending
  SolverSummary summary;      ///< kFailed with a message when no sign change was found
};

/// Roots on [lo, hi]: scans for sign changes between neighbouring finite samples and refines
/// each with brent_root. Roots of even multiplicity (no sign change) are not found.
ScalarRoots find_roots(const ScalarFunction& f, double lo, double hi,
                       const ScanOptions& options = {});

}  // namespace wristlab
