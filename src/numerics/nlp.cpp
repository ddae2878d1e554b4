#include "wristlab/numerics/nlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "nlp_support.hpp"
#include "wristlab/numerics/ipopt_dense.hpp"
#include "wristlab/numerics/slsqp.hpp"

namespace wristlab {

const char* to_string(NlpSolver s) { return spelling(s).data(); }

std::string validate(const NlpOptions& o) {
  std::ostringstream os;
  if (!(o.x_tolerance >= 0.0)) os << "x_tolerance (" << o.x_tolerance << ") must be >= 0";
  else if (!(o.f_tolerance >= 0.0)) os << "f_tolerance (" << o.f_tolerance << ") must be >= 0";
  else if (!(o.tolerance > 0.0)) os << "tolerance (" << o.tolerance << ") must be positive";
  else if (!(o.constraint_tolerance > 0.0))
    os << "constraint_tolerance (" << o.constraint_tolerance << ") must be positive";
  else if (o.max_evaluations < 1) os << "max_evaluations (" << o.max_evaluations << ") must be >= 1";
  else if (o.max_iterations < 1) os << "max_iterations (" << o.max_iterations << ") must be >= 1";
  else if (!(o.finite_difference_step > 0.0) || o.finite_difference_step > 0.1)
    os << "finite_difference_step (" << o.finite_difference_step << ") must be in (0, 0.1]";
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// NLP helpers
// ---------------------------------------------------------------------------------------------

void nlp_gradient(const NlpFunction& f, const NlpVector& x, double h, NlpVector& grad,
                  int* evaluations) {
  grad.resize(x.size());
  if (f.gradient) {
    f.gradient(x, grad);
    return;
  }
  if (f.value_and_gradient) {
    f.value_and_gradient(x, grad);
    if (evaluations) ++*evaluations;
    return;
  }
  NlpVector xp = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double hi = h * std::max(1.0, std::abs(x[i]));
    xp[i] = x[i] + hi;
    const double fp = f.value(xp);
    xp[i] = x[i] - hi;
    const double fm = f.value(xp);
    xp[i] = x[i];
    grad[i] = (fp - fm) / (2.0 * hi);
  }
  if (evaluations) *evaluations += 2 * static_cast<int>(x.size());
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Largest violation of bounds and constraints at x.
double max_violation(const NlpProblem& p, const NlpVector& x) {
  double v = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    v = std::max({v, p.lower[i] - x[i], x[i] - p.upper[i]});
  for (const NlpFunction& h : p.equalities) v = std::max(v, std::abs(h.value(x)));
  for (const NlpFunction& c : p.inequalities) v = std::max(v, c.value(x));
  return std::isfinite(v) ? v : kInf;
}

}  // namespace

namespace detail {

std::string check_problem(const NlpProblem& p, const NlpVector& x0) {
  const Eigen::Index n = x0.size();
  if (n < 1 || n > kMaxNlpVariables)
    return "the number of variables (" + std::to_string(n) + ") must be in [1, " +
           std::to_string(kMaxNlpVariables) + "]";
  if (p.lower.size() != n || p.upper.size() != n) return "bounds and start differ in size";
  if (!p.objective.value) return "no objective";
  for (const auto& h : p.equalities)
    if (!h.value) return "an equality constraint has no value function";
  for (const auto& c : p.inequalities)
    if (!c.value) return "an inequality constraint has no value function";
  if (!x0.allFinite()) return "the start is not finite";
  return "";
}

// The status after a solver stopped: infeasible beats everything else.
void finish(const NlpProblem& p, const NlpOptions& o, NlpResult& r) {
  r.max_violation = max_violation(p, r.x);
  if (!std::isfinite(r.value) || !r.x.allFinite()) {
    r.summary.status = SolverStatus::kFailed;
    r.summary.message += " (non-finite result)";
  } else if (r.summary.status == SolverStatus::kConverged &&
             r.max_violation > o.constraint_tolerance) {
    r.summary.status = SolverStatus::kInfeasible;
    std::ostringstream os;
    os << " (constraint violation " << r.max_violation << " > " << o.constraint_tolerance << ")";
    r.summary.message += os.str();
  }
}

}  // namespace detail

NlpResult solve_nlp(NlpSolver solver, const NlpProblem& problem, const NlpVector& x0,
                    const NlpOptions& options) {
  return solver == NlpSolver::kSlsqp ? solve_slsqp(problem, x0, options)
                                     : solve_ipopt(problem, x0, options);
}

}  // namespace wristlab
