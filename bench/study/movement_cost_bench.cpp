// One evaluation of the work and effort costs of a movement (default quadrature, 32 nodes),
// alone and with its exact gradient (dual numbers, numerics/dual.hpp), on a model built once:
// the ratio is what a gradient costs against the seven evaluations of central differences.
// With a tool the kernel takes its general-body branch.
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

void BM_MovementEffortAndGradientWithTool(benchmark::State& state) {
  wristlab::Parameters p = wristlab::mean_parameters();
  p.tool.mass_kg = 0.25;
  p.tool.com_m = Eigen::Vector3d(0.012, -0.085, 0.02);
  const DynamicsModel m(p);
  const MovementQuadratureRule rule{wristlab::MovementCostOptions{}};
  for (auto _ : state)
    benchmark::DoNotOptimize(wristlab::movement_effort_and_gradient(m, kFinal, rule));
}
BENCHMARK(BM_MovementEffortAndGradientWithTool)->Unit(benchmark::kMicrosecond);

}  // namespace
