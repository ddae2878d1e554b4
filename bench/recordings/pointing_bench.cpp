// The configs/pointing-experiment.toml analysis: ten synthetic subjects, 800 outbound movements
// each (Figure 3-1), about 4.3 M samples: filtering, detection, Figure 3-2 per movement, subject
// fits (with and without drift correction), the mean curve and the radius and speed tests.
// Synthesis (hypothesis predictions and recordings) is timed separately, once per run.
#include <benchmark/benchmark.h>

#include "wristlab/recordings/pointing_study.hpp"

namespace {

using namespace wristlab;

struct Data {
  PointingStudyConfig config;
  std::vector<std::string> subjects;
  std::vector<std::vector<PointingSession>> sessions;
  std::size_t samples = 0;
};

const Data& data() {
  static const Data d = [] {
    Data x;
    x.config = load_pointing_study(std::string(WRISTLAB_SOURCE_DIR) + "/configs/pointing-experiment.toml");
    SyntheticExperiment e = synthesize_experiment(x.config);
    for (std::size_t j = 0; j < x.config.subjects.size(); ++j) {
      x.subjects.push_back(x.config.subjects[j].name);
      std::vector<PointingSession> s;
      for (SyntheticPointingSession& ss : e.sessions[j]) {
        x.samples += ss.session.recording.size();
        s.push_back(std::move(ss.session));
      }
      x.sessions.push_back(std::move(s));
    }
    return x;
  }();
  return d;
}

void BM_PointingSynthesis(benchmark::State& state) {
  PointingStudyConfig c =
      load_pointing_study(std::string(WRISTLAB_SOURCE_DIR) + "/configs/pointing-experiment.toml");
  for (auto _ : state) benchmark::DoNotOptimize(synthesize_experiment(c));
}
BENCHMARK(BM_PointingSynthesis)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_PointingAnalysis(benchmark::State& state) {
  const Data& d = data();
  std::size_t movements = 0;
  for (auto _ : state) {
    const PointingAnalysis a =
        analyze_pointing(d.subjects, d.sessions, d.config.analysis, static_cast<int>(state.range(0)));
    movements = a.movements.size();
    benchmark::DoNotOptimize(a.fits.data());
  }
  state.counters["movements"] = static_cast<double>(movements);
  state.counters["samples"] = static_cast<double>(d.samples);
}
BENCHMARK(BM_PointingAnalysis)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
