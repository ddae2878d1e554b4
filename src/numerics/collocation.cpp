#include "wristlab/numerics/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "wristlab/common/error.hpp"

namespace wristlab {

const char* to_string(Transcription t) {
  return spelling(t).data();
}

std::string validate(const CollocationOptions& o) {
  std::ostringstream os;
  if (o.intervals < 2 || o.intervals > 100000)
    os << "intervals (" << o.intervals << ") must be in [2, 100000]";
  else if (!(o.grading >= 0.0 && o.grading < 1.0))
    os << "grading (" << o.grading << ") must be in [0, 1)";
  return os.str();
}

std::string validate(const OptimalControlProblem& p) {
  std::ostringstream os;
  const int nz = p.states + p.controls;
  const auto sized = [nz](const Eigen::VectorXd& v) { return v.size() == nz; };
  if (p.states < 1 || p.controls < 0) os << "states (" << p.states << ") must be >= 1 and controls >= 0";
  else if (!(p.duration > 0.0) || !std::isfinite(p.duration))
    os << "duration (" << p.duration << ") must be positive";
  else if (!p.dynamics || p.dynamics->inputs() != nz || p.dynamics->outputs() != p.states)
    os << "the dynamics must map " << nz << " variables to " << p.states << " rates";
  else if (!p.running_cost || p.running_cost->inputs() != nz || p.running_cost->outputs() != 1)
    os << "the running cost must map " << nz << " variables to one value";
  else if (p.final_constraint && p.final_constraint->inputs() != nz)
    os << "the final constraint must take " << nz << " variables";
  else if (!sized(p.lower) || !sized(p.upper) || !sized(p.initial_lower) || !sized(p.initial_upper) ||
           !sized(p.final_lower) || !sized(p.final_upper))
    os << "every bound vector must have " << nz << " entries";
  return os.str();
}

CollocationNlp::CollocationNlp(OptimalControlProblem problem, CollocationOptions options)
    : p_(std::move(problem)), o_(options) {
  if (std::string e = validate(p_); !e.empty() || !(e = validate(o_)).empty())
    throw InputError("collocation: " + e);
  nx_ = p_.states;
  nu_ = p_.controls;
  nz_ = nx_ + nu_;
  ne_ = p_.final_constraint ? p_.final_constraint->outputs() : 0;
  const int n = o_.intervals;
  // Nodes: a blend of equal spacing and Chebyshev-Lobatto spacing (finer near both ends).
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    nodes_.push_back(p_.duration * ((1.0 - o_.grading) * u + o_.grading * 0.5 * (1.0 - std::cos(std::numbers::pi * u))));
  }
  nodes_.back() = p_.duration;
  const bool hs = o_.transcription == Transcription::kHermiteSimpson;
  points_ = hs ? 2 * n + 1 : n + 1;

  // Quadrature weights (Simpson or trapezoid) and defect blocks of each interval.
  weights_.assign(static_cast<std::size_t>(points_), 0.0);
  int row = 0;
  for (int k = 0; k < n; ++k) {
    const double h_ = nodes_[static_cast<std::size_t>(k + 1)] - nodes_[static_cast<std::size_t>(k)];
    if (hs) {
      const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
      weights_[static_cast<std::size_t>(a)] += h_ / 6.0;
      weights_[static_cast<std::size_t>(m)] += 4.0 * h_ / 6.0;
      weights_[static_cast<std::size_t>(b)] += h_ / 6.0;
      Defect mid{row, 3, h_, {a, m, b}, {-0.5, 1.0, -0.5}, {-0.125, 0.0, 0.125}};
      row += nx_;
      Defect simpson{row, 3, h_, {a, m, b}, {-1.0, 0.0, 1.0}, {-1.0 / 6.0, -4.0 / 6.0, -1.0 / 6.0}};
      row += nx_;
      defects_.push_back(mid);
      defects_.push_back(simpson);
    } else {
      weights_[static_cast<std::size_t>(k)] += 0.5 * h_;
      weights_[static_cast<std::size_t>(k + 1)] += 0.5 * h_;
      defects_.push_back(Defect{row, 2, h_, {k, k + 1, 0}, {-1.0, 1.0, 0.0}, {-0.5, -0.5, 0.0}});
      row += nx_;
    }
  }
  rows_ = row + ne_;

  // Exact Hessians when every nonlinear function has them (asked once at z = 0).
  const Eigen::VectorXd z0 = Eigen::VectorXd::Zero(nz_);
  Eigen::MatrixXd H(nz_, nz_);
  const Eigen::VectorXd w1 = Eigen::VectorXd::Ones(std::max(nx_, std::max(ne_, 1)));
  has_hessian_ = p_.running_cost->weighted_hessian(z0.data(), w1.data(), H.data()) &&
                 (p_.dynamics->affine() || p_.dynamics->weighted_hessian(z0.data(), w1.data(), H.data())) &&
                 (!p_.final_constraint || p_.final_constraint->weighted_hessian(z0.data(), w1.data(), H.data()));

  // Sparsity: the structural nonzeros of f's and e's Jacobians and of the Hessians, found by
  // evaluating at a few pseudo-random points (an entry that vanishes at all of them by
  // coincidence has probability zero); the patterns set the NLP's nonzeros, which keeps
  // MUMPS's work proportional to the real couplings (chains of integrators are very sparse).
  std::mt19937 gen(20240601u);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::MatrixXd fpat = Eigen::MatrixXd::Zero(nx_, nz_), epat = Eigen::MatrixXd::Zero(ne_, nz_);
  Eigen::MatrixXd hpat = Eigen::MatrixXd::Zero(nz_, nz_), hlast = hpat;
  for (int probe = 0; probe < 3; ++probe) {
    Eigen::VectorXd z(nz_), y(std::max(nx_, std::max(ne_, 1))), w(std::max(nx_, std::max(ne_, 1)));
    for (int i = 0; i < nz_; ++i) z[i] = 0.5 * uni(gen);
    for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = uni(gen);
    Eigen::MatrixXd J(nx_, nz_);
    p_.dynamics->evaluate(z.data(), y.data(), J.data());
    fpat += J.cwiseAbs();
    if (ne_ > 0) {
      Eigen::MatrixXd Je(ne_, nz_);
      p_.final_constraint->evaluate(z.data(), y.data(), Je.data());
      epat += Je.cwiseAbs();
    }
    if (!has_hessian_) continue;
    const double one = 1.0;
    p_.running_cost->weighted_hessian(z.data(), &one, H.data());
    hpat += H.cwiseAbs();
    if (!p_.dynamics->affine()) {
      p_.dynamics->weighted_hessian(z.data(), w.data(), H.data());
      hpat += H.cwiseAbs();
    }
    if (ne_ > 0) {
      p_.final_constraint->weighted_hessian(z.data(), w.data(), H.data());
      hlast += H.cwiseAbs();
    }
  }
  hlast += hpat;

  // Jacobian: per (defect, point) the entries a_j I (on x) + h b_j df/dz; then e on the last point.
  for (const Defect& d : defects_)
    for (int j = 0; j < d.count; ++j)
      for (int c = 0; c < nz_; ++c)
        for (int r = 0; r < nx_; ++r)
          if ((r == c && d.a[j] != 0.0) || (d.b[j] != 0.0 && fpat(r, c) > 0.0)) {
            jac_.push_back({d.row + r, d.point[j] * nz_ + c});
            jac_source_.push_back({d.point[j], r, c, d.h * d.b[j], r == c ? d.a[j] : 0.0});
          }
  for (int c = 0; c < nz_; ++c)
    for (int r = 0; r < ne_; ++r)
      if (epat(r, c) > 0.0) {
        jac_.push_back({row + r, (points_ - 1) * nz_ + c});
        jac_source_.push_back({-1, r, c, 1.0, 0.0});
      }

  // Hessian: every function depends on one point, so it is block diagonal.
  for (int pt = 0; pt < points_; ++pt) {
    const Eigen::MatrixXd& pat = pt == points_ - 1 ? hlast : hpat;
    for (int c = 0; c < nz_; ++c)
      for (int r = c; r < nz_; ++r)
        if (pat(r, c) > 0.0 || pat(c, r) > 0.0) {
          hess_.push_back({pt * nz_ + r, pt * nz_ + c});
          hess_source_.push_back({pt, r, c});
        }
  }

  f_.resize(nx_, points_);
  df_.assign(static_cast<std::size_t>(points_), Eigen::MatrixXd(nx_, nz_));
  L_.resize(points_);
  dL_.resize(nz_, points_);
  e_.resize(ne_);
  de_.resize(ne_, nz_);
}

double CollocationNlp::time(int point) const {
  if (o_.transcription == Transcription::kTrapezoidal) return nodes_[static_cast<std::size_t>(point)];
  const auto k = static_cast<std::size_t>(point / 2);
  return point % 2 == 0 ? nodes_[k] : 0.5 * (nodes_[k] + nodes_[k + 1]);
}

Eigen::VectorXd CollocationNlp::variables_of(
    const std::function<Eigen::VectorXd(double t)>& z_of_t) const {
  Eigen::VectorXd x(variables());
  for (int pt = 0; pt < points_; ++pt) {
    const Eigen::VectorXd z = z_of_t(time(pt));
    if (z.size() != nz_) throw InputError("collocation: the guess must have " + std::to_string(nz_) + " entries");
    x.segment(pt * nz_, nz_) = z;
  }
  return x;
}

void CollocationNlp::bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
                            Eigen::VectorXd& gu) const {
  xl.resize(variables());
  xu.resize(variables());
  for (int pt = 0; pt < points_; ++pt) {
    const bool first = pt == 0, last = pt == points_ - 1;
    xl.segment(pt * nz_, nz_) = first ? p_.initial_lower : last ? p_.final_lower : p_.lower;
    xu.segment(pt * nz_, nz_) = first ? p_.initial_upper : last ? p_.final_upper : p_.upper;
  }
  gl = Eigen::VectorXd::Zero(rows_);
  gu = Eigen::VectorXd::Zero(rows_);
}

void CollocationNlp::evaluate(const Eigen::VectorXd& x, bool derivatives) {
  if (cached_ && (cached_derivatives_ || !derivatives) && x.size() == cached_x_.size() && x == cached_x_)
    return;
  Eigen::MatrixXd dl(1, nz_);
  for (int pt = 0; pt < points_; ++pt) {
    const double* z = x.data() + pt * nz_;
    p_.dynamics->evaluate(z, f_.col(pt).data(), derivatives ? df_[static_cast<std::size_t>(pt)].data() : nullptr);
    p_.running_cost->evaluate(z, &L_[pt], derivatives ? dl.data() : nullptr);
    if (derivatives) dL_.col(pt) = dl.row(0).transpose();
  }
  if (ne_ > 0)
    p_.final_constraint->evaluate(x.data() + (points_ - 1) * nz_, e_.data(), derivatives ? de_.data() : nullptr);
  cached_x_ = x;
  cached_ = true;
  cached_derivatives_ = derivatives;
}

double CollocationNlp::objective(const Eigen::VectorXd& x) {
  evaluate(x, false);
  double s = 0.0;
  for (int pt = 0; pt < points_; ++pt) s += weights_[static_cast<std::size_t>(pt)] * L_[pt];
  return s;
}

void CollocationNlp::gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
  evaluate(x, true);
  grad.resize(variables());
  for (int pt = 0; pt < points_; ++pt)
    grad.segment(pt * nz_, nz_) = weights_[static_cast<std::size_t>(pt)] * dL_.col(pt);
}

void CollocationNlp::constraint_values(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  evaluate(x, false);
  g.resize(rows_);
  for (const Defect& d : defects_) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(nx_);
    for (int j = 0; j < d.count; ++j) {
      v += d.a[j] * x.segment(d.point[j] * nz_, nx_);
      v += d.h * d.b[j] * f_.col(d.point[j]);
    }
    g.segment(d.row, nx_) = v;
  }
  if (ne_ > 0) g.tail(ne_) = e_;
}

void CollocationNlp::jacobian_values(const Eigen::VectorXd& x, double* values) {
  evaluate(x, true);
  for (std::size_t k = 0; k < jac_source_.size(); ++k) {
    const JacobianSource& s = jac_source_[k];
    values[k] = s.point < 0 ? de_(s.r, s.c) : s.b * df_[static_cast<std::size_t>(s.point)](s.r, s.c) + s.a;
  }
}

void CollocationNlp::hessian_values(const Eigen::VectorXd& x, double objective_factor,
                                    const Eigen::VectorXd& multipliers, double* values) {
  // The multiplier of each point's f: h b_j times its defect rows' multipliers.
  Eigen::MatrixXd mu = Eigen::MatrixXd::Zero(nx_, points_);
  for (const Defect& d : defects_)
    for (int j = 0; j < d.count; ++j) mu.col(d.point[j]) += d.h * d.b[j] * multipliers.segment(d.row, nx_);
  Eigen::MatrixXd H(nz_, nz_), block(nz_, nz_);
  std::size_t k = 0;
  const double one = 1.0;
  for (int pt = 0; pt < points_; ++pt) {
    if (k < hess_source_.size() && hess_source_[k].point != pt) continue;  // no entries here
    const double* z = x.data() + pt * nz_;
    block.setZero();
    const double w = objective_factor * weights_[static_cast<std::size_t>(pt)];
    if (w != 0.0) {
      p_.running_cost->weighted_hessian(z, &one, H.data());
      block += w * H;
    }
    if (!p_.dynamics->affine()) {
      p_.dynamics->weighted_hessian(z, mu.col(pt).data(), H.data());
      block += H;
    }
    if (pt == points_ - 1 && ne_ > 0) {
      const Eigen::VectorXd lam = multipliers.tail(ne_);
      p_.final_constraint->weighted_hessian(z, lam.data(), H.data());
      block += H;
    }
    for (; k < hess_source_.size() && hess_source_[k].point == pt; ++k)
      values[k] = block(hess_source_[k].r, hess_source_[k].c);
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

// The interval of t, its length and the position in it, tau in [0, 1].
int interval_of(double t, const std::vector<double>& nodes, double& tau, double& h) {
  const int n = static_cast<int>(nodes.size()) - 1;
  const auto it = std::upper_bound(nodes.begin(), nodes.end(), t);
  const int k = std::clamp(static_cast<int>(it - nodes.begin()) - 1, 0, n - 1);
  h = nodes[static_cast<std::size_t>(k + 1)] - nodes[static_cast<std::size_t>(k)];
  tau = std::clamp((t - nodes[static_cast<std::size_t>(k)]) / h, 0.0, 1.0);
  return k;
}

}  // namespace

Eigen::VectorXd OptimalTrajectory::state(double time) const {
  double s, h;
  const int k = interval_of(time, nodes, s, h);
  const bool hs = transcription == Transcription::kHermiteSimpson;
  const std::size_t a = hs ? 2 * k : k, b = hs ? 2 * k + 2 : k + 1;
  const Eigen::VectorXd x0 = z[a].head(states), x1 = z[b].head(states);
  const Eigen::VectorXd& f0 = xdot[a];
  const Eigen::VectorXd& f1 = xdot[b];
  if (hs) {
    // Cubic Hermite basis on [0, 1].
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * f0 + (-2 * s3 + 3 * s2) * x1 +
           (s3 - s2) * h * f1;
  }
  // Trapezoidal: the rate is linear, the state its integral.
  return x0 + h * (s * f0 + 0.5 * s * s * (f1 - f0));
}

Eigen::VectorXd OptimalTrajectory::control(double time) const {
  double s, h;
  const int k = interval_of(time, nodes, s, h);
  if (transcription == Transcription::kHermiteSimpson) {
    const Eigen::VectorXd u0 = z[2 * k].tail(controls), um = z[2 * k + 1].tail(controls),
                          u1 = z[2 * k + 2].tail(controls);
    // Lagrange quadratic through s = 0, 1/2, 1.
    return 2 * (s - 0.5) * (s - 1) * u0 - 4 * s * (s - 1) * um + 2 * s * (s - 0.5) * u1;
  }
  return (1 - s) * z[k].tail(controls) + s * z[k + 1].tail(controls);
}

OptimalControlResult solve_optimal_control(const OptimalControlProblem& problem,
                                           const std::function<Eigen::VectorXd(double t)>& guess,
                                           const CollocationOptions& options,
                                           const SparseNlpOptions& nlp_options) {
  CollocationNlp nlp(problem, options);
  const Eigen::VectorXd x0 = nlp.variables_of(guess);
  const SparseNlpResult r = solve_sparse_nlp(nlp, x0, nlp_options);
  OptimalControlResult out;
  out.summary = r.summary;
  out.cost = r.objective;
  out.max_violation = r.max_violation;
  OptimalTrajectory& tr = out.trajectory;
  tr.transcription = options.transcription;
  tr.states = problem.states;
  tr.controls = problem.controls;
  tr.intervals = options.intervals;
  tr.duration = problem.duration;
  tr.nodes = nlp.nodes();
  const int nz = problem.states + problem.controls;
  for (int pt = 0; pt < nlp.points(); ++pt) {
    tr.t.push_back(nlp.time(pt));
    tr.z.push_back(r.x.segment(pt * nz, nz));
    Eigen::VectorXd f(problem.states);
    problem.dynamics->evaluate(tr.z.back().data(), f.data(), nullptr);
    tr.xdot.push_back(f);
  }
  return out;
}

}  // namespace wristlab
