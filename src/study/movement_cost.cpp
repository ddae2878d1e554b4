#include "wristlab/study/movement_cost.hpp"

#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/hot_function.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/trajectory.hpp"
#include "wristlab/numerics/dual.hpp"
#include "wristlab/numerics/quadrature.hpp"

namespace wristlab {

std::string validate(const MovementCostOptions& o) {
  std::ostringstream os;
  if (!(o.duration_s > 0.0) || !std::isfinite(o.duration_s))
    os << "duration_s (" << o.duration_s << ") must be positive";
  else if (o.gauss_nodes < 2 || o.gauss_nodes > 200)
    os << "gauss_nodes (" << o.gauss_nodes << ") must be in [2, 200]";
  else if (!(o.step_s > 0.0) || o.step_s > o.duration_s)
    os << "step_s (" << o.step_s << ") must be in (0, duration_s]";
  return os.str();
}

MovementQuadratureRule::MovementQuadratureRule(const MovementCostOptions& o)
    : duration_(o.duration_s), quadrature_(o.quadrature) {
  if (const std::string e = validate(o); !e.empty()) throw InputError("movement cost: " + e);
  const double T = o.duration_s;
  if (o.quadrature != MovementQuadrature::kThesis1ms) {
    if (o.quadrature == MovementQuadrature::kGaussLegendre1ms)
      endpoint_factor_ = o.step_s * o.step_s / 12.0;
    std::vector<double> x, w;
    gauss_legendre(o.gauss_nodes, x, w);
    for (std::size_t i = 0; i < x.size(); ++i) {
      t_.push_back(0.5 * T * (x[i] + 1.0));
      w_.push_back(0.5 * T * w[i]);
    }
  } else {
    // Composite trapezoid on the step grid; the last interval is shortened to end at T.
    const auto n = static_cast<int>(std::ceil(T / o.step_s - 1e-9));
    for (int k = 0; k <= n; ++k) {
      const double t = std::min(k * o.step_s, T);
      const double left = k == 0 ? 0.0 : t - std::min((k - 1) * o.step_s, T);
      const double right = k == n ? 0.0 : std::min((k + 1) * o.step_s, T) - t;
      t_.push_back(t);
      w_.push_back(0.5 * (left + right));
    }
  }
  for (const double t : t_) profiles_.push_back(minimum_jerk_profile(t, duration_));
}

namespace {

template <class S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
// Dual numbers carrying d/dq_final.
using FinalPostureDual = Dual<3>;

Vector3<FinalPostureDual> seeded(const Eigen::Vector3d& qf) {
  Vector3<FinalPostureDual> x;
  for (int i = 0; i < 3; ++i) x[i] = FinalPostureDual::variable(qf[i], i);
  return x;
}

CostAndGradient split(const FinalPostureDual& d) {
  return {d.value, Eigen::Vector3d(d.derivative[0], d.derivative[1], d.derivative[2])};
}

// sum plus the quadrature of f(q, qd, qdd) along the minimum-jerk path q(t) = s(t) q_f from
// neutral.
template <class S, class Integrand>
S integrate_minimum_jerk(S sum, const Vector3<S>& qf, const MovementQuadratureRule& rule,
                         Integrand f) {
  for (std::size_t i = 0; i < rule.times().size(); ++i) {
    const MinimumJerkProfile& s = rule.profiles()[i];
    const Vector3<S> q = s.s * qf, qd = s.sd * qf, qdd = s.sdd * qf;
    sum += rule.weights()[i] * f(q, qd, qdd);
  }
  return sum;
}

template <class S>
S work(const DynamicsModel& m, const Vector3<S>& qf, const MovementQuadratureRule& rule) {
  if (rule.quadrature() == MovementQuadrature::kGaussLegendre1ms) {
    // The work integrand tau . qdot has f' = tau' . qdot + tau . qddot = 0 at both ends of a
    // rest-to-rest movement: no trapezoid endpoint term, so this rule is the exact integral,
    // which the work-energy theorem gives in closed form: the inertial terms do no net work,
    // the potential changes by V(q_f) - V(0), and the damping dissipates
    // q_f^T B q_f integral s'(t)^2 dt = 10 / (7 T) q_f^T B q_f along s(t) q_f.
    const Vector3<S> neutral = Vector3<S>::Zero();
    const S dissipation = S(qf.dot(m.damping * qf)) * (10.0 / (7.0 * rule.duration()));
    return dynamics_kernel::potential_energy(m, qf) - dynamics_kernel::potential_energy(m, neutral) + dissipation;
  }
  return integrate_minimum_jerk(S(0.0), qf, rule, [&m](const Vector3<S>& q, const Vector3<S>& qd,
                                               const Vector3<S>& qdd) {
    return S(inverse_dynamics_total(m, q, qd, qdd).dot(qd));
  });
}

// d/dt of the effort integrand |tau|_(sin beta) at a movement end (qdot = qddot = 0), where
// dtau/dt = M(q) q''' and beta' = 0: (tau^T G dtau) / |tau|_(sin beta).
template <class S>
S effort_rate_at_rest(const DynamicsModel& m, const Vector3<S>& q, const Vector3<S>& qddd) {
  using std::sin;
  const Vector3<S> tau = static_torque(m, q);
  const Vector3<S> dtau = mass_matrix(m, q) * qddd;
  const S sb = sin(q[1]);
  const S num = tau.dot(dtau) + sb * (tau[0] * dtau[2] + tau[2] * dtau[0]);
  const S mag = joint_torque_magnitude(tau, q[1]);
  return mag > 0.0 ? S(num / mag) : S(0.0);
}

template <class S>
S effort(const DynamicsModel& m, const Vector3<S>& qf, const MovementQuadratureRule& rule) {
  S sum(0.0);
  if (rule.endpoint_factor() > 0.0) {
    // Trapezoid endpoint term (h^2/12)(f'(T) - f'(0)); s''' = 60 / T^3 at both ends.
    const double T = rule.duration();
    const Vector3<S> qddd = 60.0 / (T * T * T) * qf;
    const Vector3<S> neutral = Vector3<S>::Zero();
    sum += rule.endpoint_factor() *
           (effort_rate_at_rest(m, qf, qddd) - effort_rate_at_rest(m, neutral, qddd));
  }
  return integrate_minimum_jerk(sum, qf, rule, [&m](const Vector3<S>& q, const Vector3<S>& qd,
                                                    const Vector3<S>& qdd) {
    return joint_torque_magnitude(inverse_dynamics_total(m, q, qd, qdd), q[1]);
  });
}

}  // namespace

double movement_work(const Parameters& p, const Eigen::Vector3d& qf,
                     const MovementQuadratureRule& rule) {
  return work(DynamicsModel(p), qf, rule);
}
double movement_work(const DynamicsModel& m, const Eigen::Vector3d& qf,
                     const MovementQuadratureRule& rule) {
  return work(m, qf, rule);
}
CostAndGradient movement_work_and_gradient(const DynamicsModel& m, const Eigen::Vector3d& qf,
                                           const MovementQuadratureRule& rule) {
  return split(work(m, seeded(qf), rule));
}

double movement_effort(const Parameters& p, const Eigen::Vector3d& qf,
                       const MovementQuadratureRule& rule) {
  return effort(DynamicsModel(p), qf, rule);
}
// The two evaluations the effort hypothesis's solver repeats (common/hot_function.hpp).
WRISTLAB_HOT_FUNCTION double movement_effort(const DynamicsModel& m, const Eigen::Vector3d& qf,
                                             const MovementQuadratureRule& rule) {
  return effort(m, qf, rule);
}
WRISTLAB_HOT_FUNCTION CostAndGradient movement_effort_and_gradient(const DynamicsModel& m,
                                                                   const Eigen::Vector3d& qf,
                                                                   const MovementQuadratureRule& rule) {
  return split(effort(m, seeded(qf), rule));
}

double movement_dissipation(const Parameters& p, const Eigen::Vector3d& qf,
                            const MovementQuadratureRule& rule) {
  const Eigen::Matrix3d B = joint_damping(p);
  return integrate_minimum_jerk(0.0, Eigen::Vector3d(qf), rule,
                                [&B](const Eigen::Vector3d&, const Eigen::Vector3d& qd,
                                     const Eigen::Vector3d&) { return qd.dot(B * qd); });
}

}  // namespace wristlab

namespace wristlab {

NlpProblem movement_nlp(const FinalPostureCost& cost, const Target& target,
                        const MovementSolveOptions& o) {
  NlpProblem p;
  p.lower = NlpVector(3);
  p.lower << -o.ps_limit_deg * kDeg, -o.fe_limit_deg * kDeg, -o.rud_limit_deg * kDeg;
  p.upper = -p.lower;
  p.objective.value = [f = cost.value](const NlpVector& x) {
    return f(Eigen::Vector3d(x[0], x[1], x[2]));
  };
  if (cost.value_and_gradient) {
    p.objective.value_and_gradient = [f = cost.value_and_gradient](const NlpVector& x, NlpVector& g) {
      const CostAndGradient v = f(Eigen::Vector3d(x[0], x[1], x[2]));
      g = v.gradient;
      return v.value;
    };
  }
  const double r = 2.0 * std::sin(0.5 * o.pointing_tolerance_deg * kDeg);
  NlpFunction c;
  c.value = [r, d = target.direction](const NlpVector& x) {
    return ((pointing_direction(Eigen::Vector3d(x[0], x[1], x[2])) - d).squaredNorm() - r * r) /
           (2.0 * r);
  };
  p.inequalities.push_back(std::move(c));
  return p;
}

namespace {

// Best of the solver's runs from the given starts.
NlpResult best_of(NlpSolver solver, const NlpProblem& problem,
                  const std::vector<NlpVector>& starts, const NlpOptions& o) {
  NlpResult best;
  bool have = false;
  int evaluations = 0, iterations = 0;
  for (const NlpVector& x0 : starts) {
    NlpResult r = solve_nlp(solver, problem, x0, o);
    evaluations += r.summary.evaluations;
    iterations += r.summary.iterations;
    const bool better = !have || (r.summary.ok() && !best.summary.ok()) ||
                        (r.summary.ok() == best.summary.ok() && r.value < best.value);
    if (better) {
      best = std::move(r);
      have = true;
    }
  }
  best.summary.evaluations = evaluations;
  best.summary.iterations = iterations;
  return best;
}

}  // namespace

Prediction minimize_movement_cost(const FinalPostureCost& cost, const Target& target,
                                  const MovementSolveOptions& o) {
  Prediction pred;
  const NlpProblem problem = movement_nlp(cost, target, o);
  // Seeds: a coarse scan of the exact pointing curve within the bounds.
  struct Seed {
    double value;
    Eigen::Vector3d q;
    bool local_min;
  };
  std::vector<Seed> scan;
  const int n = o.seed_scan_points;
  std::vector<double> values(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3d> qs(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    const double alpha = (-o.ps_limit_deg + 2.0 * o.ps_limit_deg * i / (n - 1)) * kDeg;
    const auto q = posture_for_screen_point(alpha, target.screen);
    if (!q) continue;
    bool inside = true;
    for (int k = 0; k < 3; ++k) inside = inside && (*q)[k] >= problem.lower[k] && (*q)[k] <= problem.upper[k];
    if (!inside) continue;
    const double v = cost.value(*q);
    if (std::isfinite(v)) values[static_cast<std::size_t>(i)] = v;
    qs[static_cast<std::size_t>(i)] = *q;
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(values[k])) continue;
    const bool lm = (i == 0 || values[k] < values[k - 1]) && (i == n - 1 || values[k] <= values[k + 1]);
    scan.push_back({values[k], qs[k], lm});
  }
  if (scan.empty()) {
    pred.status = PredictionStatus::kFailed;
    pred.reason = "no posture on the pointing curve lies within the joint bounds";
    return pred;
  }
  std::stable_sort(scan.begin(), scan.end(), [](const Seed& a, const Seed& b) {
    return a.local_min != b.local_min ? a.local_min : a.value < b.value;
  });
  std::vector<NlpVector> starts;
  for (std::size_t i = 0; i < scan.size() && starts.size() < static_cast<std::size_t>(o.starts); ++i)
    starts.push_back(scan[i].q);

  const NlpResult r = best_of(o.solver, problem, starts, o.nlp);
  pred.posture = Eigen::Vector3d(r.x[0], r.x[1], r.x[2]);
  pred.delta_ps = r.x[0];
  pred.cost = r.value;
  pred.pointing_error = angle_between(pointing_direction(pred.posture), target.direction);
  const std::string name = to_string(o.solver);
  pred.diagnostics[name + "_iterations"] = r.summary.iterations;
  pred.diagnostics[name + "_evaluations"] = r.summary.evaluations;
  if (!r.summary.ok()) {
    pred.status = r.summary.status == SolverStatus::kFailed ? PredictionStatus::kFailed
                                                            : PredictionStatus::kWarning;
    pred.reason = name + ": " + r.summary.message;
  }
  if (!o.cross_check) return pred;

  const NlpSolver other = o.solver == NlpSolver::kSlsqp ? NlpSolver::kIpopt : NlpSolver::kSlsqp;
  const NlpResult c = best_of(other, problem, starts, o.nlp);
  const std::string other_name = to_string(other);
  const double spread = std::abs(c.x[0] - r.x[0]) / kDeg;
  double posture_spread = 0.0;
  for (int k = 0; k < 3; ++k) posture_spread = std::max(posture_spread, std::abs(c.x[k] - r.x[k]) / kDeg);
  pred.diagnostics[name + "_delta_ps_deg"] = r.x[0] / kDeg;
  pred.diagnostics[other_name + "_delta_ps_deg"] = c.x[0] / kDeg;
  pred.diagnostics[other_name + "_cost"] = c.value;
  pred.diagnostics["solver_spread_deg"] = spread;
  pred.diagnostics["solver_posture_spread_deg"] = posture_spread;
  if (pred.status == PredictionStatus::kOk && (!c.summary.ok() || spread > o.agreement_tolerance_deg)) {
    std::ostringstream os;
    if (!c.summary.ok()) os << other_name << ": " << c.summary.message << "; ";
    if (spread > o.agreement_tolerance_deg)
      os << "solvers disagree: Delta-PS " << r.x[0] / kDeg << " (" << name << ") vs "
         << c.x[0] / kDeg << " (" << other_name << ") deg";
    pred.status = PredictionStatus::kWarning;
    pred.reason = os.str();
  }
  return pred;
}

}  // namespace wristlab
