#include "wristlab/numerics/solver_summary.hpp"

namespace wristlab {

const char* to_string(SolverStatus s) {
  switch (s) {
    case SolverStatus::kConverged: return "converged";
    case SolverStatus::kMaxIterations: return "max-iterations";
    case SolverStatus::kInfeasible: return "infeasible";
    case SolverStatus::kFailed: return "failed";
  }
  return "failed";
}

}  // namespace wristlab
