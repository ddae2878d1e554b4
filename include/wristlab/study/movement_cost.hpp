#pragma once
/// \file study/movement_cost.hpp
/// Path-dependent costs of the redundancy study (Section 3.2.2): a movement from neutral to a
/// final posture q_f along a minimum-jerk profile in each joint (q(t) = s(t) q_f, duration T),
/// the torques by full inverse dynamics (Eq. 2-2), and
///
///     work   (Eq. 3-3)  W = integral_0^T tau(t) . qdot(t) dt           (signed) [J]
///     effort (Eq. 3-4)  E = integral_0^T |tau(t)|_(sin beta) dt         [N m s]
///
/// with |.|_(sin beta) the joint_torque_magnitude of Eq. 2-3. Rest to rest, the inertial terms
/// do no net work, so W = V(q_f) - V(0) + integral qdot^T B qdot dt (the damping dissipation).
///
/// Quadrature: the thesis evaluated the torques every 1 ms ("thesis-1ms": composite trapezoid on
/// that grid). The trapezoid's error is, by the Euler-Maclaurin formula, (h^2 / 12)
/// (f'(T) - f'(0)) + O(h^4), and at the ends of a rest-to-rest minimum-jerk movement
/// f' is known in closed form (qdot = qddot = 0, so dtau/dt = M(q) q''' there). The default,
/// "gauss-legendre-1ms", is Gauss-Legendre on one panel plus that endpoint term: the thesis's
/// 1 ms rule to O(h^4) at a fraction of the cost. "gauss-legendre" is the exact integral.
/// For the work the endpoint term is zero (f' = 0 at both ends), so the default is the exact
/// integral, and it is computed in closed form by the work-energy theorem above (equal to the
/// 32-node Gauss-Legendre sum to 1e-13 J, a test).
///
/// Minimising these costs over the final posture: study/final_posture_search.hpp.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/model/trajectory.hpp"

namespace wristlab {

/// How the time integrals are evaluated.
enum class MovementQuadrature {
  kGaussLegendre1ms,  ///< Gauss-Legendre + trapezoid endpoint term (default)
  kGaussLegendre,     ///< one panel, `gauss_nodes` nodes, the exact integral
  kThesis1ms,         ///< composite trapezoid on a `step_s` grid (Section 3.2.2)
};
constexpr std::array<Spelling<MovementQuadrature>, 3> option_spellings(MovementQuadrature) {
  return {{{MovementQuadrature::kGaussLegendre1ms, "gauss_legendre_1ms", "Gauss-Legendre plus the 1 ms rule's endpoint term"},
           {MovementQuadrature::kGaussLegendre, "gauss_legendre", "Gauss-Legendre on one panel: the exact integral"},
           {MovementQuadrature::kThesis1ms, "thesis_1ms", "composite trapezoid on a step_s grid (Section 3.2.2)"}}};
}

/// Options of the movement costs.
struct MovementCostOptions {
  double duration_s = 0.5;   ///< movement duration T [s]; Section 3.2.2: 0.5 s
  MovementQuadrature quadrature = MovementQuadrature::kGaussLegendre1ms;
  int gauss_nodes = 32;      ///< Gauss-Legendre nodes; 32 integrate effort to ~1e-10 relative
  /// Step of the thesis rule [s] (also of the endpoint term); Section 3.2.2: 0.001 s. For the
  /// endpoint term to be exact to O(h^4), duration_s should be a multiple of it.
  double step_s = 1e-3;

  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", duration_s, Range{1e-3, 100.0}, "s", "movement duration T (Section 3.2.2: 0.5 s)");
    f("quadrature", quadrature, "how the time integrals are evaluated");
    f("gauss_nodes", gauss_nodes, Range{2, 200}, "", "Gauss-Legendre nodes (32 integrate effort to ~1e-10 relative)");
    f("step_s", step_s, Range{1e-6, 1.0}, "s", "step of the thesis rule and of the endpoint term (Section 3.2.2: 1 ms), at most duration_s");
  }
};
/// "" when valid, else the option, its value and the rule it broke.
std::string validate(const MovementCostOptions& o);

/// Nodes and weights of a quadrature on [0, T], built once per option set.
class MovementQuadratureRule {
 public:
  explicit MovementQuadratureRule(const MovementCostOptions& o);
  const std::vector<double>& times() const { return t_; }    ///< [s]
  const std::vector<double>& weights() const { return w_; }  ///< [s]
  /// The minimum-jerk profile s(t), s'(t), s''(t) at each node, computed once with the rule.
  const std::vector<MinimumJerkProfile>& profiles() const { return profiles_; }
  double duration() const { return duration_; }
  MovementQuadrature quadrature() const { return quadrature_; }
  /// h^2 / 12 of the trapezoid endpoint term (0 unless kGaussLegendre1ms) [s^2].
  double endpoint_factor() const { return endpoint_factor_; }

 private:
  std::vector<double> t_, w_;
  std::vector<MinimumJerkProfile> profiles_;
  double duration_, endpoint_factor_ = 0.0;
  MovementQuadrature quadrature_;
};

/// Mechanical work of the minimum-jerk movement from neutral to q_f, Eq. 3-3 [J].
double movement_work(const Parameters& p, const Eigen::Vector3d& q_final,
                     const MovementQuadratureRule& rule);
/// Movement effort, Eq. 3-4 [N m s].
double movement_effort(const Parameters& p, const Eigen::Vector3d& q_final,
                       const MovementQuadratureRule& rule);

/// A cost of the final posture and its exact gradient with respect to q_final.
struct CostAndGradient {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  ///< [cost unit / rad]
};
/// The same work and effort on a model built once (bit for bit the values above), and with
/// their gradients, by forward-mode differentiation through the minimum-jerk path and the
/// inverse dynamics (model/dynamics_kernel.hpp).
double movement_work(const DynamicsModel& m, const Eigen::Vector3d& q_final,
                     const MovementQuadratureRule& rule);
double movement_effort(const DynamicsModel& m, const Eigen::Vector3d& q_final,
                       const MovementQuadratureRule& rule);
CostAndGradient movement_work_and_gradient(const DynamicsModel& m, const Eigen::Vector3d& q_final,
                                           const MovementQuadratureRule& rule);
CostAndGradient movement_effort_and_gradient(const DynamicsModel& m, const Eigen::Vector3d& q_final,
                                             const MovementQuadratureRule& rule);
/// Damping dissipation integral qdot^T B qdot dt along the same movement [J].
double movement_dissipation(const Parameters& p, const Eigen::Vector3d& q_final,
                            const MovementQuadratureRule& rule);

}  // namespace wristlab
