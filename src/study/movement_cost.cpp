#include "wristlab/study/movement_cost.hpp"

#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/common/hot_function.hpp"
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
