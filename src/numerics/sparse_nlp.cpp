#include "wristlab/numerics/sparse_nlp.hpp"

#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ipopt_support.hpp"
#include "wristlab/numerics/newton_kkt.hpp"

namespace wristlab {

const std::vector<SparseEntry>& SparseNlp::hessian_structure() const {
  static const std::vector<SparseEntry> kNone;
  return kNone;
}

void SparseNlp::hessian_values(const Eigen::VectorXd&, double, const Eigen::VectorXd&, double*) {}

const char* to_string(HessianMode m) {
  return spelling(m).data();
}

std::string validate(const SparseNlpOptions& o) {
  std::ostringstream os;
  if (!(o.tolerance > 0.0)) os << "tolerance (" << o.tolerance << ") must be positive";
  else if (!(o.constraint_tolerance > 0.0))
    os << "constraint_tolerance (" << o.constraint_tolerance << ") must be positive";
  else if (o.max_iterations < 1) os << "max_iterations (" << o.max_iterations << ") must be >= 1";
  return os.str();
}

namespace {

using Ipopt::Index;
using Ipopt::Number;
constexpr double kIpoptInfinity = 1e19;  // Ipopt's default nlp_lower/upper_bound_inf

double ipopt_bound(double b) {
  return std::isfinite(b) ? b : (b > 0 ? kIpoptInfinity : -kIpoptInfinity);
}

// The SparseNlp as an Ipopt TNLP; keeps the last iterate.
class SparseTnlp : public Ipopt::TNLP {
 public:
  SparseTnlp(SparseNlp& nlp, const Eigen::VectorXd& x0, bool exact_hessian)
      : nlp_(nlp), x0_(x0), exact_(exact_hessian), x_(x0) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.variables();
    m = nlp_.constraints();
    nnz_jac_g = static_cast<Index>(nlp_.jacobian_structure().size());
    nnz_h_lag = exact_ ? static_cast<Index>(nlp_.hessian_structure().size()) : 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    Eigen::VectorXd xl, xu, gl, gu;
    nlp_.bounds(xl, xu, gl, gu);
    for (Index i = 0; i < n; ++i) {
      x_l[i] = ipopt_bound(xl[i]);
      x_u[i] = ipopt_bound(xu[i]);
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = ipopt_bound(gl[j]);
      g_u[j] = ipopt_bound(gu[j]);
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = nlp_.objective(vec(n, x));
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    Eigen::VectorXd g;
    nlp_.gradient(vec(n, x), g);
    std::copy(g.data(), g.data() + n, grad_f);
    return g.allFinite();
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::VectorXd gv;
    nlp_.constraint_values(vec(n, x), gv);
    std::copy(gv.data(), gv.data() + m, g);
    return gv.allFinite();
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      const auto& s = nlp_.jacobian_structure();
      for (Index k = 0; k < nele_jac; ++k) {
        iRow[k] = s[static_cast<std::size_t>(k)].row;
        jCol[k] = s[static_cast<std::size_t>(k)].col;
      }
      return true;
    }
    nlp_.jacobian_values(vec(n, x), values);
    return std::all_of(values, values + nele_jac, [](double v) { return std::isfinite(v); });
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index nele_hess, Index* iRow, Index* jCol, Number* values) override {
    if (!exact_) return false;
    if (!values) {
      const auto& s = nlp_.hessian_structure();
      for (Index k = 0; k < nele_hess; ++k) {
        iRow[k] = s[static_cast<std::size_t>(k)].row;
        jCol[k] = s[static_cast<std::size_t>(k)].col;
      }
      return true;
    }
    nlp_.hessian_values(vec(n, x), obj_factor, Eigen::Map<const Eigen::VectorXd>(lambda, m), values);
    return std::all_of(values, values + nele_hess, [](double v) { return std::isfinite(v); });
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = vec(n, x);
  }
  const Eigen::VectorXd& x() const { return x_; }

 private:
  static Eigen::VectorXd vec(Index n, const Number* x) { return Eigen::Map<const Eigen::VectorXd>(x, n); }
  SparseNlp& nlp_;
  Eigen::VectorXd x0_;
  bool exact_;
  Eigen::VectorXd x_;
};

double max_violation(SparseNlp& nlp, const Eigen::VectorXd& x) {
  Eigen::VectorXd xl, xu, gl, gu, g;
  nlp.bounds(xl, xu, gl, gu);
  nlp.constraint_values(x, g);
  double v = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) v = std::max({v, xl[i] - x[i], x[i] - xu[i]});
  for (Eigen::Index j = 0; j < g.size(); ++j) v = std::max({v, gl[j] - g[j], g[j] - gu[j]});
  return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
}

}  // namespace

SparseNlpResult solve_sparse_ipopt(SparseNlp& nlp, const Eigen::VectorXd& x0,
                                   const SparseNlpOptions& o) {
  SparseNlpResult r;
  r.x = x0;
  if (const std::string e = validate(o); !e.empty()) {
    r.summary.message = "solve_sparse_ipopt: " + e;
    return r;
  }
  if (x0.size() != nlp.variables() || !x0.allFinite()) {
    r.summary.message = "solve_sparse_ipopt: the start has the wrong size or is not finite";
    return r;
  }
  const bool exact = o.hessian == HessianMode::kExact && nlp.has_hessian();
  Ipopt::SmartPtr<SparseTnlp> tnlp = new SparseTnlp(nlp, x0, exact);
  detail::IpoptSettings settings;
  settings.tolerance = o.tolerance;
  settings.constraint_tolerance = o.constraint_tolerance;
  settings.max_iterations = o.max_iterations;
  settings.exact_hessian = exact;
  // Ipopt's default MUMPS workspace is 1000 % above MUMPS's estimate, allocated and cleared at
  // every solve; for these banded KKT systems the estimate plus a margin suffices (Ipopt
  // enlarges it and refactorises if MUMPS asks for more).
  settings.mumps_mem_percent = 50;
  const detail::IpoptRun run = detail::run_ipopt(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)),
                                                 settings, "solve_sparse_ipopt");
  r.summary = run.summary;
  if (!run.optimized) return r;
  r.x = tnlp->x();
  if (!r.x.allFinite()) {
    r.summary.status = SolverStatus::kFailed;
    r.summary.message += " (non-finite result)";
    r.objective = std::numeric_limits<double>::quiet_NaN();
    r.max_violation = std::numeric_limits<double>::infinity();
    return r;
  }
  r.objective = nlp.objective(r.x);
  r.max_violation = max_violation(nlp, r.x);
  if (r.summary.status == SolverStatus::kConverged && r.max_violation > o.constraint_tolerance) {
    r.summary.status = SolverStatus::kInfeasible;
    std::ostringstream os;
    os << " (constraint violation " << r.max_violation << " > " << o.constraint_tolerance << ")";
    r.summary.message += os.str();
  }
  return r;
}

SparseNlpResult solve_sparse_nlp(SparseNlp& nlp, const Eigen::VectorXd& x0, const SparseNlpOptions& o) {
  if (o.solver == SparseSolver::kIpopt || o.hessian != HessianMode::kExact) return solve_sparse_ipopt(nlp, x0, o);
  SparseNlpOptions newton = o;
  newton.max_iterations = std::min(o.max_iterations, 50);
  SparseNlpResult r = solve_sparse_newton(nlp, x0, newton);
  if (r.summary.ok()) return r;
  const std::string why = r.summary.message;
  r = solve_sparse_ipopt(nlp, x0, o);
  r.summary.message += " (" + why + ")";
  return r;
}

DerivativeCheck check_derivatives(SparseNlp& nlp, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& multipliers, double h) {
  DerivativeCheck c;
  const int n = nlp.variables(), m = nlp.constraints();
  // The analytic derivatives as dense matrices.
  Eigen::VectorXd grad;
  nlp.gradient(x, grad);
  const auto& js = nlp.jacobian_structure();
  std::vector<double> jv(js.size());
  nlp.jacobian_values(x, jv.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
  for (std::size_t k = 0; k < js.size(); ++k) J(js[k].row, js[k].col) += jv[k];
  c.jacobian_scale = J.cwiseAbs().maxCoeff();

  // Central differences of f and g, column by column.
  Eigen::VectorXd xp = x, gp, gm;
  Eigen::MatrixXd Jfd(m, n);
  Eigen::VectorXd gfd(n);
  for (int i = 0; i < n; ++i) {
    const double hi = h * std::max(1.0, std::abs(x[i]));
    xp[i] = x[i] + hi;
    const double fp = nlp.objective(xp);
    nlp.constraint_values(xp, gp);
    xp[i] = x[i] - hi;
    const double fm = nlp.objective(xp);
    nlp.constraint_values(xp, gm);
    xp[i] = x[i];
    gfd[i] = (fp - fm) / (2.0 * hi);
    Jfd.col(i) = (gp - gm) / (2.0 * hi);
  }
  c.gradient = (grad - gfd).cwiseAbs().maxCoeff();
  c.jacobian = (J - Jfd).cwiseAbs().maxCoeff();
  if (!nlp.has_hessian()) return c;

  // Hessian of the Lagrangian against differences of its gradient.
  const auto& hs = nlp.hessian_structure();
  std::vector<double> hv(hs.size());
  nlp.hessian_values(x, 1.0, multipliers, hv.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < hs.size(); ++k) H(hs[k].row, hs[k].col) += hv[k];
  c.hessian_scale = H.cwiseAbs().maxCoeff();
  const auto lagrangian_gradient = [&](const Eigen::VectorXd& at) {
    Eigen::VectorXd g;
    nlp.gradient(at, g);
    std::vector<double> v(js.size());
    nlp.jacobian_values(at, v.data());
    for (std::size_t k = 0; k < js.size(); ++k) g[js[k].col] += multipliers[js[k].row] * v[k];
    return g;
  };
  for (int i = 0; i < n; ++i) {
    const double hi = h * std::max(1.0, std::abs(x[i]));
    xp[i] = x[i] + hi;
    const Eigen::VectorXd lp = lagrangian_gradient(xp);
    xp[i] = x[i] - hi;
    const Eigen::VectorXd lm = lagrangian_gradient(xp);
    xp[i] = x[i];
    const Eigen::VectorXd col = (lp - lm) / (2.0 * hi);
    for (int r = i; r < n; ++r) c.hessian = std::max(c.hessian, std::abs(H(r, i) - col[r]));
  }
  return c;
}

}  // namespace wristlab
