#pragma once
/// \file study/minimum_jerk_counterpart.hpp
/// The minimum-jerk counterpart of a free-trajectory cost (`path = "minimum_jerk"`): the same
/// cost along the minimum-jerk path q(t) = s(t) q_f, minimised over the final posture q_f alone,
/// as the thesis's work and effort are. Beside the free optimum it separates what the cost
/// predicts from what the minimum-jerk assumption does:
///
///     torque         integral tau^T tau dt            tau by the full inverse dynamics (Eq. 2-2)
///     torque change  integral taudot^T taudot dt      taudot = d tau / dt along the path, exactly
///     jerk           integral qdddot^T qdddot dt = 720 |q_f|^2 / T^5
///
/// (the last is minimised by the pointing posture nearest neutral, so it equals min_jerk_free).
/// The integrals are Gauss-Legendre on one panel; the pointing is exact to
/// pointing_tolerance_deg (default 1e-6 deg, against the thesis's 0.057 deg, since the free
/// problems point exactly).

#include <Eigen/Core>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/study/free_trajectory.hpp"
#include "wristlab/study/final_posture_search.hpp"
#include "wristlab/study/movement_cost.hpp"

namespace wristlab {

/// The cost along the minimum-jerk movement from neutral to q_final over rule.duration().
double minimum_jerk_path_cost(const DynamicsModel& m, FreeTrajectoryCost cost,
                              const Eigen::Vector3d& q_final, const MovementQuadratureRule& rule);

/// The options of a minimum-jerk counterpart: those of work and effort with
/// pointing_tolerance_deg 1e-6 and 3 starts by default (torque-type costs have several local
/// minima along the pointing curve); the quadrature is always Gauss-Legendre on one panel and
/// the gradients central differences, so `quadrature`, `step_s` and `gradient` are not keys.
struct MinimumJerkCounterpartOptions {
  MovementSolveOptions solve = defaults();

  template <class Fields>
  void fields(Fields& f) {
    f("duration_s", solve.cost.duration_s, Range{1e-3, 100.0}, "s", "movement duration T (Section 3.2.2: 0.5 s)");
    f("gauss_nodes", solve.cost.gauss_nodes, Range{2, 200}, "", "Gauss-Legendre nodes of the one panel");
    solve.search_fields(f);
  }
  std::string validate() const { return wristlab::validate(solve.cost); }

 private:
  static MovementSolveOptions defaults() {
    MovementSolveOptions o;
    o.cost.quadrature = MovementQuadrature::kGaussLegendre;
    o.gradient = CostGradient::kCentralDifferences;
    o.pointing_tolerance_deg = 1e-6;
    o.starts = 3;
    return o;
  }
};

/// The prediction: the posture minimising the cost subject to pointing and the joint bounds.
Prediction predict_minimum_jerk_counterpart(const Parameters& p, const Target& target,
                                            FreeTrajectoryCost cost, const MovementSolveOptions& o);

}  // namespace wristlab
