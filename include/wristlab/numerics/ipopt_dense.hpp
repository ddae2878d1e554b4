#pragma once
/// \file numerics/ipopt_dense.hpp
/// The small dense NLPs of numerics/nlp.hpp solved by Ipopt (3.11, MUMPS), with a dense
/// constraint Jacobian and no Hessian. Large sparse problems: numerics/sparse_nlp.hpp.

#include "wristlab/numerics/nlp.hpp"

namespace wristlab {

/// Ipopt with a limited-memory Hessian, quiet (print_level 0, sb yes). MUMPS is not
/// thread-safe, so concurrent calls are serialised by a process-wide mutex.
NlpResult solve_ipopt(const NlpProblem& problem, const NlpVector& x0,
                      const NlpOptions& options = {});

}  // namespace wristlab
