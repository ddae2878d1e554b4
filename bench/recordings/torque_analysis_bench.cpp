// The whole configs/chapter2-torques.toml analysis (10 subjects, ~10 400 movements, ~3.6 M
// samples): processing, detection and per-movement torques, subjects on all cores. The
// synthetic recordings are made once, outside the timed loop, and timed on their own
// (BM_Synthesis), since the target counts the analysis. The stage benchmarks split one
// session (the first subject's "comfortable" one) into the steps of the analysis.
// docs/benchmarks-torques.md records the numbers.
#include <benchmark/benchmark.h>

#include <atomic>
#include <sstream>
#include <thread>

#include "wristlab/recordings/torque_report.hpp"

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

// The synthetic protocol of one subject (two sessions), not part of the analysis.
void BM_Synthesis(benchmark::State& state) {
  const Data& d = data();
  for (auto _ : state) benchmark::DoNotOptimize(synthesize_subject(d.config, 0));
}
BENCHMARK(BM_Synthesis)->Unit(benchmark::kMillisecond);

// Stages of one session: filtering and differentiation, detection, per-movement torques.
const SubjectRecording& session() { return data().recordings[0][0]; }

void BM_Stage_Processing(benchmark::State& state) {
  const SubjectRecording& r = session();
  for (auto _ : state)
    benchmark::DoNotOptimize(process_joint_angles(r.recording.time, r.recording.q, data().config.signal));
  state.counters["samples"] = static_cast<double>(r.recording.size());
}
BENCHMARK(BM_Stage_Processing)->Unit(benchmark::kMillisecond);

void BM_Stage_Detection(benchmark::State& state) {
  const SubjectRecording& r = session();
  const ProcessedSignals s = process_joint_angles(r.recording.time, r.recording.q, data().config.signal);
  for (auto _ : state) benchmark::DoNotOptimize(detect_movements(s.time, s.speed, data().config.signal));
}
BENCHMARK(BM_Stage_Detection)->Unit(benchmark::kMillisecond);

void BM_Stage_MovementTorques(benchmark::State& state) {
  const Data& d = data();
  const SubjectRecording& r = session();
  const ProcessedSignals s = process_joint_angles(r.recording.time, r.recording.q, d.config.signal);
  const std::vector<MovementSegment> segments = detect_movements(s.time, s.speed, d.config.signal);
  std::size_t samples = 0;
  for (const MovementSegment& m : segments) samples += m.end - m.begin;
  for (auto _ : state) benchmark::DoNotOptimize(analyze_movements(d.config.subjects[0].parameters, s, segments));
  state.counters["movements"] = static_cast<double>(segments.size());
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_Stage_MovementTorques)->Unit(benchmark::kMillisecond);

// Aggregates (summary.json) and formatting of movements.csv for the whole study.
const std::vector<MovementRecord>& all_movements() {
  static const std::vector<MovementRecord> ms = [] {
    const Data& d = data();
    std::vector<MovementRecord> out;
    for (std::size_t i = 0; i < d.recordings.size(); ++i)
      for (MovementRecord& m : analyze_subject(d.config.subjects[i], d.recordings[i], d.config.signal))
        out.push_back(std::move(m));
    return out;
  }();
  return ms;
}

void BM_Summary(benchmark::State& state) {
  const Data& d = data();
  std::vector<std::string> names;
  for (const SubjectSpec& s : d.config.subjects) names.push_back(s.name);
  const std::vector<MovementRecord>& ms = all_movements();
  for (auto _ : state) benchmark::DoNotOptimize(summarize_movements(ms, names));
}
BENCHMARK(BM_Summary)->Unit(benchmark::kMillisecond);

void BM_MovementsCsv(benchmark::State& state) {
  const std::vector<MovementRecord>& ms = all_movements();
  for (auto _ : state) {
    std::ostringstream out;
    write_movements_csv(out, ms);
    benchmark::DoNotOptimize(out.str().size());
  }
}
BENCHMARK(BM_MovementsCsv)->Unit(benchmark::kMillisecond);

}  // namespace
