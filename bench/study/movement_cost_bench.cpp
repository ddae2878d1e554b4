// One evaluation of the work and effort costs of a movement (default quadrature, 32 nodes),
// alone and with its exact gradient (dual numbers), on a model built once: the ratio is what
// a gradient costs against the seven evaluations of central differences.
// Run: build/movement_cost_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/study/movement_cost.hpp"

namespace {

using wristlab::DynamicsModel;
using wristlab::MovementQuadratureRule;

const Eigen::Vector3d kFinal(0.25, -0.2, 0.15);

void BM_MovementWork(benchmark::State& state) {
  const DynamicsModel m(wristlab::mean_parameters());
  const MovementQuadratureRule rule{wristlab::MovementCostOptions{}};
  for (auto _ : state) benchmark::DoNotOptimize(wristlab::movement_work(m, kFinal, rule));
}
BENCHMARK(BM_MovementWork)->Unit(benchmark::kMicrosecond);

void BM_MovementWorkAndGradient(benchmark::State& state) {
  const DynamicsModel m(wristlab::mean_parameters());
  const MovementQuadratureRule rule{wristlab::MovementCostOptions{}};
  for (auto _ : state) benchmark::DoNotOptimize(wristlab::movement_work_and_gradient(m, kFinal, rule));
}
BENCHMARK(BM_MovementWorkAndGradient)->Unit(benchmark::kMicrosecond);

void BM_MovementEffort(benchmark::State& state) {
  const DynamicsModel m(wristlab::mean_parameters());
  const MovementQuadratureRule rule{wristlab::MovementCostOptions{}};
  for (auto _ : state) benchmark::DoNotOptimize(wristlab::movement_effort(m, kFinal, rule));
}
BENCHMARK(BM_MovementEffort)->Unit(benchmark::kMicrosecond);

void BM_MovementEffortAndGradient(benchmark::State& state) {
  const DynamicsModel m(wristlab::mean_parameters());
  const MovementQuadratureRule rule{wristlab::MovementCostOptions{}};
  for (auto _ : state)
    benchmark::DoNotOptimize(wristlab::movement_effort_and_gradient(m, kFinal, rule));
}
BENCHMARK(BM_MovementEffortAndGradient)->Unit(benchmark::kMicrosecond);

}  // namespace
