#pragma once
/// \file numerics/solver_summary.hpp
/// What the optimisers of numerics/ report instead of a bare bool: how the solver ended, its
/// own message, iterations and evaluations (numerics/scalar_search.hpp, numerics/nlp.hpp,
/// numerics/sparse_nlp.hpp).

#include <string>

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

}  // namespace wristlab
