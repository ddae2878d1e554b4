#pragma once
/// \file recordings/torque_study.hpp
/// The Chapter 2 study: every subject's recordings (read, or synthesized in memory from the
/// protocol), the Section 2.2.1 processing, the per-movement torque analysis, and the
/// aggregates of Section 2.3 (by target category, session and movement duration, with the
/// two-way mixed ANOVA of Section 2.2.3) as a typed result. Its config is
/// recordings/torque_config.hpp; its outputs (movements.csv, summary.json, report.md,
/// config.toml) recordings/torque_report.hpp.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wristlab/numerics/statistics.hpp"
#include "wristlab/recordings/torque_analysis.hpp"
#include "wristlab/recordings/torque_config.hpp"

namespace wristlab {

/// One recording of one subject, ready for analysis, with the ground truth when synthetic.
struct SubjectRecording {
  std::string label;                    ///< file name, or the session's speed
  JointRecording recording;
  std::vector<PlannedMovement> plan;    ///< empty for recorded files
  std::string speed;                    ///< "comfortable" / "fast" when known
};

/// The synthetic sessions of subject `index` (comfortable, then fast), seeded from the
/// protocol seed and the index.
std::vector<SyntheticSession> synthesize_subject(const TorqueStudyConfig& c, std::size_t index);

/// Seed of session `session` (0 comfortable, 1 fast) of subject `index`.
std::uint64_t session_seed(std::uint64_t seed, std::size_t index, int session);

/// One analysed movement with what is known about it.
struct MovementRecord {
  std::string subject, recording, speed, target, category, direction;
  MovementTorques torques;
};

/// Processing, detection and analysis of one subject's recordings.
std::vector<MovementRecord> analyze_subject(const SubjectSpec& subject,
                                            const std::vector<SubjectRecording>& recordings,
                                            const SignalOptions& options);

/// The interaction-to-main ratios of Eqs. 2-4 and 2-5, in the order of the arrays below.
enum Ratio : int { kRatioAll = 0, kRatioInertia = 1, kRatioDamping = 2, kRatioStiffness = 3 };
inline constexpr int kRatioCount = 4;
/// "all", "inertia", "damping", "stiffness".
const char* ratio_name(int ratio);

/// Statistics over one group of movements.
struct MovementGroup {
  std::size_t count = 0;
  std::array<Descriptive, 4> elements;      ///< Eq. 2-3 magnitude per Element [N m]
  std::array<Descriptive, kRatioCount> ratios;  ///< per Ratio [fraction]
  /// Per approximation: of each movement's time-averaged and largest error [% of peak torque].
  std::array<Descriptive, kApproximationCount> mean_error_pct, max_error_pct;
};

/// One bin of movement durations (Figures 2-2, 2-4).
struct DurationBin {
  double from_s = 0.0, to_s = 0.0;
  MovementGroup movements;
};

/// The shares of inertia and damping in the summed element torques of the fastest movements
/// (Section 2.3.1: "durations less than 250 ms").
struct FastMovements {
  double duration_below_s = 0.25;
  std::size_t count = 0;
  double inertia_mean_pct = 0.0, inertia_max_pct = 0.0;
  double damping_mean_pct = 0.0, damping_max_pct = 0.0;
};

/// One adjacent pair of an ordering, tested on its own.
struct PairwiseTest {
  std::string greater, smaller;
  MixedAnovaResult anova;
  double mean_difference = 0.0;  ///< mean over movements of greater - smaller
  bool holds = false;            ///< mean_difference > 0
};

/// The mixed two-way ANOVA (quantity fixed x subject random) of an ordering of quantities,
/// and each adjacent pair of it.
struct OrderingTest {
  std::vector<std::string> levels;  ///< from the largest expected to the smallest
  MixedAnovaResult anova;
  std::vector<PairwiseTest> pairwise;
};

/// The aggregates of Section 2.3 over analysed movements.
struct TorqueSummary {
  std::size_t movement_count = 0;
  MovementGroup all;
  std::map<std::string, MovementGroup> categories;  ///< by target category (Figure 2-3)
  std::map<std::string, MovementGroup> speeds;      ///< by session, when known
  std::vector<DurationBin> durations;               ///< bins of 0.1 s
  std::array<double, kApproximationCount> largest_max_error_pct{};  ///< over all movements
  FastMovements fast;
  OrderingTest element_order;   ///< gravity > stiffness > damping > inertia
  OrderingTest ratio_order;     ///< R_stiffness > R_damping > R_inertia
  std::optional<OrderingTest> element_order_pure_ps;  ///< movements of the PS targets only
};

/// The aggregates of movements; `subject_names` are the random factor's levels.
TorqueSummary summarize_movements(const std::vector<MovementRecord>& movements,
                                  const std::vector<std::string>& subject_names);

/// The whole study's results.
struct TorqueStudyResult {
  std::vector<MovementRecord> movements;  ///< subject by subject, in time order
  TorqueSummary summary;
  double analysis_seconds = 0.0;          ///< wall time of input, processing and analysis
  double input_seconds = 0.0;             ///< time the workers spent reading or synthesizing
                                          ///< recordings, summed over workers [s]
  unsigned threads = 1;                   ///< workers used
};

/// Runs the study: reads (or synthesizes, in memory) every subject's recordings and analyses
/// them, subjects in parallel on `threads` workers; then the aggregates.
TorqueStudyResult run_torque_study(const TorqueStudyConfig& c);

/// Writes the synthetic recordings of every subject into `dir` (one CSV per subject and
/// session, in c.synthetic_format) and returns the paths written.
std::vector<std::string> write_synthetic_recordings(const TorqueStudyConfig& c,
                                                    const std::string& dir);

}  // namespace wristlab
