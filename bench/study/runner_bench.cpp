// Overhead of the study runner itself (config, pool, fits, outputs), with trivial hypotheses
// registered here so that the hypotheses' own cost does not enter: the default study's budget
// (0.15 s wall for 7 hypotheses x 72 targets) leaves the runner a few milliseconds.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "wristlab/study/config.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/report.hpp"
#include "wristlab/study/runner.hpp"

namespace {

using namespace wristlab;

class Trivial : public Hypothesis {
 public:
  Prediction predict(const Parameters&, const Target& t) const override {
    Prediction p;
    p.delta_ps = 0.1 * std::sin(t.angle_deg * std::numbers::pi / 180.0 + 2.0);
    return p;
  }
};
const RegisterHypothesis kTrivial(declared_hypothesis<NoOptions>(
    "bench_trivial", "a sinusoid (benchmark)", NoOptions{},
    [](const NoOptions&) -> std::unique_ptr<Hypothesis> { return std::make_unique<Trivial>(); }));

const std::string kConfig = R"(study = "bench"
[hypotheses]
run = ["bench_trivial"]
)";

// Seven copies of the trivial hypothesis cannot share a name: seven sweep points instead give
// the same 7 x 72 work items and 7 fits.
const std::string kSeven = kConfig + "[sweep]\nK_aa_scale = [1, 2, 3, 4, 5, 6, 7]\n";

StudyConfig config(const std::string& text) {
  return parse_study_config(text, "bench.toml", std::string(WRISTLAB_SOURCE_DIR) + "/configs");
}

void BM_ParseConfig(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(config(kSeven));
}
BENCHMARK(BM_ParseConfig)->Unit(benchmark::kMillisecond);

void BM_RunTrivialStudy(benchmark::State& state) {
  const StudyConfig c = config(kSeven);
  StudyRunOptions o;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(run_study(c, o));
}
BENCHMARK(BM_RunTrivialStudy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WriteOutputs(benchmark::State& state) {
  const StudyConfig c = config(kSeven);
  const StudyResult r = run_study(c, {});
  const auto dir = std::filesystem::temp_directory_path() / "wristlab_runner_bench";
  for (auto _ : state) write_study_outputs(c, r, dir.string());
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WriteOutputs)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

namespace {

void BM_SineFit72(benchmark::State& state) {
  std::vector<double> th, y;
  for (int k = 0; k < 72; ++k) {
    th.push_back(2.0 * std::numbers::pi * k / 72);
    y.push_back(5.9 * std::sin(th.back() + 2.3) + 0.3 * std::sin(3.0 * th.back()));
  }
  for (auto _ : state) benchmark::DoNotOptimize(wristlab::fit_sine(th, y));
}
BENCHMARK(BM_SineFit72)->Unit(benchmark::kMicrosecond);

}  // namespace
