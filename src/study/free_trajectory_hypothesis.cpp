#include "wristlab/study/free_trajectory_hypothesis.hpp"

#include "wristlab/study/final_posture_search.hpp"
#include "wristlab/study/minimum_jerk_counterpart.hpp"

namespace wristlab {
namespace {

class FreeTrajectoryHypothesis final : public Hypothesis {
 public:
  FreeTrajectoryHypothesis(FreeTrajectoryCost cost, const FreeTrajectoryOptions& o) : cost_(cost), o_(o) {}
  using Hypothesis::predict;
  Prediction predict(const Parameters& p, const Target& target, const PredictionRequest& request) const override {
    if (!request.movement) return predict_free_trajectory(p, target, cost_, o_);
    // The movement is a by-product of the solve.
    FreeTrajectory tr;
    Prediction pred = predict_free_trajectory(p, target, cost_, o_, &tr);
    if (pred.status != PredictionStatus::kFailed)
      pred.movement = std::make_shared<const PredictedMovement>(predicted_movement(tr));
    return pred;
  }

 private:
  FreeTrajectoryCost cost_;
  FreeTrajectoryOptions o_;
};

class MinimumJerkCounterpart final : public MinimumJerkPathHypothesis {
 public:
  MinimumJerkCounterpart(FreeTrajectoryCost cost, const MovementSolveOptions& o)
      : MinimumJerkPathHypothesis(o.cost.duration_s), cost_(cost), o_(o) {}
  Prediction predict_posture(const Parameters& p, const Target& target) const override {
    return predict_minimum_jerk_counterpart(p, target, cost_, o_);
  }

 private:
  FreeTrajectoryCost cost_;
  MovementSolveOptions o_;
};

}  // namespace

FreeTrajectoryHypothesisOptions FreeTrajectoryHypothesisOptions::defaults(FreeTrajectoryCost cost) {
  FreeTrajectoryHypothesisOptions o;
  o.cost = cost;
  o.free = free_trajectory_defaults(cost);
  return o;
}

HypothesisInfo free_trajectory_hypothesis(std::string name, std::string description, FreeTrajectoryCost cost) {
  return declared_hypothesis<FreeTrajectoryHypothesisOptions>(
      std::move(name), std::move(description), FreeTrajectoryHypothesisOptions::defaults(cost),
      [](const FreeTrajectoryHypothesisOptions& o) -> std::unique_ptr<Hypothesis> {
        if (o.path == MovementPath::kMinimumJerk)
          return std::make_unique<MinimumJerkCounterpart>(o.cost, o.counterpart.solve);
        return std::make_unique<FreeTrajectoryHypothesis>(o.cost, o.free);
      },
      [](const FreeTrajectoryHypothesisOptions& o) {
        // A free trajectory is one sparse NLP solve a target: Newton's (thread-safe) unless
        // Ipopt is asked for (solver = "ipopt", or the limited-memory Hessian, which only Ipopt
        // has), whose MUMPS serialises; its counterpart is SLSQP's.
        if (o.path == MovementPath::kMinimumJerk) return MinimumJerkPathHypothesis::traits();
        const bool ipopt = o.free.nlp.solver == SparseSolver::kIpopt || o.free.hessian != HessianMode::kExact;
        return HypothesisTraits{ipopt, MovementPath::kFree};
      });
}

}  // namespace wristlab
