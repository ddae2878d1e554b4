#pragma once
/// \file numerics/slsqp.hpp
/// The small dense NLPs of numerics/nlp.hpp solved by NLopt's SLSQP.

#include "wristlab/numerics/nlp.hpp"

namespace wristlab {

/// NLopt SLSQP (LD_SLSQP). iterations counts objective calls that asked for a gradient.
NlpResult solve_slsqp(const NlpProblem& problem, const NlpVector& x0,
                      const NlpOptions& options = {});

}  // namespace wristlab
