#pragma once
// What the dense NLP back-ends of numerics/ (slsqp.cpp, ipopt_dense.cpp) share (private to
// numerics/).
#include <string>

#include "wristlab/numerics/nlp.hpp"

namespace wristlab::detail {

/// "" when the problem and the start can be solved, else what is wrong with them.
std::string check_problem(const NlpProblem& p, const NlpVector& x0);

/// The status after a solver stopped: infeasible beats everything else. Sets r.max_violation.
void finish(const NlpProblem& p, const NlpOptions& o, NlpResult& r);

}  // namespace wristlab::detail
