#pragma once
/// \file numerics/optimize.hpp
/// Thin wrappers over the optimisers the redundancy study needs, each returning a summary
/// (status, message, iterations, evaluations) instead of a bare bool:
///  - global minimisation of a function of one variable on an interval (dense scan, then
///    Brent's parabolic/golden-section refinement of every scanned local minimum);
///  - all roots of a function of one variable on an interval (scan for sign changes, then
///    Brent's zeroin on each bracket);
///  - small dense constrained NLPs (bounds, equality and inequality constraints) solved by
///    NLopt's SLSQP or by Ipopt (3.11, MUMPS) from the same problem definition. Gradients are
///    analytic when given, otherwise central differences.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"

namespace wristlab {

/// How a solver ended.
enum class SolverStatus {
  kConverged,      ///< met its tolerances (and the constraints)
  kMaxIterations,  ///< ran out of iterations or evaluations
  kInfeasible,     ///< stopped, but a constraint is violated beyond its tolerance
  kFailed,         ///< no usable answer (bad input, solver error, non-finite values)
};
/// "converged", "max-iterations", "infeasible", "failed".
const char* to_string(SolverStatus s);

/// What every solver reports.
struct SolverSummary {
  SolverStatus status = SolverStatus::kFailed;
  std::string message;   ///< the solver's own return code or what went wrong
  int iterations = 0;    ///< Brent iterations / SQP or interior-point iterations
  int evaluations = 0;   ///< function evaluations, including those for finite differences
  bool ok() const { return status == SolverStatus::kConverged; }
};

// ---------------------------------------------------------------------------------------------
// One variable
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Small constrained NLPs
// ---------------------------------------------------------------------------------------------

/// Largest number of variables of an NLP (the vectors live on the stack).
inline constexpr int kMaxNlpVariables = 8;
/// Vector of NLP variables (size n <= kMaxNlpVariables, no heap allocation).
using NlpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNlpVariables, 1>;

/// One smooth function of the variables: value, and optionally its analytic gradient.
struct NlpFunction {
  std::function<double(const NlpVector& x)> value;
  /// Fills grad (size n). Empty: value_and_gradient if set, else central differences on `value`.
  std::function<void(const NlpVector& x, NlpVector& grad)> gradient;
  /// Returns the value and fills grad, for functions whose gradient comes with the value (e.g.
  /// by dual numbers); used where a solver asks for both at once.
  std::function<double(const NlpVector& x, NlpVector& grad)> value_and_gradient;
};

/// minimise f(x) subject to lower <= x <= upper, h_i(x) = 0, c_j(x) <= 0.
struct NlpProblem {
  NlpVector lower, upper;             ///< bounds, size n (use +-HUGE_VAL for none)
  NlpFunction objective;
  std::vector<NlpFunction> equalities;    ///< h_i(x) = 0
  std::vector<NlpFunction> inequalities;  ///< c_j(x) <= 0
};

/// Solver tolerances and limits shared by both back-ends.
struct NlpOptions {
  double x_tolerance = 1e-12;           ///< NLopt xtol_abs on every variable
  double f_tolerance = 1e-15;           ///< NLopt ftol_rel
  double tolerance = 1e-12;             ///< Ipopt tol (scaled KKT error)
  double constraint_tolerance = 1e-10;  ///< allowed violation of each constraint (both solvers)
  int max_evaluations = 3000;           ///< NLopt maxeval (objective calls)
  int max_iterations = 300;             ///< Ipopt max_iter
  double finite_difference_step = 1e-6; ///< central-difference step h * max(1, |x_i|)
};
/// "" when valid, else the option, its value and the rule it broke.
std::string validate(const NlpOptions& o);

/// The answer of an NLP solver.
struct NlpResult {
  NlpVector x;                 ///< best point found
  double value = 0.0;          ///< objective at x
  double max_violation = 0.0;  ///< largest constraint or bound violation at x
  SolverSummary summary;
};

/// The NLP back-ends.
enum class NlpSolver { kSlsqp, kIpopt };
constexpr std::array<Spelling<NlpSolver>, 2> option_spellings(NlpSolver) {
  return {{{NlpSolver::kSlsqp, "slsqp", "NLopt's SLSQP"}, {NlpSolver::kIpopt, "ipopt", "Ipopt's interior point"}}};
}
/// "slsqp", "ipopt".
const char* to_string(NlpSolver s);

/// NLopt SLSQP (LD_SLSQP). iterations counts objective calls that asked for a gradient.
NlpResult solve_slsqp(const NlpProblem& problem, const NlpVector& x0,
                      const NlpOptions& options = {});
/// Ipopt with a limited-memory Hessian, quiet (print_level 0, sb yes). MUMPS is not
/// thread-safe, so concurrent calls are serialised by a process-wide mutex.
NlpResult solve_ipopt(const NlpProblem& problem, const NlpVector& x0,
                      const NlpOptions& options = {});
/// Dispatches to solve_slsqp or solve_ipopt.
NlpResult solve_nlp(NlpSolver solver, const NlpProblem& problem, const NlpVector& x0,
                    const NlpOptions& options = {});

/// The gradient of f at x, analytic when f.gradient is set, else central differences with
/// step h * max(1, |x_i|). Adds the number of value calls to *evaluations when given.
void nlp_gradient(const NlpFunction& f, const NlpVector& x, double h, NlpVector& grad,
                  int* evaluations = nullptr);

}  // namespace wristlab
