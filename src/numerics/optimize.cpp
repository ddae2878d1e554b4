#include "wristlab/numerics/optimize.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <nlopt.h>

#include "ipopt_support.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>

namespace wristlab {

namespace detail {
// MUMPS (sequential, Ipopt 3.11) keeps global state: one Ipopt solve at a time per process.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace detail

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative resolution of Brent's methods: sqrt(machine epsilon) for minimisation (a minimum is
// resolved from function values only to that order), 2 eps for roots.
const double kBrentMinRelative = std::sqrt(DBL_EPSILON);
constexpr double kBrentRootRelative = 2.0 * DBL_EPSILON;

double finite_or_inf(double v) { return std::isfinite(v) ? v : kInf; }

}  // namespace

const char* to_string(SolverStatus s) {
  switch (s) {
    case SolverStatus::kConverged: return "converged";
    case SolverStatus::kMaxIterations: return "max-iterations";
    case SolverStatus::kInfeasible: return "infeasible";
    case SolverStatus::kFailed: return "failed";
  }
  return "failed";
}

const char* to_string(NlpSolver s) { return spelling(s).data(); }

std::string validate(const ScanOptions& o) {
  std::ostringstream os;
  if (o.scan_points < 3) os << "scan_points (" << o.scan_points << ") must be >= 3";
  else if (!(o.x_tolerance > 0.0) || !std::isfinite(o.x_tolerance))
    os << "x_tolerance (" << o.x_tolerance << ") must be positive";
  else if (o.max_iterations < 1) os << "max_iterations (" << o.max_iterations << ") must be >= 1";
  return os.str();
}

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
// Brent's methods (R. P. Brent, Algorithms for Minimization without Derivatives, 1973)
// ---------------------------------------------------------------------------------------------

ScalarMinimum brent_minimize(const ScalarFunction& f, double a, double b, double x_tolerance,
                             int max_iterations) {
  const double c = 0.5 * (3.0 - std::sqrt(5.0));  // golden-section ratio
  ScalarMinimum r;
  if (!(a < b) || !std::isfinite(a) || !std::isfinite(b)) {
    r.summary.message = "brent_minimize: the interval is empty or not finite";
    return r;
  }
  double x = a + c * (b - a), w = x, v = x;
  double fx = finite_or_inf(f(x)), fw = fx, fv = fx;
  int evaluations = 1;
  double d = 0.0, e = 0.0;
  int it = 0;
  bool converged = false;
  for (; it < max_iterations; ++it) {
    const double m = 0.5 * (a + b);
    const double tol = kBrentMinRelative * std::abs(x) + x_tolerance / 3.0;
    const double t2 = 2.0 * tol;
    if (std::abs(x - m) <= t2 - 0.5 * (b - a)) {
      converged = true;
      break;
    }
    // Try a parabola through (v, w, x); fall back to a golden-section step.
    double p = 0.0, q = 0.0, rr = 0.0;
    if (std::abs(e) > tol) {
      rr = (x - w) * (fx - fv);
      q = (x - v) * (fx - fw);
      p = (x - v) * q - (x - w) * rr;
      q = 2.0 * (q - rr);
      if (q > 0.0) p = -p;
      else q = -q;
      rr = e;
      e = d;
    }
    if (std::isfinite(p) && std::isfinite(q) && std::abs(p) < std::abs(0.5 * q * rr) &&
        p > q * (a - x) && p < q * (b - x)) {
      d = p / q;
      const double u = x + d;
      if (u - a < t2 || b - u < t2) d = x < m ? tol : -tol;
    } else {
      e = (x < m ? b : a) - x;
      d = c * e;
    }
    const double u = x + (std::abs(d) >= tol ? d : (d > 0.0 ? tol : -tol));
    const double fu = finite_or_inf(f(u));
    ++evaluations;
    // Shrink the bracket and keep the three best points.
    if (fu <= fx) {
      if (u < x) b = x;
      else a = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
    } else {
      if (u < x) a = u;
      else b = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  r.x = x;
  r.value = fx;
  r.local_minima = 1;
  r.summary.iterations = it;
  r.summary.evaluations = evaluations;
  if (!std::isfinite(fx)) {
    r.summary.status = SolverStatus::kFailed;
    r.summary.message = "brent_minimize: the function is not finite near the minimum";
  } else if (converged) {
    r.summary.status = SolverStatus::kConverged;
    r.summary.message = "bracket below tolerance";
  } else {
    r.summary.status = SolverStatus::kMaxIterations;
    r.summary.message = "brent_minimize: " + std::to_string(max_iterations) + " iterations";
  }
  return r;
}

ScalarRoot brent_root(const ScalarFunction& f, double a, double b, double fa, double fb,
                      double x_tolerance, int max_iterations) {
  ScalarRoot r;
  if (!std::isfinite(fa) || !std::isfinite(fb) || (fa > 0.0) == (fb > 0.0)) {
    if (fa == 0.0 || fb == 0.0) {
      r.x = fa == 0.0 ? a : b;
      r.summary.status = SolverStatus::kConverged;
      r.summary.message = "root at an end of the bracket";
      return r;
    }
    r.summary.message = "brent_root: f(a) and f(b) do not bracket a root";
    return r;
  }
  double c = a, fc = fa, d = b - a, e = d;
  int it = 0, evaluations = 0;
  bool converged = false;
  for (; it < max_iterations; ++it) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a, fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the best estimate
      a = b, b = c, c = a;
      fa = fb, fb = fc, fc = fa;
    }
    const double tol = kBrentRootRelative * std::abs(b) + 0.5 * x_tolerance;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) {
      converged = true;
      break;
    }
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      // Secant or inverse quadratic interpolation.
      double p, q;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, rr = fb / fc;
        p = s * (2.0 * m * qq * (qq - rr) - (b - a) * (rr - 1.0));
        q = (qq - 1.0) * (rr - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      else p = -p;
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {  // bisection
      d = m;
      e = m;
    }
    a = b, fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = f(b);
    ++evaluations;
    if (!std::isfinite(fb)) {
      r.x = b;
      r.value = fb;
      r.summary.iterations = it + 1;
      r.summary.evaluations = evaluations;
      r.summary.message = "brent_root: the function is not finite inside the bracket";
      return r;
    }
  }
  r.x = b;
  r.value = fb;
  r.summary.iterations = it;
  r.summary.evaluations = evaluations;
  r.summary.status = converged ? SolverStatus::kConverged : SolverStatus::kMaxIterations;
  r.summary.message = converged ? "bracket below tolerance"
                                : "brent_root: " + std::to_string(max_iterations) + " iterations";
  return r;
}

// ---------------------------------------------------------------------------------------------
// Scans
// ---------------------------------------------------------------------------------------------

ScalarMinimum minimize_scalar_global(const ScalarFunction& f, double lo, double hi,
                                     const ScanOptions& o) {
  ScalarMinimum best;
  if (const std::string e = validate(o); !e.empty()) {
    best.summary.message = "minimize_scalar_global: " + e;
    return best;
  }
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    best.summary.message = "minimize_scalar_global: the interval is empty or not finite";
    return best;
  }
  // Dense scan.
  const int n = o.scan_points;
  std::vector<double> xs(static_cast<std::size_t>(n)), fs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    xs[i] = i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
    fs[i] = finite_or_inf(f(xs[i]));
  }
  int evaluations = n, iterations = 0;
  // Local minima of the scan (the first of a run of equal values), best first; refine each.
  std::vector<int> minima;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(fs[i])) continue;
    const bool left = i == 0 || fs[i] < fs[i - 1];
    const bool right = i == n - 1 || fs[i] <= fs[i + 1];
    if (left && right) minima.push_back(i);
  }
  if (minima.empty()) {
    best.summary.evaluations = evaluations;
    best.summary.message = "minimize_scalar_global: the function is not finite anywhere on the scan";
    return best;
  }
  constexpr std::size_t kMaxRefined = 16;  // enough for any smooth cost; bounds the work on noise
  std::sort(minima.begin(), minima.end(), [&](int a, int b) { return fs[a] < fs[b] || (fs[a] == fs[b] && a < b); });
  if (minima.size() > kMaxRefined) minima.resize(kMaxRefined);
  bool have = false;
  for (int i : minima) {
    const double a = xs[std::max(i - 1, 0)], b = xs[std::min(i + 1, n - 1)];
    ScalarMinimum m = brent_minimize(f, a, b, o.x_tolerance, o.max_iterations);
    evaluations += m.summary.evaluations;
    iterations += m.summary.iterations;
    if (m.summary.status == SolverStatus::kFailed || m.value > fs[i]) {
      // Keep the scanned point when the refinement did not improve on it.
      m.x = xs[i];
      m.value = fs[i];
    }
    if (!have || m.value < best.value) {
      best = m;
      have = true;
    }
  }
  best.local_minima = static_cast<int>(minima.size());
  best.summary.evaluations = evaluations;
  best.summary.iterations = iterations;
  return best;
}

ScalarRoots find_roots(const ScalarFunction& f, double lo, double hi, const ScanOptions& o) {
  ScalarRoots out;
  if (const std::string e = validate(o); !e.empty()) {
    out.summary.message = "find_roots: " + e;
    return out;
  }
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    out.summary.message = "find_roots: the interval is empty or not finite";
    return out;
  }
  const int n = o.scan_points;
  double x_prev = lo, f_prev = f(lo);
  int evaluations = 1, iterations = 0;
  bool all_converged = true;
  std::string failure;
  for (int i = 1; i < n; ++i) {
    const double x = i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
    const double fx = f(x);
    ++evaluations;
    if (std::isfinite(f_prev) && std::isfinite(fx)) {
      if (f_prev == 0.0) {
        out.roots.push_back(x_prev);
      } else if ((f_prev > 0.0) != (fx > 0.0) && fx != 0.0) {
        const ScalarRoot r = brent_root(f, x_prev, x, f_prev, fx, o.x_tolerance, o.max_iterations);
        evaluations += r.summary.evaluations;
        iterations += r.summary.iterations;
        if (r.summary.ok()) out.roots.push_back(r.x);
        else {
          all_converged = false;
          failure = r.summary.message;
        }
      }
    }
    x_prev = x;
    f_prev = fx;
  }
  if (std::isfinite(f_prev) && f_prev == 0.0) out.roots.push_back(x_prev);
  out.summary.evaluations = evaluations;
  out.summary.iterations = iterations;
  if (out.roots.empty()) {
    out.summary.status = SolverStatus::kFailed;
    out.summary.message = failure.empty() ? "find_roots: no sign change on the interval" : failure;
  } else if (!all_converged) {
    out.summary.status = SolverStatus::kMaxIterations;
    out.summary.message = failure;
  } else {
    out.summary.status = SolverStatus::kConverged;
    out.summary.message = std::to_string(out.roots.size()) + " root(s)";
  }
  return out;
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

// Largest violation of bounds and constraints at x.
double max_violation(const NlpProblem& p, const NlpVector& x) {
  double v = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    v = std::max({v, p.lower[i] - x[i], x[i] - p.upper[i]});
  for (const NlpFunction& h : p.equalities) v = std::max(v, std::abs(h.value(x)));
  for (const NlpFunction& c : p.inequalities) v = std::max(v, c.value(x));
  return std::isfinite(v) ? v : kInf;
}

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

// --- NLopt ---------------------------------------------------------------------------------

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

// --- Ipopt ---------------------------------------------------------------------------------

namespace {

using Ipopt::Index;
using Ipopt::Number;

// The problem as an Ipopt TNLP: dense Jacobian, no Hessian (limited-memory approximation).
class DenseTnlp : public Ipopt::TNLP {
 public:
  DenseTnlp(const NlpProblem& p, const NlpVector& x0, double h)
      : p_(p), x0_(x0), h_(h), n_(static_cast<Index>(x0.size())),
        m_(static_cast<Index>(p.equalities.size() + p.inequalities.size())) {
    best_x_ = x0;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::isfinite(p_.lower[i]) ? p_.lower[i] : -1e19;
      x_u[i] = std::isfinite(p_.upper[i]) ? p_.upper[i] : 1e19;
    }
    const Index neq = static_cast<Index>(p_.equalities.size());
    for (Index j = 0; j < m; ++j) {
      g_l[j] = j < neq ? 0.0 : -1e19;  // Ipopt's default nlp_lower_bound_inf
      g_u[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = std::clamp(x0_[i], p_.lower[i], p_.upper[i]);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = p_.objective.value(vec(n, x));
    ++evaluations_;
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    NlpVector g;
    nlp_gradient(p_.objective, vec(n, x), h_, g, &evaluations_);
    for (Index i = 0; i < n; ++i) grad_f[i] = g[i];
    return g.allFinite();
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const NlpVector xv = vec(n, x);
    for (Index j = 0; j < m; ++j) g[j] = constraint(j).value(xv);
    evaluations_ += m;
    for (Index j = 0; j < m; ++j)
      if (!std::isfinite(g[j])) return false;
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      for (Index j = 0; j < m; ++j)
        for (Index i = 0; i < n; ++i) {
          iRow[j * n + i] = j;
          jCol[j * n + i] = i;
        }
      return true;
    }
    const NlpVector xv = vec(n, x);
    NlpVector g;
    for (Index j = 0; j < m; ++j) {
      nlp_gradient(constraint(j), xv, h_, g, &evaluations_);
      for (Index i = 0; i < n; ++i) values[j * n + i] = g[i];
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    best_x_ = vec(n, x);
    best_f_ = obj_value;
  }

  const NlpVector& x() const { return best_x_; }
  double f() const { return best_f_; }
  int evaluations() const { return evaluations_; }

 private:
  static NlpVector vec(Index n, const Number* x) { return Eigen::Map<const Eigen::VectorXd>(x, n); }
  const NlpFunction& constraint(Index j) const {
    const std::size_t neq = p_.equalities.size();
    const auto k = static_cast<std::size_t>(j);
    return k < neq ? p_.equalities[k] : p_.inequalities[k - neq];
  }
  const NlpProblem& p_;
  NlpVector x0_;
  double h_;
  Index n_, m_;
  NlpVector best_x_;
  double best_f_ = std::numeric_limits<double>::quiet_NaN();
  int evaluations_ = 0;
};

}  // namespace

namespace detail {

std::string ipopt_code(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Ipopt Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Ipopt Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Ipopt Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Ipopt Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Ipopt Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "Ipopt User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Ipopt Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Ipopt Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Ipopt Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Ipopt Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Ipopt Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Ipopt Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Ipopt Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Ipopt Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Ipopt Invalid_Number_Detected";
    default: return "Ipopt status " + std::to_string(static_cast<int>(s));
  }
}

}  // namespace detail

using detail::ipopt_code;

NlpResult solve_ipopt(const NlpProblem& p, const NlpVector& x0, const NlpOptions& o) {
  NlpResult r;
  r.x = x0;
  if (std::string e = check_problem(p, x0); !e.empty() || !(e = validate(o)).empty()) {
    r.summary.message = "solve_ipopt: " + e;
    return r;
  }
  std::lock_guard<std::mutex> lock(detail::ipopt_mutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> opts = app->Options();
  bool set = opts->SetIntegerValue("print_level", 0) && opts->SetStringValue("sb", "yes") &&
             opts->SetNumericValue("tol", o.tolerance) &&
             opts->SetNumericValue("constr_viol_tol", o.constraint_tolerance) &&
             // Ipopt relaxes bounds (also of inequality constraints) by 1e-8 by default; keep
             // the relaxation below the violation this wrapper accepts.
             opts->SetNumericValue("bound_relax_factor", 0.1 * o.constraint_tolerance) &&
             opts->SetIntegerValue("max_iter", o.max_iterations) &&
             opts->SetStringValue("hessian_approximation", "limited-memory") &&
             opts->SetStringValue("mu_strategy", "adaptive");
  if (!set) {
    r.summary.message = "solve_ipopt: setting an Ipopt option failed";
    return r;
  }
  // An empty file name: no ipopt.opt is read from the working directory.
  if (const auto init = app->Initialize(""); init != Ipopt::Solve_Succeeded) {
    r.summary.message = "solve_ipopt: IpoptApplication::Initialize: " + ipopt_code(init);
    return r;
  }
  Ipopt::SmartPtr<DenseTnlp> tnlp = new DenseTnlp(p, x0, o.finite_difference_step);
  Ipopt::ApplicationReturnStatus status;
  try {
    status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  } catch (const std::exception& e) {
    r.summary.message = std::string("solve_ipopt: ") + e.what();
    return r;
  }
  r.x = tnlp->x();
  r.value = p.objective.value(r.x);
  r.summary.evaluations = tnlp->evaluations() + 1;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
    r.summary.iterations = stats->IterationCount();
  r.summary.message = ipopt_code(status);
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: r.summary.status = SolverStatus::kConverged; break;
    case Ipopt::Infeasible_Problem_Detected: r.summary.status = SolverStatus::kInfeasible; break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: r.summary.status = SolverStatus::kMaxIterations; break;
    default: r.summary.status = SolverStatus::kFailed; break;
  }
  finish(p, o, r);
  return r;
}

NlpResult solve_nlp(NlpSolver solver, const NlpProblem& problem, const NlpVector& x0,
                    const NlpOptions& options) {
  return solver == NlpSolver::kSlsqp ? solve_slsqp(problem, x0, options)
                                     : solve_ipopt(problem, x0, options);
}

}  // namespace wristlab
