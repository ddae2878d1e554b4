#include "wristlab/numerics/ipopt_dense.hpp"

#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ipopt_support.hpp"
#include "nlp_support.hpp"

namespace wristlab {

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

using detail::check_problem;
using detail::finish;

NlpResult solve_ipopt(const NlpProblem& p, const NlpVector& x0, const NlpOptions& o) {
  NlpResult r;
  r.x = x0;
  if (std::string e = check_problem(p, x0); !e.empty() || !(e = validate(o)).empty()) {
    r.summary.message = "solve_ipopt: " + e;
    return r;
  }
  Ipopt::SmartPtr<DenseTnlp> tnlp = new DenseTnlp(p, x0, o.finite_difference_step);
  detail::IpoptSettings settings;
  settings.tolerance = o.tolerance;
  settings.constraint_tolerance = o.constraint_tolerance;
  settings.max_iterations = o.max_iterations;
  const detail::IpoptRun run =
      detail::run_ipopt(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)), settings, "solve_ipopt");
  r.summary = run.summary;
  if (!run.optimized) return r;
  r.x = tnlp->x();
  r.value = p.objective.value(r.x);
  r.summary.evaluations = tnlp->evaluations() + 1;
  finish(p, o, r);
  return r;
}

}  // namespace wristlab
