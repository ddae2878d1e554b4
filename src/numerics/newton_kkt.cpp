#include "wristlab/numerics/newton_kkt.hpp"

#include "wristlab/numerics/banded_cholesky.hpp"
#include "wristlab/numerics/banded_lu.hpp"

#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace wristlab {
namespace {

constexpr double kPenalty = 1e4;  // rho = kPenalty max|H| / max|J|^2 in the second-order check
constexpr int kFreeSteps = 10;  // first iterations whose step is taken whole (the first attempt)
// The descent attempt's regularisation H + delta I (as Ipopt's: first 1e-4, then x8, at most
// 1e40; the next iteration starts from a third of the last) and its curvature test.
constexpr double kDeltaFirst = 1e-4, kDeltaMin = 1e-20, kDeltaMax = 1e40, kCurvature = 1e-8;

// The KKT residuals at (x, lambda): dual |grad f + J^T lambda|_inf (free variables only) and
// primal |g - g_lower|_inf; grad, g and the Jacobian's values are left in the arguments.
struct Residual {
  double dual = 0.0, primal = 0.0, gradient = 0.0;
  double squares = 0.0;  // |grad f + J^T lambda|^2 + |c|^2: the merit, which the Newton step decreases
  double sum() const { return squares; }
};

class NewtonSolver {
 public:
  NewtonSolver(SparseNlp& nlp, const SparseNlpOptions& o) : nlp_(nlp), o_(o) {}

  // free_steps: how many first iterations take the whole Newton step (unless non-finite).
  SparseNlpResult solve(const Eigen::VectorXd& x0, int free_steps) {
    SparseNlpResult r;
    if (!start(x0, r)) return r;
    Eigen::VectorXd x = r.x, lambda = Eigen::VectorXd::Zero(m_);
    Residual res = residual(x, lambda);
    int it = 0, evaluations = 1;
    for (;; ++it) {
      if (!std::isfinite(res.sum())) return fail(r, x, it, evaluations, "non-finite values");
      if (converged(res)) break;
      if (it >= o_.max_iterations) {
        r.summary.status = SolverStatus::kMaxIterations;
        return fail(r, x, it, evaluations, "no convergence within max_iterations");
      }
      // The Newton step from the KKT system (gradient, values and Jacobian are current).
      Eigen::VectorXd dx, lambda_new;
      if (const std::string e = step(x, lambda, dx, lambda_new); !e.empty()) return fail(r, x, it, evaluations, e);
      // Halve the step until the KKT residual decreases (Armijo on its square).
      double a = 1.0;
      Eigen::VectorXd xt, lt;
      Residual rt;
      for (;;) {
        xt = x + a * dx;
        lt = lambda + a * (lambda_new - lambda);
        rt = residual(xt, lt);
        ++evaluations;
        if (std::isfinite(rt.sum()) && rt.sum() <= (1.0 - 2e-4 * a) * res.sum()) break;
        // The first steps are taken whole: on the way from a start with a small residual but
        // far from the answer (the free trajectories' boundary layers) the residual first grows
        // (measured: 4-6 whole steps against 13 or more halved ones, or none found).
        if (it < free_steps && std::isfinite(rt.sum())) break;
        a *= 0.5;
        if (a < 1e-6) return fail(r, x, it, evaluations, "the line search found no decrease of the KKT residual");
      }
      x = std::move(xt);
      lambda = std::move(lt);
      res = rt;
    }
    return finish(r, x, lambda, res, it, evaluations);
  }

  // |c|_1 of constraint values g.
  double constraint_l1(const Eigen::VectorXd& g) const {
    double s = 0.0;
    for (int j = 0; j < m_; ++j) s += std::abs(g[j] - gl_[j]);
    return s;
  }

  // dx^T (H + delta I) dx over the free variables, H the last evaluated Hessian (lower triangle).
  double curvature(const Eigen::VectorXd& dx, double delta) const {
    double s = 0.0;
    const auto& hs = nlp_.hessian_structure();
    for (std::size_t k = 0; k < hs.size(); ++k) {
      if (hess_free_[k].first < 0) continue;
      const double v = hess_[k] * dx[hs[k].row] * dx[hs[k].col];
      s += hs[k].row == hs[k].col ? v : 2.0 * v;
    }
    return s + delta * dx.squaredNorm();
  }

  // After convergence to a KKT point: the second-order check and the bounds.
  SparseNlpResult finish(SparseNlpResult& r, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                         const Residual& res, int it, int evaluations) {
    // Converged to a KKT point: it must be a strict local minimum (Newton's method also finds
    // saddles and maxima), checked by the positive definiteness of H + rho J^T J on the free
    // variables, which implies that of the Hessian on the constraints' null space (a check that
    // may refuse a minimum for too small a rho, never accept a saddle; refused, Ipopt decides).
    // The Hessian of the last iteration serves (at the iterate one step, of the size of the
    // tolerances, before the answer); a solve that needed no step evaluates it here.
    if (const std::string e = second_order_check(x, lambda, it == 0); !e.empty()) return fail(r, x, it, evaluations, e);
    // Converged: every bound that is not fixed must be inactive (else Ipopt's answer is needed).
    for (int i = 0; i < n_; ++i)
      if (!fixed_[static_cast<std::size_t>(i)] && (x[i] <= xl_[i] || x[i] >= xu_[i]))
        return fail(r, x, it, evaluations, "bound of variable " + std::to_string(i) + " active at the answer");
    r.x = x;
    r.objective = nlp_.objective(x);
    r.max_violation = res.primal;
    r.summary.status = SolverStatus::kConverged;
    r.summary.iterations = it;
    r.summary.evaluations = evaluations;
    r.summary.message = "newton: converged";
    return r;
  }

  // The descent attempt: a line-search SQP. The Hessian block is regularised, H + delta I,
  // until the step has positive curvature, dx^T (H + delta I) dx >= kCurvature |dx|^2 (an
  // inertia-free test after Chiang and Zavala 2016, as an LU gives no inertia), or already
  // descends the l1 merit f + nu |c|_1 (nu >= 1.1 max|lambda_new|; the curvature test alone kept
  // delta ~1e-8 near the answer, where dx has a normal part, and the convergence linear); steps
  // halved until Armijo holds on the merit. Without regularisation and with whole steps near
  // the answer it is Newton's method.
  SparseNlpResult solve_descent(const Eigen::VectorXd& x0) {
    SparseNlpResult r;
    if (!start(x0, r)) return r;
    Eigen::VectorXd x = r.x, lambda = Eigen::VectorXd::Zero(m_);
    Residual res = residual(x, lambda);
    int it = 0, evaluations = 1;
    double nu = 0.0, last_delta = 0.0;
    Eigen::VectorXd g;
    for (;; ++it) {
      if (!std::isfinite(res.sum())) return fail(r, x, it, evaluations, "non-finite values");
      if (converged(res)) break;
      if (it >= o_.max_iterations) {
        r.summary.status = SolverStatus::kMaxIterations;
        return fail(r, x, it, evaluations, "no convergence within max_iterations");
      }
      const Eigen::VectorXd grad = grad_;
      const double violation = constraint_l1(g_);
      Eigen::VectorXd dx, lambda_new;
      double delta = 0.0;
      for (bool first = true;; first = false) {
        const std::string e = step(x, lambda, dx, lambda_new, delta, first);
        if (!e.empty() && e.find("singular") == std::string::npos) return fail(r, x, it, evaluations, e);
        // Accepted: positive curvature, or a descent direction of the merit already (a singular
        // KKT matrix is regularised too).
        if (e.empty() && (curvature(dx, delta) >= kCurvature * dx.squaredNorm() ||
                          grad.dot(dx) - std::max(nu, 1.1 * lambda_new.cwiseAbs().maxCoeff()) * violation < 0.0))
          break;
        delta = delta == 0.0 ? (last_delta > 0.0 ? std::max(kDeltaMin, last_delta / 3.0) : kDeltaFirst) : 8.0 * delta;
        if (delta > kDeltaMax) return fail(r, x, it, evaluations, "no regularisation gives a step of positive curvature");
      }
      last_delta = delta;
      nu = std::max(nu, 1.1 * lambda_new.cwiseAbs().maxCoeff());
      const double phi = nlp_.objective(x) + nu * violation;
      const double slope = grad.dot(dx) - nu * violation;  // the merit's directional derivative
      double a = 1.0;
      Eigen::VectorXd xt;
      for (;;) {
        xt = x + a * dx;
        nlp_.constraint_values(xt, g);
        const double pt = nlp_.objective(xt) + nu * constraint_l1(g);
        ++evaluations;
        if (std::isfinite(pt) && pt <= phi + 1e-4 * a * std::min(slope, 0.0)) break;
        a *= 0.5;
        if (a < 1e-10) return fail(r, x, it, evaluations, "the line search found no decrease of the l1 merit");
      }
      x = std::move(xt);
      lambda += a * (lambda_new - lambda);
      res = residual(x, lambda);
    }
    return finish(r, x, lambda, res, it, evaluations);
  }

 private:
  SparseNlpResult fail(SparseNlpResult& r, const Eigen::VectorXd& x, int it, int evaluations, const std::string& why) {
    if (r.summary.status == SolverStatus::kConverged) r.summary.status = SolverStatus::kFailed;
    r.x = x;
    r.summary.iterations = it;
    r.summary.evaluations = evaluations;
    r.summary.message = "newton: " + why;
    r.objective = std::numeric_limits<double>::quiet_NaN();
    r.max_violation = std::numeric_limits<double>::infinity();
    return r;
  }

  std::string second_order_check(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, bool evaluate) {
    if (evaluate) nlp_.hessian_values(x, 1.0, lambda, hess_.data());
    nlp_.jacobian_values(x, jac_.data());
    // H + rho J^T J on the free variables in their own order (0 .. free_ - 1), a band matrix
    // (the band found in setup()) factorised by a band Cholesky.
    double hmax = 0.0, jmax = 0.0;
    for (std::size_t k = 0; k < hess_.size(); ++k)
      if (hess_free_[k].first >= 0) hmax = std::max(hmax, std::abs(hess_[k]));
    for (std::size_t k = 0; k < jac_.size(); ++k)
      if (jac_free_[k] >= 0) jmax = std::max(jmax, std::abs(jac_[k]));
    const double rho = kPenalty * std::max(hmax, 1e-300) / std::max(jmax * jmax, 1e-300);
    check_.reset(free_, check_band_);
    for (std::size_t k = 0; k < hess_.size(); ++k)
      if (const auto [r, c] = hess_free_[k]; r >= 0) check_.add(r, c, hess_[k]);
    for (const std::vector<int>& row : jac_rows_)
      for (std::size_t a = 0; a < row.size(); ++a)
        for (std::size_t b = 0; b <= a; ++b) {
          const auto ka = static_cast<std::size_t>(row[a]), kb = static_cast<std::size_t>(row[b]);
          check_.add(jac_free_[ka], jac_free_[kb], rho * jac_[ka] * jac_[kb]);  // each pair once
        }
    if (!check_.factorize()) return "the answer is not a strict local minimum (H + rho J^T J is not positive definite)";
    return "";
  }

  // The KKT conditions hold to the tolerances (the dual one relative to the gradient's size).
  bool converged(const Residual& res) const {
    return res.primal <= o_.constraint_tolerance && res.dual <= o_.tolerance * std::max(1.0, res.gradient);
  }

  // The start of an attempt: r.x = x0 with its fixed variables set, or false with r's message
  // saying why Newton's method does not apply.
  bool start(const Eigen::VectorXd& x0, SparseNlpResult& r) {
    r.x = x0;
    if (const std::string e = setup(x0, r.x); !e.empty()) {
      r.summary.message = "newton: " + e;
      return false;
    }
    return true;
  }

  // Applicability, the fixed variables set in x, and the KKT matrix's pattern.
  std::string setup(const Eigen::VectorXd& x0, Eigen::VectorXd& x) {
    n_ = nlp_.variables();
    m_ = nlp_.constraints();
    if (x0.size() != n_ || !x0.allFinite()) return "the start has the wrong size or is not finite";
    if (!nlp_.has_hessian()) return "the problem has no exact Hessian";
    Eigen::VectorXd gu;
    nlp_.bounds(xl_, xu_, gl_, gu);
    for (int j = 0; j < m_; ++j)
      if (gl_[j] != gu[j]) return "constraint " + std::to_string(j) + " is an inequality";
    fixed_.assign(static_cast<std::size_t>(n_), false);
    column_.assign(static_cast<std::size_t>(n_), -1);
    int free = 0;
    for (int i = 0; i < n_; ++i) {
      if (xl_[i] == xu_[i]) {
        fixed_[static_cast<std::size_t>(i)] = true;
        x[i] = xl_[i];
      } else {
        if (!(x[i] > xl_[i] && x[i] < xu_[i])) return "the start is not strictly inside the bounds";
        column_[static_cast<std::size_t>(i)] = free++;
      }
    }
    free_ = free;
    // The second-order check's matrix H + rho J^T J in the free variables' own order: where each
    // Hessian and Jacobian value goes, the Jacobian's rows, and the band width.
    {
      std::vector<int> own(static_cast<std::size_t>(n_), -1);
      for (int i = 0; i < n_; ++i) own[static_cast<std::size_t>(i)] = column_[static_cast<std::size_t>(i)];
      int band = 0;
      hess_free_.clear();
      for (const SparseEntry& e : nlp_.hessian_structure()) {
        const int r = own[static_cast<std::size_t>(e.row)], c = own[static_cast<std::size_t>(e.col)];
        hess_free_.push_back(r < 0 || c < 0 ? std::pair{-1, -1} : std::pair{r, c});
        if (r >= 0 && c >= 0) band = std::max(band, std::abs(r - c));
      }
      jac_free_.clear();
      jac_rows_.assign(static_cast<std::size_t>(m_), {});
      const auto& js = nlp_.jacobian_structure();
      for (std::size_t k = 0; k < js.size(); ++k) {
        const int c = own[static_cast<std::size_t>(js[k].col)];
        jac_free_.push_back(c);
        if (c >= 0) jac_rows_[static_cast<std::size_t>(js[k].row)].push_back(static_cast<int>(k));
      }
      for (const std::vector<int>& row : jac_rows_)
        for (int a : row)
          for (int b : row)
            band = std::max(band, std::abs(jac_free_[static_cast<std::size_t>(a)] - jac_free_[static_cast<std::size_t>(b)]));
      check_band_ = band;
    }
    // A banded order of the KKT unknowns: each constraint's multiplier right after the middle one
    // of the free variables it involves (for a collocation in time order: each point's variables,
    // then the defects centred there), so that the band is about half a defect's span (after the
    // last variable it was a whole span, and the band LU took 1.8x the instructions).
    std::vector<int> last(static_cast<std::size_t>(m_), -1), first(static_cast<std::size_t>(m_), free_);
    for (const SparseEntry& e : nlp_.jacobian_structure()) {
      const int c = column_[static_cast<std::size_t>(e.col)];
      if (c < 0) continue;
      last[static_cast<std::size_t>(e.row)] = std::max(last[static_cast<std::size_t>(e.row)], c);
      first[static_cast<std::size_t>(e.row)] = std::min(first[static_cast<std::size_t>(e.row)], c);
    }
    std::vector<std::vector<int>> after(static_cast<std::size_t>(free_ + 1));
    for (int j = 0; j < m_; ++j) {
      const std::size_t r = static_cast<std::size_t>(j);
      // After the middle of its variables: the band is half the constraint's span.
      const int at = last[r] < 0 ? -1 : (first[r] + last[r]) / 2;
      after[static_cast<std::size_t>(at + 1)].push_back(j);
    }
    std::vector<int> var_pos(static_cast<std::size_t>(free_));
    con_pos_.assign(static_cast<std::size_t>(m_), -1);
    int next = 0;
    for (int j : after[0]) con_pos_[static_cast<std::size_t>(j)] = next++;  // rows of fixed variables only
    for (int c = 0; c < free_; ++c) {
      var_pos[static_cast<std::size_t>(c)] = next++;
      for (int j : after[static_cast<std::size_t>(c + 1)]) con_pos_[static_cast<std::size_t>(j)] = next++;
    }
    for (int& c : column_)
      if (c >= 0) c = var_pos[static_cast<std::size_t>(c)];
    // The KKT matrix: the free block of H (both triangles), J's free columns and J^T.
    std::vector<Eigen::Triplet<double>> t;
    for (const SparseEntry& e : nlp_.hessian_structure()) {
      const int r = column_[static_cast<std::size_t>(e.row)], c = column_[static_cast<std::size_t>(e.col)];
      if (r < 0 || c < 0) continue;
      t.emplace_back(r, c, 1.0);
      if (r != c) t.emplace_back(c, r, 1.0);
    }
    for (const SparseEntry& e : nlp_.jacobian_structure()) {
      const int c = column_[static_cast<std::size_t>(e.col)];
      if (c < 0) continue;
      const int row = con_pos_[static_cast<std::size_t>(e.row)];
      t.emplace_back(row, c, 1.0);
      t.emplace_back(c, row, 1.0);
    }
    // The whole diagonal, structurally present (zero unless set), so that the pattern is that of
    // a general KKT matrix whatever H and J are.
    for (int j = 0; j < free_ + m_; ++j) t.emplace_back(j, j, 0.0);
    kkt_.resize(free_ + m_, free_ + m_);
    kkt_.setFromTriplets(t.begin(), t.end());
    kkt_.makeCompressed();
    // Where each Hessian and Jacobian value goes in the compressed KKT matrix.
    const auto slot = [this](int r, int c) { return static_cast<int>(&kkt_.coeffRef(r, c) - kkt_.valuePtr()); };
    for (const SparseEntry& e : nlp_.hessian_structure()) {
      const int r = column_[static_cast<std::size_t>(e.row)], c = column_[static_cast<std::size_t>(e.col)];
      hess_slot_.push_back(r < 0 || c < 0 ? std::pair{-1, -1} : std::pair{slot(r, c), r != c ? slot(c, r) : -1});
    }
    for (const SparseEntry& e : nlp_.jacobian_structure()) {
      const int c = column_[static_cast<std::size_t>(e.col)];
      const int row = con_pos_[static_cast<std::size_t>(e.row)];
      jac_slot_.push_back(c < 0 ? std::pair{-1, -1} : std::pair{slot(row, c), slot(c, row)});
    }
    for (int c : column_)
      if (c >= 0) diag_slot_.push_back(slot(c, c));
    lu_.analyze(kkt_);
    hess_.resize(nlp_.hessian_structure().size());
    jac_.resize(nlp_.jacobian_structure().size());
    return "";
  }

  Residual residual(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
    nlp_.gradient(x, grad_);
    nlp_.constraint_values(x, g_);
    nlp_.jacobian_values(x, jac_.data());
    Eigen::VectorXd d = grad_;
    const auto& js = nlp_.jacobian_structure();
    for (std::size_t k = 0; k < js.size(); ++k) d[js[k].col] += lambda[js[k].row] * jac_[k];
    Residual r;
    for (int i = 0; i < n_; ++i) {
      if (fixed_[static_cast<std::size_t>(i)]) continue;
      r.dual = std::max(r.dual, std::abs(d[i]));
      r.squares += d[i] * d[i];
      r.gradient = std::max(r.gradient, std::abs(grad_[i]));
      if (!std::isfinite(d[i])) r.dual = std::numeric_limits<double>::infinity();
    }
    for (int j = 0; j < m_; ++j) {
      const double c = g_[j] - gl_[j];
      r.primal = std::isfinite(c) ? std::max(r.primal, std::abs(c)) : std::numeric_limits<double>::infinity();
      r.squares += c * c;
    }
    return r;
  }

  // Solves the KKT system at x (grad_, g_, jac_ current) with the Hessian at (x, lambda).
  // With delta > 0 the Hessian block is H + delta I (H as last evaluated unless `evaluate`).
  std::string step(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::VectorXd& dx,
                   Eigen::VectorXd& lambda_new, double delta = 0.0, bool evaluate = true) {
    double* v = kkt_.valuePtr();
    std::fill(v, v + kkt_.nonZeros(), 0.0);
    if (evaluate) nlp_.hessian_values(x, 1.0, lambda, hess_.data());
    if (delta > 0.0)
      for (int slot : diag_slot_) v[slot] += delta;
    for (std::size_t k = 0; k < hess_.size(); ++k) {
      const auto [a, b] = hess_slot_[k];
      if (a >= 0) v[a] += hess_[k];
      if (b >= 0) v[b] += hess_[k];
    }
    for (std::size_t k = 0; k < jac_.size(); ++k) {
      const auto [a, b] = jac_slot_[k];
      if (a >= 0) v[a] += jac_[k];
      if (b >= 0) v[b] += jac_[k];
    }
    if (!std::all_of(v, v + kkt_.nonZeros(), [](double e) { return std::isfinite(e); }))
      return "non-finite Hessian or Jacobian";
    if (!lu_.factorize(kkt_)) return "the KKT matrix is singular";
    Eigen::VectorXd rhs(free_ + m_);
    for (int i = 0; i < n_; ++i)
      if (const int c = column_[static_cast<std::size_t>(i)]; c >= 0) rhs[c] = -grad_[i];
    for (int j = 0; j < m_; ++j) rhs[con_pos_[static_cast<std::size_t>(j)]] = -(g_[j] - gl_[j]);
    lu_.solve(rhs);
    const Eigen::VectorXd& s = rhs;
    if (!s.allFinite()) return "the KKT solve failed";
    dx = Eigen::VectorXd::Zero(n_);
    for (int i = 0; i < n_; ++i)
      if (const int c = column_[static_cast<std::size_t>(i)]; c >= 0) dx[i] = s[c];
    lambda_new.resize(m_);
    for (int j = 0; j < m_; ++j) lambda_new[j] = s[con_pos_[static_cast<std::size_t>(j)]];
    return "";
  }

  SparseNlp& nlp_;
  SparseNlpOptions o_;
  int n_ = 0, m_ = 0, free_ = 0;
  Eigen::VectorXd xl_, xu_, gl_;
  std::vector<bool> fixed_;
  std::vector<int> column_;   // the KKT position of each variable (-1: fixed)
  std::vector<int> con_pos_;  // the KKT position of each constraint's multiplier
  Eigen::SparseMatrix<double> kkt_;
  std::vector<std::pair<int, int>> hess_slot_, jac_slot_;
  std::vector<int> diag_slot_;  // the free variables' diagonal entries
  BandedLu lu_;  // the KKT matrix is banded in the order above
  std::vector<std::pair<int, int>> hess_free_;  // each Hessian value's (row, column) among the free variables
  std::vector<int> jac_free_;                   // each Jacobian value's free column (-1: fixed)
  std::vector<std::vector<int>> jac_rows_;      // the Jacobian values of each constraint (free columns)
  int check_band_ = 0;
  BandedCholesky check_;  // H + rho J^T J
  std::vector<double> hess_, jac_;
  Eigen::VectorXd grad_, g_;
};

}  // namespace

SparseNlpResult solve_sparse_newton(SparseNlp& nlp, const Eigen::VectorXd& x0, const SparseNlpOptions& o) {
  if (const std::string e = validate(o); !e.empty()) {
    SparseNlpResult r;
    r.x = x0;
    r.summary.message = "newton: " + e;
    return r;
  }
  // The attempts in order: whole first steps (fast where they work: 4-5 iterations), steps
  // halved from the start until the KKT residual decreases, or the other way round; the descent
  // attempt (the regularised SQP on the l1 merit) last, or first with newton_descent_first.
  // Each from x0; the first that converges answers, its message naming the ones before.
  const int whole = std::max(o.newton_whole_steps, 0);
  enum class Attempt { kWhole, kDamped, kDescent };
  std::vector<Attempt> order = whole > 0 ? std::vector{Attempt::kWhole, Attempt::kDamped}
                                         : std::vector{Attempt::kDamped, Attempt::kWhole};
  order.insert(o.newton_descent_first ? order.begin() : order.end(), Attempt::kDescent);
  const auto name = [](Attempt a) {
    return a == Attempt::kWhole ? "whole steps" : a == Attempt::kDamped ? "damped" : "descent";
  };
  SparseNlpResult r;
  std::string earlier;
  int iterations = 0, evaluations = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Attempt a = order[k];
    NewtonSolver solver(nlp, o);
    r = a == Attempt::kDescent ? solver.solve_descent(x0)
                               : solver.solve(x0, a == Attempt::kWhole ? (whole > 0 ? whole : kFreeSteps) : 0);
    iterations += r.summary.iterations;
    evaluations += r.summary.evaluations;
    r.summary.iterations = iterations;
    r.summary.evaluations = evaluations;
    if (r.summary.ok()) {
      if (k > 0) r.summary.message += std::string(" (") + name(a) + "; " + earlier + ")";
      return r;
    }
    if (r.summary.message.rfind("newton: the start", 0) == 0 || r.summary.message.rfind("newton: the problem", 0) == 0 ||
        r.summary.message.rfind("newton: constraint", 0) == 0)
      return r;  // does not apply: no other attempt would
    earlier += (earlier.empty() ? "" : "; ") + std::string(name(a)) + ": " + r.summary.message.substr(8);
  }
  r.summary.message = "newton: " + earlier;
  return r;
}

}  // namespace wristlab
