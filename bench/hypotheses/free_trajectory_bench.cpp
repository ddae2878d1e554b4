// One free-trajectory solve (Newton's method on the KKT conditions of the Hermite-Simpson
// transcription, Ipopt where it falls back; or Ipopt alone) at the default grid, per hypothesis
// and Hessian, cycling through the 72 targets of the default study (mean parameters, 15 deg).
// Counters: iterations per solve, the share of solves Ipopt answered, failures (means over the run).
// Run: build/free_trajectory_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The whole-run timing of configs/free-trajectory.toml is bench/free_trajectory.sh.

#include <benchmark/benchmark.h>

#include "wristlab/model/parameters.hpp"
#include "wristlab/study/free_trajectory.hpp"
#include "wristlab/study/targets.hpp"

namespace {

using wristlab::FreeTrajectoryCost;

void BM_FreeTrajectory(benchmark::State& state, FreeTrajectoryCost cost, wristlab::HessianMode hessian,
                       wristlab::SparseSolver solver = wristlab::SparseSolver::kNewton) {
  const wristlab::Parameters p = wristlab::mean_parameters();
  const std::vector<wristlab::Target> targets = wristlab::make_targets(72, 15.0);
  wristlab::FreeTrajectoryOptions o = wristlab::free_trajectory_defaults(cost);
  o.hessian = hessian;
  o.nlp.solver = solver;
  std::size_t i = 0;
  double iterations = 0.0, failed = 0.0, ipopt = 0.0;
  for (auto _ : state) {
    const wristlab::Prediction pr = wristlab::predict_free_trajectory(p, targets[i], cost, o);
    iterations += pr.solver ? pr.solver->iterations : 0;
    failed += pr.status == wristlab::PredictionStatus::kFailed;
    ipopt += pr.solver && pr.solver->message.rfind("Ipopt", 0) == 0;  // Ipopt's answer (asked for, or a fallback)

    i = (i + 1) % targets.size();
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["ipopt_share"] = benchmark::Counter(ipopt, benchmark::Counter::kAvgIterations);
  state.counters["failed"] = benchmark::Counter(failed, benchmark::Counter::kAvgIterations);
  state.SetLabel("per target, N = " + std::to_string(o.intervals));
}

}  // namespace

BENCHMARK_CAPTURE(BM_FreeTrajectory, min_torque, FreeTrajectoryCost::kTorque, wristlab::HessianMode::kExact)
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_FreeTrajectory, min_torque_change, FreeTrajectoryCost::kTorqueChange, wristlab::HessianMode::kExact)
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_FreeTrajectory, min_jerk_free, FreeTrajectoryCost::kJerk, wristlab::HessianMode::kExact)
    ->Unit(benchmark::kMillisecond)->Iterations(72);
// The same solves by Ipopt alone (the solver before Newton's, kept as the second opinion).
BENCHMARK_CAPTURE(BM_FreeTrajectory, min_torque_ipopt, FreeTrajectoryCost::kTorque, wristlab::HessianMode::kExact,
                  wristlab::SparseSolver::kIpopt)
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_FreeTrajectory, min_torque_change_ipopt, FreeTrajectoryCost::kTorqueChange,
                  wristlab::HessianMode::kExact, wristlab::SparseSolver::kIpopt)
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_FreeTrajectory, min_jerk_free_ipopt, FreeTrajectoryCost::kJerk, wristlab::HessianMode::kExact,
                  wristlab::SparseSolver::kIpopt)
    ->Unit(benchmark::kMillisecond)->Iterations(72);
// Ipopt's L-BFGS Hessian instead of the exact one: the comparison that chose the default.
BENCHMARK_CAPTURE(BM_FreeTrajectory, min_torque_limited_memory, FreeTrajectoryCost::kTorque,
                  wristlab::HessianMode::kLimitedMemory)
    ->Unit(benchmark::kMillisecond)->Iterations(8);
