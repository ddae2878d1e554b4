// One prediction of each stochastic optimal control hypothesis at its defaults (optimal_feedback
// re-linearised along the mean until it converges, and linearised at the start; minimum_variance
// linearised at the start, and re-linearised along each plan's mean movement with its search over
// alpha narrowed to +-10 deg, since the full search takes seconds a target), cycling through
// the 72 targets of the default study (mean parameters, 15 deg); and one kalman_lqg solve of
// optimal_feedback's problem size. Counters: re-linearisations and kalman_lqg passes per
// prediction (means over the run).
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

void BM_StochasticPrediction(benchmark::State& state, const std::string& name, const std::string& options) {
  const wristlab::Parameters p = wristlab::mean_parameters();
  const std::vector<wristlab::Target> targets = wristlab::make_targets(72, 15.0);
  const auto h = stochastic_hypothesis(name, options);
  std::size_t i = 0;
  double linearizations = 0.0, passes = 0.0, failed = 0.0;
  for (auto _ : state) {
    const wristlab::Prediction pr = h->predict(p, targets[i]);
    if (auto d = pr.diagnostics.find("linearizations"); d != pr.diagnostics.end()) linearizations += d->second;
    if (auto d = pr.diagnostics.find("lqg_iterations"); d != pr.diagnostics.end()) passes += d->second;
    failed += pr.status == wristlab::PredictionStatus::kFailed;
    i = (i + 1) % targets.size();
  }
  state.counters["linearizations"] = benchmark::Counter(linearizations, benchmark::Counter::kAvgIterations);
  state.counters["lqg_passes"] = benchmark::Counter(passes, benchmark::Counter::kAvgIterations);
  state.counters["failed"] = benchmark::Counter(failed, benchmark::Counter::kAvgIterations);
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
                  std::string("linearization = \"mean\"\nalpha_min_deg = -10.0\nalpha_max_deg = 10.0\nscan_points = 5\n"))
    ->Unit(benchmark::kMillisecond)->Iterations(72);
