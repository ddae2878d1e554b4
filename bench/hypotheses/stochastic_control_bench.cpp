// One prediction of each stochastic optimal control hypothesis at its defaults (optimal_feedback
// re-linearised along the mean until it converges, and linearised at the start; minimum_variance
// linearised at the start, and linearised along each plan's own movement, whose full search takes
// seconds a target: on every sixth target only), cycling through the 72 targets of the default
// study (mean parameters, 15 deg). Counters (means over the run): re-linearisations and
// kalman_lqg passes per prediction; for minimum_variance "mean" the evaluations of its plan map
// and the share of predictions at a fold of its plans.
// Run: build/stochastic_control_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "wristlab/hypotheses/builtin.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/study/targets.hpp"

namespace {

std::unique_ptr<wristlab::Hypothesis> stochastic_hypothesis(const std::string& name, const std::string& options) {
  wristlab::register_builtin_hypotheses();
  static thread_local toml::table table;
  table = toml::parse(options, std::string_view("bench.toml"));
  wristlab::TomlOptions o(&table, "bench.toml", "hypotheses." + name);
  return wristlab::make_hypothesis(name, o);
}

void BM_StochasticPrediction(benchmark::State& state, const std::string& name, const std::string& options,
                             std::size_t stride = 1) {
  const wristlab::Parameters p = wristlab::mean_parameters();
  const std::vector<wristlab::Target> targets = wristlab::make_targets(72, 15.0);
  const auto h = stochastic_hypothesis(name, options);
  std::size_t i = 0;
  double linearizations = 0.0, passes = 0.0, failed = 0.0, evaluations = 0.0, at_fold = 0.0;
  for (auto _ : state) {
    const wristlab::Prediction pr = h->predict(p, targets[i]);
    if (auto d = pr.diagnostics.find("linearizations"); d != pr.diagnostics.end()) linearizations += d->second;
    if (auto d = pr.diagnostics.find("lqg_iterations"); d != pr.diagnostics.end()) passes += d->second;
    if (auto d = pr.diagnostics.find("plan_map_evaluations"); d != pr.diagnostics.end()) evaluations += d->second;
    if (auto d = pr.diagnostics.find("at_fold"); d != pr.diagnostics.end()) at_fold += d->second;
    failed += pr.status == wristlab::PredictionStatus::kFailed;
    i = (i + stride) % targets.size();
  }
  state.counters["linearizations"] = benchmark::Counter(linearizations, benchmark::Counter::kAvgIterations);
  state.counters["lqg_passes"] = benchmark::Counter(passes, benchmark::Counter::kAvgIterations);
  state.counters["failed"] = benchmark::Counter(failed, benchmark::Counter::kAvgIterations);
  if (evaluations > 0.0) {
    state.counters["plan_map_evaluations"] = benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
    state.counters["at_fold"] = benchmark::Counter(at_fold, benchmark::Counter::kAvgIterations);
  }
  state.SetLabel("per target");
}

}  // namespace

BENCHMARK_CAPTURE(BM_StochasticPrediction, optimal_feedback_mean, std::string("optimal_feedback"), std::string(""))
    ->Unit(benchmark::kMillisecond)->Iterations(72);
// The iterative LQG without its speed levers: a full controller-filter solve per
// re-linearisation, no Anderson mixing (the first pointing linearisation near the end is kept).
BENCHMARK_CAPTURE(BM_StochasticPrediction, optimal_feedback_mean_plain, std::string("optimal_feedback"),
                  std::string("lqg_passes_while_moving = 200\nanderson_memory = 0\n"))
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_StochasticPrediction, optimal_feedback_start, std::string("optimal_feedback"),
                  std::string("linearization = \"start\"\n"))
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_StochasticPrediction, minimum_variance, std::string("minimum_variance"), std::string(""))
    ->Unit(benchmark::kMillisecond)->Iterations(72);
BENCHMARK_CAPTURE(BM_StochasticPrediction, minimum_variance_mean, std::string("minimum_variance"),
                  std::string("linearization = \"mean\"\n"), std::size_t{6})
    ->Unit(benchmark::kMillisecond)->Iterations(12);
