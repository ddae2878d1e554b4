// The linear analyses of the tremor commands: modes and a 200-point frequency response at a
// rest posture, linearisation included (what `wristlab modes` and `frequency-response` compute).
#include <benchmark/benchmark.h>

#include "wristlab/common/units.hpp"
#include "wristlab/model/frequency_response.hpp"
#include "wristlab/model/modes.hpp"

namespace {

using Vec = Eigen::Vector3d;
using wristlab::kDeg;

void BM_Modes(benchmark::State& state) {
  const wristlab::Parameters p = wristlab::mean_parameters();
  for (auto _ : state)
    benchmark::DoNotOptimize(wristlab::modal_analysis(wristlab::linearize_at_rest(wristlab::DynamicsModel(p), Vec(20, -10, 5) * kDeg)));
}
BENCHMARK(BM_Modes)->Unit(benchmark::kMicrosecond);

void BM_FrequencyResponse200(benchmark::State& state) {
  const wristlab::Parameters p = wristlab::mean_parameters();
  const std::vector<double> f = wristlab::log_spaced_frequencies(0.5, 20.0, 200);
  for (auto _ : state)
    benchmark::DoNotOptimize(wristlab::frequency_response(wristlab::linearize_at_rest(wristlab::DynamicsModel(p), Vec(20, -10, 5) * kDeg), f));
}
BENCHMARK(BM_FrequencyResponse200)->Unit(benchmark::kMicrosecond);

}  // namespace
