#include "wristlab/numerics/slsqp.hpp"

#include <nlopt.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "nlp_support.hpp"

namespace wristlab {

namespace {

struct NloptOwner {
  nlopt_opt opt;
  explicit NloptOwner(nlopt_opt o) : opt(o) {}
  ~NloptOwner() {
    if (opt) nlopt_destroy(opt);
  }
  NloptOwner(const NloptOwner&) = delete;
  NloptOwner& operator=(const NloptOwner&) = delete;
};

struct NloptCallback {
  const NlpFunction* f = nullptr;
  double h = 0.0;
  int* evaluations = nullptr;
  int* gradient_calls = nullptr;  // only for the objective
};

double nlopt_trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* cb = static_cast<NloptCallback*>(data);
  const NlpVector xv = Eigen::Map<const Eigen::VectorXd>(x, n);
  if (grad && !cb->f->gradient && cb->f->value_and_gradient) {
    NlpVector g(n);
    const double v = cb->f->value_and_gradient(xv, g);
    ++*cb->evaluations;
    for (unsigned i = 0; i < n; ++i) grad[i] = g[i];
    if (cb->gradient_calls) ++*cb->gradient_calls;
    return v;
  }
  const double v = cb->f->value(xv);
  ++*cb->evaluations;
  if (grad) {
    NlpVector g;
    nlp_gradient(*cb->f, xv, cb->h, g, cb->evaluations);
    for (unsigned i = 0; i < n; ++i) grad[i] = g[i];
    if (cb->gradient_calls) ++*cb->gradient_calls;
  }
  return v;
}

std::string nlopt_code(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s ? std::string("NLopt ") + s : "NLopt code " + std::to_string(static_cast<int>(r));
}

}  // namespace

using detail::check_problem;
using detail::finish;

NlpResult solve_slsqp(const NlpProblem& p, const NlpVector& x0, const NlpOptions& o) {
  NlpResult r;
  r.x = x0;
  if (std::string e = check_problem(p, x0); !e.empty() || !(e = validate(o)).empty()) {
    r.summary.message = "solve_slsqp: " + e;
    return r;
  }
  const unsigned n = static_cast<unsigned>(x0.size());
  NloptOwner owner(nlopt_create(NLOPT_LD_SLSQP, n));
  if (!owner.opt) {
    r.summary.message = "solve_slsqp: nlopt_create failed";
    return r;
  }
  int evaluations = 0, gradient_calls = 0;
  NloptCallback obj{&p.objective, o.finite_difference_step, &evaluations, &gradient_calls};
  std::vector<NloptCallback> cons;
  cons.reserve(p.equalities.size() + p.inequalities.size());
  auto check = [&](nlopt_result code, const char* call) {
    if (code < 0) throw std::runtime_error(std::string(call) + ": " + nlopt_code(code));
  };
  try {
    check(nlopt_set_min_objective(owner.opt, nlopt_trampoline, &obj), "nlopt_set_min_objective");
    check(nlopt_set_lower_bounds(owner.opt, p.lower.data()), "nlopt_set_lower_bounds");
    check(nlopt_set_upper_bounds(owner.opt, p.upper.data()), "nlopt_set_upper_bounds");
    for (const NlpFunction& h : p.equalities) {
      cons.push_back({&h, o.finite_difference_step, &evaluations, nullptr});
      check(nlopt_add_equality_constraint(owner.opt, nlopt_trampoline, &cons.back(),
                                          o.constraint_tolerance),
            "nlopt_add_equality_constraint");
    }
    for (const NlpFunction& c : p.inequalities) {
      cons.push_back({&c, o.finite_difference_step, &evaluations, nullptr});
      check(nlopt_add_inequality_constraint(owner.opt, nlopt_trampoline, &cons.back(),
                                            o.constraint_tolerance),
            "nlopt_add_inequality_constraint");
    }
    check(nlopt_set_xtol_abs1(owner.opt, o.x_tolerance), "nlopt_set_xtol_abs1");
    check(nlopt_set_ftol_rel(owner.opt, o.f_tolerance), "nlopt_set_ftol_rel");
    check(nlopt_set_maxeval(owner.opt, o.max_evaluations), "nlopt_set_maxeval");
  } catch (const std::exception& e) {
    r.summary.message = std::string("solve_slsqp: ") + e.what();
    return r;
  }
  // Start inside the bounds.
  double x[kMaxNlpVariables];
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x0[i], p.lower[i], p.upper[i]);
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(owner.opt, x, &f);
  r.x = Eigen::Map<const Eigen::VectorXd>(x, n);
  r.value = p.objective.value(r.x);
  r.summary.evaluations = evaluations + 1;
  r.summary.iterations = gradient_calls;
  r.summary.message = nlopt_code(code);
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:  // SLSQP's usual exit once at machine precision
      r.summary.status = SolverStatus::kConverged;
      break;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED: r.summary.status = SolverStatus::kMaxIterations; break;
    default: r.summary.status = SolverStatus::kFailed; break;
  }
  finish(p, o, r);
  return r;
}

}  // namespace wristlab
