#pragma once
/// \file study/hypothesis.hpp
/// The plug-in interface of the redundancy study (Chapter 3) and its registry. Each hypothesis
/// lives in its own file in hypotheses/ and registers itself by name with a static
/// RegisterHypothesis object; adding one touches no other file.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wristlab/io/options_doc.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/model/parameters.hpp"
#include "wristlab/numerics/solver_summary.hpp"
#include "wristlab/study/predicted_movement.hpp"
#include "wristlab/study/targets.hpp"
#include "wristlab/study/trials.hpp"

namespace wristlab {

/// Whether a prediction can be used.
enum class PredictionStatus {
  kOk,       ///< converged, constraints met
  kWarning,  ///< usable, but something is off (e.g. solvers disagree); see reason
  kFailed,   ///< no usable answer; see reason
};
/// "ok", "warning", "failed".
const char* to_string(PredictionStatus s);

/// What a hypothesis predicts for one target.
struct Prediction {
  Eigen::Vector3d posture = Eigen::Vector3d::Zero();  ///< final (alpha, beta, gamma) [rad]
  double delta_ps = 0.0;        ///< change in PS from the neutral start, final alpha [rad]
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< the hypothesis's cost (NaN if none)
  double pointing_error = 0.0;  ///< angle between final and target pointing directions [rad]
  PredictionStatus status = PredictionStatus::kOk;
  std::string reason;           ///< why the status is not ok
  /// How the solve behind the prediction ended (status, the solver's message, iterations,
  /// evaluations), for hypotheses that solve for it; the status above follows from it.
  std::optional<SolverSummary> solver;
  /// Solver diagnostics worth keeping per target, e.g. {"solver_spread_deg", 1e-7}.
  std::map<std::string, double> diagnostics;
  /// The movement behind the prediction, when the study asks for it ([output] trajectories;
  /// PredictionRequest::movement); null otherwise.
  std::shared_ptr<const PredictedMovement> movement;
  /// The hypothesis's own trials to the target, when the request asks for trials and the
  /// hypothesis makes them itself (a closed-loop controller; study/trials.hpp); null: the
  /// runner makes open-loop trials from the movement. Not kept after the runner has reduced it.
  std::shared_ptr<const TrialSet> trials;
  /// What the study keeps of the target's trials ([trials]; study/trials.hpp); null without.
  std::shared_ptr<const TrialSummary> variability;
};

/// What a study asks of one prediction.
struct PredictionRequest {
  /// Also the movement behind the prediction (Prediction::movement), from a hypothesis that
  /// predicts one (HypothesisTraits::movement): [output] trajectories.
  bool movement = false;
  /// Trials to the target ([trials]; study/trials.hpp): a hypothesis that makes its own fills
  /// Prediction::trials with trials->count of them; others ignore it. Null: no trials.
  const TrialRequest* trials = nullptr;
};

/// A hypothesis about how the neuromuscular system resolves the redundancy of pointing: one
/// call. predict() must be thread-safe (it is called concurrently for different targets) and
/// deterministic (the same answer for the same arguments, whatever the thread or process).
class Hypothesis {
 public:
  virtual ~Hypothesis() = default;
  /// The final posture and Delta-PS for a movement from neutral to `target`, and the movement
  /// itself when `request` asks for it and the hypothesis predicts one.
  virtual Prediction predict(const Parameters& params, const Target& target,
                             const PredictionRequest& request) const = 0;
  /// predict() without the movement.
  Prediction predict(const Parameters& params, const Target& target) const { return predict(params, target, {}); }
};

/// What a study needs to know of a hypothesis before it runs, given by its registry entry for
/// the options it was built with.
struct HypothesisTraits {
  /// predict() spends most of its time under a process-wide lock (an Ipopt solve: MUMPS in this
  /// Ipopt build is not safe for concurrent solves), so threads gain nothing: a study with such
  /// a hypothesis runs its items in worker processes instead (execution/study_run.hpp).
  bool serial_solver = false;
  /// The kind of movement predict() gives when asked; nothing for a final posture only.
  std::optional<MovementPath> movement;
};

/// A hypothesis built from its options, with those options as used: every declared option
/// with its value, defaults included (the resolved config's [hypotheses.<name>] table).
struct BuiltHypothesis {
  std::unique_ptr<Hypothesis> hypothesis;
  toml::table options;
  HypothesisTraits traits;
};

/// Reads a hypothesis's options from its table (strictly: unknown keys, types and ranges are
/// refused; finish() is called) and builds it.
using HypothesisBuilder = std::function<BuiltHypothesis(TomlOptions& options)>;

/// Name, one-line description, builder and the documented options of a registered hypothesis.
struct HypothesisInfo {
  std::string name;
  std::string description;
  HypothesisBuilder build;
  /// The option table's rows with their defaults, for docs/options.md and `wristlab options`.
  std::function<std::vector<OptionRow>()> option_rows;
};

/// The registry entry of a hypothesis built from a declared options struct (common/options.hpp):
/// its reader, its resolved table and its docs all come from `Options::fields`. `defaults` is
/// the struct the reader starts from; `traits` says what the hypothesis built from given options
/// is (empty: a final posture only, no serial solver).
template <DeclaresOptions Options>
HypothesisInfo declared_hypothesis(std::string name, std::string description, Options defaults,
                                   std::function<std::unique_ptr<Hypothesis>(const Options&)> make,
                                   std::function<HypothesisTraits(const Options&)> traits = {}) {
  HypothesisInfo info;
  info.name = std::move(name);
  info.description = std::move(description);
  info.build = [defaults, make, traits](TomlOptions& t) {
    Options o = defaults;
    read_options(t, o);
    return BuiltHypothesis{make(o), options_table(o), traits ? traits(o) : HypothesisTraits{}};
  };
  info.option_rows = [defaults] { return wristlab::option_rows(defaults); };
  return info;
}

/// The options of a hypothesis that has none.
struct NoOptions {
  template <class Fields>
  void fields(Fields&) {}
};

/// All registered hypotheses, sorted by name.
std::vector<HypothesisInfo> registered_hypotheses();

/// Builds a hypothesis from its options; throws InputError naming the valid ones for an unknown
/// name. The builder runs outside the registry's lock, so it may itself call into the registry.
BuiltHypothesis build_hypothesis(const std::string& name, TomlOptions& options);
/// build_hypothesis()'s hypothesis alone.
std::unique_ptr<Hypothesis> make_hypothesis(const std::string& name, TomlOptions& options);
/// With default options.
std::unique_ptr<Hypothesis> make_hypothesis(const std::string& name);

/// Registers a hypothesis while the program runs (e.g. one written in Python): afterwards it
/// can be named in any study config like a built-in one. Throws InputError for an empty name
/// or one already registered, unless `replace` is set and the earlier registration was also
/// made by this function (hypotheses registered at start-up are never replaced). Thread-safe.
void register_hypothesis(HypothesisInfo info, bool replace = false);

/// Registers a hypothesis at static-initialisation time; a duplicate name aborts the program
/// at start-up with a message (it is a programming error, caught by any test run).
struct RegisterHypothesis {
  explicit RegisterHypothesis(HypothesisInfo info);
};

}  // namespace wristlab
