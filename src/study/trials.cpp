#include "wristlab/study/trials.hpp"

#include "wristlab/common/error.hpp"
#include "wristlab/numerics/random.hpp"

namespace wristlab {

SimulatorOptions default_trial_simulator() {
  // rtol 1e-5: the V's of configs/variability.toml's work trials within 1e-4 (relative) of those
  // at 1e-6 (dV within 5e-5), far inside their sampling error over 50 trials (CI half-width 0.04
  // in dV), at two thirds of the time (docs/benchmarks.md).
  SimulatorOptions s;
  s.relative_tolerance = 1e-5;
  s.absolute_tolerance = 1e-9;
  s.output_dt = 0.005;
  s.method = IntegrationMethod::kAdams;
  s.jacobian = NewtonMatrix::kExact;
  return s;
}

std::string TrialOptions::validate() const {
  if (count == 1) return "count = 1: the variance of one trial is not defined; give 0 (no trials) or at least 2";
  if (const std::string e = noise.validate(); !e.empty()) return e;
  if (count > 0 && count - ucm.ddof < 1) return "count must exceed ddof";
  return "";
}

UcmOptions TrialOptions::ucm_options() const {
  UcmOptions o = ucm;
  o.seed = derive_seed(seed, 0x75636dull);
  return o;
}

std::uint64_t TrialRequest::trial_seed(int k) const { return derive_seed(seed, static_cast<std::uint64_t>(k)); }

TrialRequest trial_request(const TrialOptions& o, std::size_t item) {
  TrialRequest r;
  r.count = o.count;
  r.seed = derive_seed(o.seed, item);
  r.noise = o.noise;
  r.duration_s = o.duration_s;
  r.simulator = o.simulator;
  return r;
}

TrialSet open_loop_trials(const Parameters& p, const PredictedMovement& m, const TrialRequest& request, int* failed) {
  TorqueSeries plan{m.t, m.tau};
  if (const std::string e = validate(plan); !e.empty()) throw InputError("trials: the planned torque: " + e);
  thread_local Simulator simulator;  // one CVODE workspace per thread, reused across trials
  TrialSet out;
  out.reserve(static_cast<std::size_t>(request.count));
  int bad = 0;
  for (int k = 0; k < request.count; ++k) {
    SimulationResult r =
        simulate_noisy_trial(simulator, p, m.q.front(), plan, request.noise, request.trial_seed(k), request.simulator);
    if (!r.ok()) {
      ++bad;
      continue;
    }
    out.push_back(Trial{std::move(r.t), std::move(r.q)});
  }
  if (failed) *failed = bad;
  return out;
}

TrialSummary summarise_trials(const TrialSet& trials, const UcmOptions& ucm) {
  UcmOptions no_bootstrap = ucm;
  no_bootstrap.bootstrap = 0;  // the study's bootstrap runs on the final postures, after the items
  const TargetUcm a = analyse_ucm(normalise_trials(trials, ucm.points), no_bootstrap);
  TrialSummary s;
  s.trials = a.trials;
  s.series = a.series;
  s.finals.reserve(trials.size());
  for (const Trial& t : trials) s.finals.push_back(t.q.back());
  return s;
}

HypothesisVariability analyse_study_trials(const std::vector<TargetTrialsRef>& targets, const UcmOptions& ucm) {
  HypothesisVariability v;
  std::vector<std::vector<Eigen::Vector3d>> finals;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const TrialSummary& s = *targets[k].trials;
    TargetUcm t;
    t.trials = s.trials;
    t.series = s.series;
    t.time.resize(s.series.size());
    for (std::size_t j = 0; j < t.time.size(); ++j)
      t.time[j] = static_cast<double>(j) / static_cast<double>(std::max<std::size_t>(t.time.size() - 1, 1));
    t.end = s.series.empty() ? ucm_sums(s.finals, ucm.ddof) : s.series.back();
    t.dv_end_ci = bootstrap_dv(s.finals, ucm, k);
    v.angle_deg.push_back(targets[k].angle_deg);
    v.targets.push_back(std::move(t));
    finals.push_back(s.finals);
  }
  v.pooled = pool_ucm(v.targets, finals, ucm);
  return v;
}

}  // namespace wristlab
