#pragma once
// The one Ipopt driver of numerics/ (private to numerics/): the dense solve (ipopt_dense.cpp)
// and the sparse one (sparse_nlp.cpp) differ only in their TNLP and a few options.
#include <IpTNLP.hpp>

#include "wristlab/numerics/solver_summary.hpp"

namespace wristlab::detail {

/// The options a solve chooses. Always set besides: print_level 0, sb yes (quiet),
/// bound_relax_factor 0.1 constraint_tolerance and mu_strategy adaptive; no ipopt.opt is read.
struct IpoptSettings {
  double tolerance = 1e-10;             ///< tol (scaled KKT error)
  double constraint_tolerance = 1e-10;  ///< constr_viol_tol
  int max_iterations = 500;             ///< max_iter
  bool exact_hessian = false;           ///< hessian_approximation "exact", else "limited-memory"
  /// > 0: linear_solver "mumps" with this mumps_mem_percent; 0: Ipopt's defaults for both.
  int mumps_mem_percent = 0;
};

/// What a solve gave.
struct IpoptRun {
  /// Ipopt ran to a return status; if not, summary.message says why (status kFailed).
  bool optimized = false;
  /// The return status as a SolverStatus, its name as the message ("Ipopt Solve_Succeeded"),
  /// the iterations and objective evaluations of Ipopt's statistics.
  SolverSummary summary;
};

/// Solves `tnlp` with Ipopt. Ipopt 3.11's sequential MUMPS keeps global state, so one solve
/// runs at a time per process: a process-wide lock is held from creating the application to
/// destroying it. `caller` prefixes the message of a solve that did not run.
IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, const IpoptSettings& settings,
                   const char* caller);

}  // namespace wristlab::detail
