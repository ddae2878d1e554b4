#pragma once
/// \file study/final_posture_search.hpp
/// Minimising a movement cost of study/movement_cost.hpp (work, effort) over the final posture
/// (Section 3.2.2): min cost(q_f) subject to pointing at the target within
/// pointing_tolerance_deg and the joint bounds, from the best local minima of a coarse scan of
/// the exact pointing curve, by SLSQP or Ipopt (numerics/nlp.hpp), optionally cross-checked by
/// the other solver.

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "wristlab/common/options.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/numerics/nlp.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/movement_cost.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {

/// How a movement cost's gradient is taken.
enum class CostGradient {
  kExact,               ///< forward-mode differentiation of the cost
  kCentralDifferences,  ///< six more cost evaluations per gradient
};
constexpr std::array<Spelling<CostGradient>, 2> option_spellings(CostGradient) {
  return {{{CostGradient::kExact, "exact", "forward-mode differentiation of the cost"},
           {CostGradient::kCentralDifferences, "central_differences", "six more cost evaluations per gradient"}}};
}

/// Options of the work and effort hypotheses (TOML keys in brackets).
struct MovementSolveOptions {
  MovementCostOptions cost;  ///< [duration_s, quadrature, gauss_nodes, step_s]
  double pointing_tolerance_deg = 0.057;  ///< [pointing_tolerance_deg] Section 3.2.2
  double fe_limit_deg = 30.0;   ///< [fe_limit_deg] |beta| bound; Section 3.2.2
  double rud_limit_deg = 30.0;  ///< [rud_limit_deg] |gamma| bound; Section 3.2.2
  double ps_limit_deg = 80.0;   ///< [ps_limit_deg] |alpha| bound; Section 3.2.2
  int seed_scan_points = 33;    ///< [seed_scan_points] coarse scan of the exact pointing curve
  int starts = 1;               ///< [starts] solver starts: the best scanned local minima first
  NlpSolver solver = NlpSolver::kSlsqp;  ///< [solver] "slsqp" or "ipopt"
  bool cross_check = false;     ///< [cross_check] also solve with the other solver
  CostGradient gradient = CostGradient::kExact;  ///< [gradient]
  /// [agreement_tolerance_deg] largest Delta-PS difference of the two solvers before a warning;
  /// effort's cost is so flat near its optimum that the solvers' stopping tests leave ~3e-4 deg.
  double agreement_tolerance_deg = 1e-3;
  NlpOptions nlp;               ///< solver tolerances (not configurable from TOML)

  template <class Fields>
  void fields(Fields& f) {
    f("", cost, "");
    f("gradient", gradient, "how the cost's gradient is taken");
    search_fields(f);
  }
  /// The keys of the search over the final posture (shared with the minimum-jerk counterparts).
  template <class Fields>
  void search_fields(Fields& f) {
    f("pointing_tolerance_deg", pointing_tolerance_deg, Range{1e-6, 10.0}, "deg",
      "largest angle between the final and the target pointing directions (Section 3.2.2: 0.057 deg)");
    f("fe_limit_deg", fe_limit_deg, Range{1.0, 89.0}, "deg", "|beta| bound (Section 3.2.2)");
    f("rud_limit_deg", rud_limit_deg, Range{1.0, 89.0}, "deg", "|gamma| bound (Section 3.2.2)");
    f("ps_limit_deg", ps_limit_deg, Range{1.0, 89.0}, "deg", "|alpha| bound (Section 3.2.2)");
    f("seed_scan_points", seed_scan_points, Range{3, 10000}, "", "coarse scan of the exact pointing curve for starts");
    f("starts", starts, Range{1, 20}, "", "solver starts: the best scanned local minima first");
    f("solver", solver, "the NLP solver");
    f("cross_check", cross_check, "also solve with the other solver and compare");
    f("agreement_tolerance_deg", agreement_tolerance_deg, Range{0.0, 90.0}, "deg",
      "largest Delta-PS difference of the two solvers before a warning");
  }
};

/// A cost of the final posture (through a movement to it).
struct FinalPostureCost {
  std::function<double(const Eigen::Vector3d& q_final)> value;
  /// The value and its gradient; empty: the solvers take central differences of `value`.
  std::function<CostAndGradient(const Eigen::Vector3d& q_final)> value_and_gradient;
};

/// The NLP of Section 3.2.2: min cost(q) s.t. angle(pointing(q), target) <= tolerance, written
/// smoothly as (|p(q) - d|^2 - r^2) / (2 r) <= 0 with r = 2 sin(tolerance / 2), and the bounds.
NlpProblem movement_nlp(const FinalPostureCost& cost, const Target& target,
                        const MovementSolveOptions& o);

/// A hypothesis whose movement is the minimum-jerk path of duration_s to its predicted posture
/// (work, effort, the minimum-jerk counterparts): the movement follows from the posture alone.
class MinimumJerkPathHypothesis : public Hypothesis {
 public:
  explicit MinimumJerkPathHypothesis(double duration_s) : duration_s_(duration_s) {}
  using Hypothesis::predict;
  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest& request) const final {
    Prediction pred = predict_posture(p, target);
    if (request.movement && pred.status != PredictionStatus::kFailed)
      pred.movement = std::make_shared<const PredictedMovement>(minimum_jerk_movement_to(p, pred.posture, duration_s_));
    return pred;
  }
  /// Its traits: a minimum-jerk movement, solved by SLSQP (no serial solver).
  static HypothesisTraits traits() { return {false, MovementPath::kMinimumJerk}; }

 protected:
  /// The prediction without its movement.
  virtual Prediction predict_posture(const Parameters& p, const Target& target) const = 0;

 private:
  double duration_s_;
};

/// Minimises `cost` (see movement_nlp) with options.solver from options.starts starts; with
/// cross_check also by the other solver, recording "<solver>_delta_ps_deg" and
/// "solver_spread_deg" (Delta-PS difference) and "solver_posture_spread_deg" (largest joint
/// difference) in diagnostics.
Prediction minimize_movement_cost(const FinalPostureCost& cost, const Target& target,
                                  const MovementSolveOptions& o);

}  // namespace wristlab
