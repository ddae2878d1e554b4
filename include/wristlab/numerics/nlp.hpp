#pragma once
/// \file numerics/nlp.hpp
/// Small dense constrained NLPs (bounds, equality and inequality constraints), one problem
/// definition for both back-ends: NLopt's SLSQP (numerics/slsqp.hpp) and Ipopt (3.11, MUMPS;
/// numerics/ipopt_dense.hpp), chosen by NlpSolver in solve_nlp. Gradients are analytic when
/// given, otherwise central differences.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/numerics/solver_summary.hpp"

namespace wristlab {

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

/// Dispatches to solve_slsqp (numerics/slsqp.hpp) or solve_ipopt (numerics/ipopt_dense.hpp).
NlpResult solve_nlp(NlpSolver solver, const NlpProblem& problem, const NlpVector& x0,
                    const NlpOptions& options = {});

/// The gradient of f at x, analytic when f.gradient is set, else central differences with
/// step h * max(1, |x_i|). Adds the number of value calls to *evaluations when given.
void nlp_gradient(const NlpFunction& f, const NlpVector& x, double h, NlpVector& grad,
                  int* evaluations = nullptr);

}  // namespace wristlab
