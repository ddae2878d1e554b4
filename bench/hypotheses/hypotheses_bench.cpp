// Per-target time of each hypothesis with its default options (mean parameters, 15 deg):
// one iteration predicts one target, cycling through the 72 targets of the default study.
// Run: build/hypotheses_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/targets.hpp"

namespace {

// `options`: the hypothesis's options as TOML text, to time a variant against the defaults.
void BM_Hypothesis(benchmark::State& state, const std::string& name, const std::string& options = "") {
  const wristlab::Parameters p = wristlab::mean_parameters();
  const std::vector<wristlab::Target> targets = wristlab::make_targets(72, 15.0);
  const toml::table table = wristlab::parse_toml(options, "bench.toml");
  wristlab::TomlOptions read(&table, "bench.toml", "hypotheses." + name);
  const auto h = wristlab::make_hypothesis(name, read);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(h->predict(p, targets[i]));
    i = (i + 1) % targets.size();
  }
  state.SetLabel("per target");
}

}  // namespace

// Named explicitly: the registry fills during static initialisation, in no set order
// relative to this file.
#define WRISTLAB_HYPOTHESIS_BENCH(name) \
  BENCHMARK_CAPTURE(BM_Hypothesis, name, std::string(#name))->Unit(benchmark::kMicrosecond)->Iterations(72 * 4)
WRISTLAB_HYPOTHESIS_BENCH(postural_effort);
WRISTLAB_HYPOTHESIS_BENCH(potential_energy);
WRISTLAB_HYPOTHESIS_BENCH(path_length);
WRISTLAB_HYPOTHESIS_BENCH(work);
WRISTLAB_HYPOTHESIS_BENCH(effort);
WRISTLAB_HYPOTHESIS_BENCH(interaction);
WRISTLAB_HYPOTHESIS_BENCH(coupled_interaction);
// The interaction's former integrator settings (BDF, CVODE's finite-difference Newton matrix).
BENCHMARK_CAPTURE(BM_Hypothesis, interaction_bdf_finite_differences, std::string("interaction"),
                  std::string("method = \"bdf\"\njacobian = \"finite_differences\"\n"))
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(72 * 4);
