#include "wristlab/study/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>
#include <thread>

#include "wristlab/common/parallel_for.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/study/analysis.hpp"

namespace wristlab {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void summarise(HypothesisResult& h, const StudyConfig& c) {
  std::vector<double> theta, y;
  double err_sum = 0.0;
  for (const TargetResult& t : h.targets) {
    h.seconds += t.seconds;
    const PredictionStatus status = t.prediction.status;
    if (status == PredictionStatus::kFailed) {
      ++h.failed_targets;
      continue;
    }
    ++h.usable_targets;
    if (status == PredictionStatus::kWarning) ++h.warning_targets;
    if (status == PredictionStatus::kOk || c.checks.fit_warnings) {
      if (status == PredictionStatus::kWarning) ++h.fitted_warning_targets;
      theta.push_back(t.target.angle_deg * kDeg);
      y.push_back(t.prediction.delta_ps * kRadToDeg);
    }
    const double e = t.prediction.pointing_error * kRadToDeg;
    err_sum += e;
    h.pointing_error_max_deg = std::max(h.pointing_error_max_deg, e);
  }
  if (h.usable_targets > 0) h.pointing_error_mean_deg = err_sum / h.usable_targets;
  h.fit = fit_sine(theta, y, c.fit);
  h.peak_abs_delta_ps_deg = peak_abs(y);
  h.verdict = compare_with_experiment(h.fit, h.peak_abs_delta_ps_deg, c.experiment, c.comparison);
  if (c.trials) {
    std::vector<TargetTrialsRef> with;
    for (const TargetResult& t : h.targets)
      if (t.prediction.status != PredictionStatus::kFailed && t.prediction.variability)
        with.push_back({t.target.angle_deg, t.prediction.variability.get()});
    h.variability = std::make_shared<const HypothesisVariability>(analyse_study_trials(with, c.trials->ucm_options()));
  }
}

}  // namespace

Prediction predict_target(const Hypothesis& h, const Parameters& p, const Target& t, bool with_movement,
                          const TrialRequest* trials) {
  Prediction pr;
  try {
    pr = h.predict(p, t, PredictionRequest{with_movement, trials});
  } catch (const std::exception& e) {
    pr = Prediction{};
    pr.status = PredictionStatus::kFailed;
    pr.reason = std::string("exception: ") + e.what();
    return pr;
  } catch (...) {
    pr = Prediction{};
    pr.status = PredictionStatus::kFailed;
    pr.reason = "exception of unknown type";
    return pr;
  }
  if (pr.status != PredictionStatus::kFailed &&
      (!std::isfinite(pr.delta_ps) || !pr.posture.allFinite() || !std::isfinite(pr.pointing_error))) {
    pr.status = PredictionStatus::kFailed;
    pr.reason = "non-finite prediction" + (pr.reason.empty() ? "" : " (" + pr.reason + ")");
  }
  return pr;
}

void attach_trials(Prediction& pr, const Parameters& p, const TrialOptions& o, const TrialRequest& request,
                   bool keep_movement) {
  if (pr.status != PredictionStatus::kFailed) {
    try {
      int failed = 0;
      std::shared_ptr<const TrialSet> set = pr.trials;
      if (!set) {
        std::shared_ptr<const PredictedMovement> m = pr.movement;
        if (!m) m = std::make_shared<const PredictedMovement>(minimum_jerk_movement_to(p, pr.posture, o.duration_s));
        set = std::make_shared<const TrialSet>(open_loop_trials(p, *m, request, &failed));
      }
      if (set->size() < 2)
        throw NumericalError(std::to_string(set->size()) + " usable trial(s) of " + std::to_string(request.count));
      TrialSummary s = summarise_trials(*set, o.ucm_options());
      s.failed = failed;
      pr.variability = std::make_shared<const TrialSummary>(std::move(s));
    } catch (const std::exception& e) {
      pr.status = PredictionStatus::kWarning;
      pr.reason += (pr.reason.empty() ? "" : "; ") + std::string("trials: ") + e.what();
    }
  }
  pr.trials.reset();
  if (!keep_movement) pr.movement.reset();
}

std::size_t study_items(const StudyConfig& c) {
  return c.sweep.size() * c.hypotheses.size() * static_cast<std::size_t>(c.targets.count);
}

const Prediction& StudyResult::item(std::size_t i) const {
  const std::size_t nh = points.at(0).hypotheses.size(), nt = points[0].hypotheses.at(0).targets.size();
  return points.at(i / (nt * nh)).hypotheses.at((i / nt) % nh).targets.at(i % nt).prediction;
}

namespace {

bool writes_movements(const StudyConfig& c, std::size_t h) {
  return std::find(c.trajectories.begin(), c.trajectories.end(), c.hypotheses[h].name) != c.trajectories.end();
}

// The movements of the hypotheses config.trajectories names, at their usable targets.
void collect_movements(const StudyConfig& c, StudyResult& r) {
  auto kept = std::make_shared<std::vector<StudyMovement>>();
  for (std::size_t p = 0; p < r.points.size(); ++p)
    for (std::size_t h = 0; h < c.hypotheses.size(); ++h) {
      if (!writes_movements(c, h)) continue;
      const std::vector<TargetResult>& targets = r.points[p].hypotheses[h].targets;
      for (std::size_t t = 0; t < targets.size(); ++t) {
        const Prediction& pr = targets[t].prediction;
        if (pr.status == PredictionStatus::kFailed) continue;
        if (pr.movement) kept->push_back({p, h, t, pr.movement});
        else ++r.movements_missing;
      }
    }
  r.movements = std::move(kept);
}

}  // namespace

StudyResult run_study(const StudyConfig& c, const StudyRunOptions& o) {
  const auto t0 = Clock::now();
  StudyResult r;
  const unsigned hw = std::thread::hardware_concurrency();
  r.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(hw, 1u));

  // Lay out every result slot first; workers only fill their own slot.
  const std::vector<Target> targets = make_targets(c.targets.count, c.targets.radius_deg);
  const std::size_t nt = targets.size(), nh = c.hypotheses.size(), np = c.sweep.size();
  r.points.resize(np);
  for (PointResult& p : r.points) {
    p.hypotheses.resize(nh);
    for (std::size_t h = 0; h < nh; ++h) {
      p.hypotheses[h].name = c.hypotheses[h].name;
      p.hypotheses[h].targets.resize(nt);
    }
  }

  // Predictions: item i = (point, hypothesis, target) in row-major order. Items finished
  // earlier are reused; items outside this run's slice stay "not computed".
  const std::size_t items = np * nh * nt;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < items; ++i) {
    const std::size_t t = i % nt, h = (i / nt) % nh, p = i / (nt * nh);
    TargetResult& slot = r.points[p].hypotheses[h].targets[t];
    slot.target = targets[t];
    if (o.finished) {
      if (const auto it = o.finished->find(i); it != o.finished->end()) {
        slot.prediction = it->second;
        ++r.reused;
        continue;
      }
    }
    slot.prediction.status = PredictionStatus::kFailed;
    slot.prediction.reason = kNotComputedHere;
    if (o.slice.owns(i)) todo.push_back(i);
  }
  // The model and the start posture's stability of each point, for the checks.
  std::vector<DynamicsModel> models;
  models.reserve(np);
  for (std::size_t p = 0; p < np; ++p) {
    models.emplace_back(c.sweep[p].parameters);
    r.points[p].start = start_posture_stability(models.back());
  }
  std::vector<char> with_movement(nh);
  for (std::size_t h = 0; h < nh; ++h) with_movement[h] = writes_movements(c, h);
  const bool trials = c.trials.has_value();
  std::atomic<std::size_t> computed{0};
  parallel_for(
      todo.size(), r.threads,
      [&](std::size_t k) {
        const std::size_t i = todo[k];
        const std::size_t t = i % nt, h = (i / nt) % nh, p = i / (nt * nh);
        TargetResult& slot = r.points[p].hypotheses[h].targets[t];
        const auto s0 = Clock::now();
        if (trials) {
          // Trials seeded from the item's index: the same whatever the split (study/trials.hpp).
          const TrialRequest request = trial_request(*c.trials, i);
          slot.prediction = predict_target(*c.hypotheses[h].hypothesis, c.sweep[p].parameters, targets[t],
                                           true, &request);
          attach_trials(slot.prediction, c.sweep[p].parameters, *c.trials, request, with_movement[h]);
        } else {
          slot.prediction =
              predict_target(*c.hypotheses[h].hypothesis, c.sweep[p].parameters, targets[t], with_movement[h]);
        }
        check_prediction(slot.prediction, models[p], r.points[p].start, c.checks);
        slot.seconds = seconds_since(s0);
        ++computed;
        if (o.on_item_done) o.on_item_done(i, slot.prediction);
      },
      [&](std::size_t done) {
        if (o.on_progress) o.on_progress({done + r.reused, r.reused + todo.size(), seconds_since(t0)});
      },
      o.progress_interval_s, o.stop_requested);
  r.computed = computed.load();
  r.complete = r.computed + r.reused == items;

  // Fits and verdicts, one item per (point, hypothesis), once every prediction is there.
  if (r.complete)
    parallel_for(np * nh, r.threads, [&](std::size_t i) { summarise(r.points[i / nh].hypotheses[i % nh], c); });
  // Elasticities from the points' fits; parameter estimation (one-point studies of its own).
  if (r.complete && (c.sensitivity || c.estimate))
    r.analyses = std::make_shared<const StudyAnalyses>(analyse_study(c, r, r.threads));
  if (r.complete && !c.trajectories.empty()) collect_movements(c, r);
  r.wall_seconds = seconds_since(t0);
  return r;
}

}  // namespace wristlab
