// The whole configs/chapter2-torques.toml analysis (10 subjects, ~10 400 movements, ~3.5 M
// samples): processing, detection and per-movement torques, subjects on all cores. The
// synthetic recordings are made once, outside the timed loop.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "wristlab/torque_study.hpp"

namespace {

using namespace wristlab;

struct Data {
  TorqueStudyConfig config;
  std::vector<std::vector<SubjectRecording>> recordings;
  std::size_t samples = 0;
};

const Data& data() {
  static const Data d = [] {
    Data x;
    x.config = load_torque_study(std::string(WRISTLAB_SOURCE_DIR) + "/configs/chapter2-torques.toml");
    for (std::size_t i = 0; i < x.config.subjects.size(); ++i) {
      std::vector<SubjectRecording> recs;
      for (SyntheticSession& s : synthesize_subject(x.config, i)) {
        x.samples += s.recording.size();
        recs.push_back({s.speed, std::move(s.recording), std::move(s.plan), s.speed});
      }
      x.recordings.push_back(std::move(recs));
    }
    return x;
  }();
  return d;
}

void BM_Chapter2Analysis(benchmark::State& state) {
  const Data& d = data();
  const auto threads = static_cast<unsigned>(state.range(0));
  std::size_t movements = 0;
  for (auto _ : state) {
    std::vector<std::vector<MovementRecord>> out(d.recordings.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i = next++; i < d.recordings.size(); i = next++)
        out[i] = analyze_subject(d.config.subjects[i], d.recordings[i], d.config.signal);
    };
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    movements = 0;
    for (const auto& v : out) movements += v.size();
    benchmark::DoNotOptimize(out);
  }
  state.counters["movements"] = static_cast<double>(movements);
  state.counters["samples"] = static_cast<double>(d.samples);
}
BENCHMARK(BM_Chapter2Analysis)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
