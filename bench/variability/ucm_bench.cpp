// The UCM analysis of a study's worth of trials (72 targets x 50 trials x 101 normalised times),
// with and without the bootstrap of dV at the end, and one open-loop noisy trial.
#include <benchmark/benchmark.h>

#include <vector>

#include "wristlab/model/motor_noise.hpp"
#include "wristlab/numerics/random.hpp"
#include "wristlab/study/predicted_movement.hpp"
#include "wristlab/study/targets.hpp"
#include "wristlab/study/trials.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/variability/ucm.hpp"

namespace {

using namespace wristlab;

// Trials of 72 targets: minimum-jerk-like paths s q_end with ends scattered by 0.01 rad.
std::vector<NormalisedTrials> study_trials(int targets, int n, int points) {
  std::vector<NormalisedTrials> all(static_cast<std::size_t>(targets));
  RandomStream rng(1);
  for (int k = 0; k < targets; ++k) {
    const Eigen::Vector3d q = *posture_for_screen_point(0.0, make_target(360.0 * k / targets, 15.0).screen);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d end = q + 0.01 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      std::vector<Eigen::Vector3d> trial(static_cast<std::size_t>(points));
      for (int t = 0; t < points; ++t) trial[static_cast<std::size_t>(t)] = end * (t / (points - 1.0));
      all[static_cast<std::size_t>(k)].push_back(std::move(trial));
    }
  }
  return all;
}

void analyse(benchmark::State& state, int bootstrap) {
  const std::vector<NormalisedTrials> all = study_trials(72, 50, 101);
  UcmOptions o;
  o.bootstrap = bootstrap;
  for (auto _ : state) {
    std::vector<TargetUcm> per;
    std::vector<std::vector<Eigen::Vector3d>> finals;
    for (std::size_t k = 0; k < all.size(); ++k) {
      per.push_back(analyse_ucm(all[k], o, k));
      std::vector<Eigen::Vector3d> f;
      for (const auto& trial : all[k]) f.push_back(trial.back());
      finals.push_back(std::move(f));
    }
    const PooledUcm p = pool_ucm(per, finals, o);
    benchmark::DoNotOptimize(p.end.ss_ucm);
  }
}

// 72 targets x 50 trials x 101 points, per-target and pooled, no bootstrap.
void BM_Ucm72x50x101(benchmark::State& state) { analyse(state, 0); }
BENCHMARK(BM_Ucm72x50x101)->Unit(benchmark::kMillisecond);

// The same with the default 1000 bootstrap resamples per target and pooled.
void BM_Ucm72x50x101Bootstrap1000(benchmark::State& state) { analyse(state, 1000); }
BENCHMARK(BM_Ucm72x50x101Bootstrap1000)->Unit(benchmark::kMillisecond);

// One open-loop trial of a 0.5 s movement with signal-dependent noise held 10 ms (study defaults).
void BM_NoisyTrial(benchmark::State& state) {
  const Parameters p = mean_parameters();
  const PredictedMovement m = minimum_jerk_movement_to(p, Eigen::Vector3d(0.05, -0.2, 0.1), 0.5);
  const TorqueSeries plan{m.t, m.tau};
  MotorNoise noise;
  noise.c_sdn = 0.1;
  const SimulatorOptions o = default_trial_simulator();
  Simulator sim;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const SimulationResult r = simulate_noisy_trial(sim, p, Eigen::Vector3d::Zero(), plan, noise, ++seed, o);
    benchmark::DoNotOptimize(r.q.back());
  }
}
BENCHMARK(BM_NoisyTrial)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
