#pragma once
/// \file study/runner.hpp
/// Running a redundancy study (Chapter 3): every work item (sweep point x hypothesis x target)
/// on a pool of std::threads, results stored by index so that they do not depend on the thread
/// count; then a sine fit and a verdict per (sweep point, hypothesis). A target whose prediction
/// fails (or throws) is a status on that target; the study completes. Each prediction is
/// checked as it is computed (study/prediction_checks.hpp, the config's [checks]).

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wristlab/common/work_slice.hpp"
#include "wristlab/model/static_stability.hpp"
#include "wristlab/numerics/sine_fit.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/experiment.hpp"
#include "wristlab/study/hypothesis.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {

/// How far a run is, for progress reports.
struct StudyProgress {
  std::size_t done = 0;      ///< work items finished
  std::size_t total = 0;     ///< work items in the study
  double elapsed_s = 0.0;    ///< wall time since the run began [s]
};

/// Options of run_study().
struct StudyRunOptions {
  int threads = 0;  ///< worker threads; 0 = std::thread::hardware_concurrency() (at least 1)
  /// Called from the calling thread about every progress_interval_s while predictions run,
  /// and once at the end; may be empty.
  std::function<void(const StudyProgress&)> on_progress;
  double progress_interval_s = 0.25;  ///< [s], > 0

  /// The work items this process computes (an MPI rank's or a --shard's part); items outside
  /// it, and not in `finished`, are left as failed with reason kNotComputedHere.
  WorkSlice slice;
  /// Items finished earlier (a journal, other ranks, other shards): taken as they are.
  const std::map<std::size_t, Prediction>* finished = nullptr;
  /// Called from the worker threads as each item is computed (e.g. Journal::record).
  std::function<void(std::size_t, const Prediction&)> on_item_done;
  /// Polled before each item starts; once it returns true no new item starts (Ctrl-C).
  std::function<bool()> stop_requested;
};

/// Reason of the items a run did not compute (outside its slice, or stopped).
inline constexpr const char* kNotComputedHere = "not computed in this run";

/// The number of work items of a study: sweep points x hypotheses x targets. Item i is
/// (point i / (H T), hypothesis (i / T) mod H, target i mod T).
std::size_t study_items(const StudyConfig& config);

/// One target's prediction as a study records it: never throws; an exception (its message
/// after "exception: ") or a non-finite answer becomes a failed status with the reason. With
/// `with_movement`, the movement behind it as well (PredictionRequest::movement).
Prediction predict_target(const Hypothesis& hypothesis, const Parameters& params, const Target& target,
                          bool with_movement = false, const TrialRequest* trials = nullptr);

/// The trials of one item ([trials]; study/trials.hpp) reduced into `prediction.variability`:
/// the hypothesis's own (Prediction::trials), else open-loop trials from its movement (or from
/// the minimum-jerk movement of options.duration_s to its posture). Never throws: a failure is a
/// warning on the prediction with the reason. Drops Prediction::trials, and the movement unless
/// `keep_movement`.
void attach_trials(Prediction& prediction, const Parameters& params, const TrialOptions& options,
                   const TrialRequest& request, bool keep_movement);

/// One target's prediction.
struct TargetResult {
  Target target;
  Prediction prediction;
  double seconds = 0.0;  ///< wall time of predict() [s] (not part of the numbers)
};

/// One hypothesis at one sweep point.
struct HypothesisResult {
  std::string name;
  std::vector<TargetResult> targets;  ///< in target order
  /// Of delta_ps [deg] against target angle [rad], over the fitted targets: the usable ones, or
  /// only those ok when [checks] fit_warnings is false.
  SineFit fit;
  double peak_abs_delta_ps_deg = 0.0;  ///< over the fitted targets (Section 3.2.3's amplitude)
  Verdict verdict;
  /// The UCM analysis of the targets' trials ([trials]); null without trials.
  std::shared_ptr<const HypothesisVariability> variability;
  int usable_targets = 0;     ///< status ok or warning
  int warning_targets = 0;    ///< status warning
  int failed_targets = 0;
  int fitted_warning_targets = 0;  ///< warning targets in the fit (0 when fit_warnings is false)
  double pointing_error_mean_deg = 0.0;  ///< over usable targets
  double pointing_error_max_deg = 0.0;
  double seconds = 0.0;       ///< sum of the targets' predict() times [s]
};

/// One sweep point.
struct PointResult {
  std::vector<HypothesisResult> hypotheses;  ///< in the config's order
  /// The static stability of the start posture (neutral) with this point's parameters: not
  /// stable fails every prediction of the point (study/prediction_checks.hpp).
  StaticStability start;
};

struct StudyAnalyses;  // analysis.hpp

/// The movement behind one target's prediction ([output] trajectories).
struct StudyMovement {
  std::size_t point = 0, hypothesis = 0, target = 0;  ///< indices into StudyResult::points
  std::shared_ptr<const PredictedMovement> movement;  ///< never null
};

/// A finished study.
struct StudyResult {
  std::vector<PointResult> points;  ///< in the config's sweep order
  int threads = 1;                  ///< threads used
  double wall_seconds = 0.0;        ///< predictions and fits [s]
  std::size_t computed = 0;         ///< items computed by this run
  std::size_t reused = 0;           ///< items taken from StudyRunOptions::finished
  bool complete = false;            ///< every item is computed or reused (fits are meaningful)
  /// [sensitivity] and [estimate] results (analysis.hpp); null when the config has
  /// neither or the study is not complete.
  std::shared_ptr<const StudyAnalyses> analyses;
  /// The movements of config.trajectories' hypotheses at every usable target, in item order,
  /// once the study is complete (null otherwise): each computed with its prediction, so that
  /// they travel with it through journals, shards, workers and ranks.
  std::shared_ptr<const std::vector<StudyMovement>> movements;
  std::size_t movements_missing = 0;  ///< usable targets of those hypotheses without a movement

  /// The prediction of item i (see study_items()).
  const Prediction& item(std::size_t i) const;
};

/// Runs every work item of `config` and fits and judges each curve.
StudyResult run_study(const StudyConfig& config, const StudyRunOptions& options = {});

}  // namespace wristlab
