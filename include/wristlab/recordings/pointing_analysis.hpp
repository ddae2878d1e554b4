#pragma once
/// \file recordings/pointing_analysis.hpp
/// The analysis of the center-out pointing experiment of Section 3.2.1 (data processing and
/// data analysis, Figure 3-2, Section 3.3.1): from recordings of a session to Delta-PS per
/// outbound movement, the drift-corrected target angle, and each subject's sine fit in the
/// terms of Table 3-1.
///
/// Figure 3-2, as implemented (docs/pointing.md gives the evidence): a movement starts with
/// the forearm at PS angle theta_1 (drifted) and ends at theta_2; Delta-PS = theta_2 - theta_1
/// = alpha(end) - alpha(start). The target is shown at screen angle phi (the extrinsic angle of
/// Figure 3-4's convention). Its angle in the hand's own (intrinsic) frame at the start is
///
///     theta = angle of R(q_start)^T d_target on the screen of that frame,
///
/// with R = hand_orientation() and d_target the target's pointing direction; for a start at
/// the centre target (beta = gamma = 0) this is exactly theta = theta_1 + phi, the formula of
/// Figure 3-2 (Ry(theta_1)^T turns screen angle phi into phi + theta_1, clockwise positive).
///
/// Session inputs:
///   - a recording in a format of recording.hpp (joint angles or two-sensor orientations);
///   - a target list CSV with columns `target,angle_deg,radius_deg` (label, Figure 3-4 angle,
///     rotation from neutral);
///   - optionally a trial list CSV with columns `target,start_s,end_s`: the outbound movement to
///     `target` has its speed peak in [start_s, end_s]. Without it every detected movement that
///     starts at the centre and ends away from it is outbound and goes to the nearest target.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "wristlab/io/csv.hpp"
#include "wristlab/numerics/sine_fit.hpp"
#include "wristlab/numerics/statistics.hpp"
#include "wristlab/recordings/joint_signals.hpp"
#include "wristlab/recordings/recording.hpp"
#include "wristlab/study/experiment.hpp"
#include "wristlab/study/targets.hpp"

namespace wristlab {

/// One target of a session's target list.
struct PointingTarget {
  std::string label;  ///< as in the list, e.g. "T03"
  Target target;      ///< angle and radius (make_target)
};

/// One labelled outbound movement of a trial list.
struct PointingTrial {
  std::size_t target = 0;  ///< index into the session's target list
  double start_s = 0.0;    ///< window that contains the movement's speed peak [s]
  double end_s = 0.0;
};

/// Reads a target list (columns target, angle_deg, radius_deg, any order; '#' comments).
/// Refused with file, line, row and column: missing or unknown column, non-numbers, angle
/// outside [0, 360), radius outside (0, 60], empty or repeated label, no rows.
std::vector<PointingTarget> pointing_targets_from_table(const CsvTable& table);
/// pointing_targets_from_table() of a file.
std::vector<PointingTarget> read_pointing_targets(const std::string& path);
/// Writes a target list (17 significant digits).
void write_pointing_targets(std::ostream& out, const std::vector<PointingTarget>& targets);

/// Reads a trial list (columns target, start_s, end_s) against a session's targets. Refused
/// with file, line, row and column: unknown target label, non-numbers, end_s <= start_s,
/// windows not in increasing time order or overlapping, missing or unknown column.
std::vector<PointingTrial> pointing_trials_from_table(const CsvTable& table,
                                                      const std::vector<PointingTarget>& targets);
/// pointing_trials_from_table() of a file.
std::vector<PointingTrial> read_pointing_trials(const std::string& path,
                                                const std::vector<PointingTarget>& targets);
/// Writes a trial list.
void write_pointing_trials(std::ostream& out, const std::vector<PointingTrial>& trials,
                           const std::vector<PointingTarget>& targets);

/// Figure 3-2 for one movement.
struct MovementMeasure {
  double delta_ps = 0.0;           ///< alpha(end) - alpha(start) [rad]
  double target_angle = 0.0;       ///< drift-corrected (intrinsic) target angle, [0, 2 pi) [rad]
  double screen_angle = 0.0;       ///< the target's screen (extrinsic) angle, [0, 2 pi) [rad]
};

/// The target's angle in the hand frame at q_start (see the file comment), [0, 2 pi) [rad].
double intrinsic_target_angle(const Eigen::Vector3d& q_start, const Target& target);
/// Delta-PS and both target angles of a movement from q_start to q_end [rad].
MovementMeasure measure_movement(const Eigen::Vector3d& q_start, const Eigen::Vector3d& q_end,
                                 const Target& target);

/// Options of the analysis. Defaults in code only; docs/pointing.md points here.
struct PointingOptions {
  SignalOptions signal;               ///< filtering and movement detection (Section 2.2.1)
  /// A detected movement is outbound when it starts within this angle of the neutral pointing
  /// direction (the centre target) and ends farther than half the smallest target radius
  /// [deg], (0, 30]. 5 deg: well inside the 15 deg radius, wider than the tracker's 0.5 deg.
  double center_tolerance_deg = 5.0;
  /// Section 3.2.1: points farther than this many SD from the subject's mean Delta-PS are
  /// outliers, (0, 10] (thesis: 2).
  double outlier_sd = 2.0;
  bool remove_bias = true;            ///< Section 3.2.1: subtract the mean of the kept points
  bool drift_correction = true;       ///< use the corrected target angle (Figure 3-2) for fits
  /// Bins over the target angle for the across-subject mean curve (Figure 3-5), [4, 360];
  /// 16: one per target of Figure 3-1, centred on the targets' angles.
  int mean_curve_bins = 16;
  SineFitOptions fit;                 ///< the study's sine fit (numerics/sine_fit.hpp)
  double significance = 0.05;         ///< level of the radius and speed tests, (0, 0.5]
  /// Closed loop: a recovered fit matches the generating one when each of A, B, C lies within
  /// this many standard errors (docs/pointing.md derives them), (0, 100].
  double closed_loop_sigmas = 4.0;

  /// The [analysis] table; [signal] and [fit] are tables of their own.
  template <class Fields>
  void fields(Fields& f) {
    f("center_tolerance_deg", center_tolerance_deg, Range{1e-6, 30.0}, "deg",
      "a movement is outbound when it starts within this angle of the centre target");
    f("outlier_sd", outlier_sd, Range{1e-6, 10.0}, "", "points farther than this many SD from the subject's mean are outliers (Section 3.2.1: 2)");
    f("remove_bias", remove_bias, "subtract the mean of the kept points (Section 3.2.1)");
    f("drift_correction", drift_correction, "fit against the drift-corrected target angle (Figure 3-2)");
    f("mean_curve_bins", mean_curve_bins, Range{4, 360}, "", "bins of the across-subject mean curve (Figure 3-5; 16: one per target)");
    f("significance", significance, Range{1e-9, 0.5}, "", "level of the radius and speed tests");
    f("closed_loop_sigmas", closed_loop_sigmas, Range{1e-6, 100.0}, "",
      "a recovered fit matches the generating one within this many standard errors of each of A, B, C");
  }
  /// Empty when valid, otherwise names the option, its value and the rule.
  std::string validate() const;
};

/// One recording of a session with what is known about it.
struct PointingSession {
  std::string label;                   ///< e.g. "15deg-comfortable" or the file name
  std::string speed;                   ///< "comfortable", "fast" or "" (unknown)
  JointRecording recording;            ///< joint angles [rad]
  std::vector<PointingTarget> targets; ///< the session's target list
  std::vector<PointingTrial> trials;   ///< empty: assign by nearest target
};

/// One outbound movement.
struct PointingMovement {
  std::string subject, session, speed;
  std::size_t target = 0;          ///< index into the session's target list
  std::string target_label;
  double radius_deg = 0.0;         ///< the target's radius [deg]
  double peak_s = 0.0;             ///< time of the speed peak [s]
  Eigen::Vector3d q_start = Eigen::Vector3d::Zero(), q_end = Eigen::Vector3d::Zero();  ///< [rad]
  MovementMeasure measure;
  bool labelled = false;           ///< assigned by the trial list (else nearest target)
  bool outlier = false;            ///< set by fit_subject_movements()
};

/// Counts of one session's extraction.
struct SessionExtraction {
  std::vector<PointingMovement> outbound;  ///< in time order
  std::size_t detected = 0;     ///< movements detected by speed
  std::size_t not_outbound = 0; ///< inbound (or neither) movements left out
  std::size_t trials_without_movement = 0;  ///< labelled trials in which nothing was detected
};

/// Filtering, detection (joint_signals.hpp), outbound test, assignment and Figure 3-2 per movement.
/// Joint angles at a movement's start and end are the filtered angles at its segment's first
/// and last samples (5 % of peak speed). Throws InputError for invalid options, a session
/// without targets, or too short a recording.
SessionExtraction extract_outbound_movements(const PointingSession& session,
                                             const std::string& subject,
                                             const PointingOptions& options);

/// The signal-sized buffers of an extraction (filtered angles and velocities, speed), for a
/// caller that extracts session after session to reuse: allocating them afresh for every
/// session costs more than the filtering (fresh pages are faulted in and zeroed).
struct ExtractionBuffers {
  std::array<std::vector<double>, 3> q, qd;  ///< filtered angles [rad] and velocities [rad/s]
  std::vector<double> speed;                 ///< Eq. 2-1 [rad/s]
  std::vector<double> sorted;                ///< detect_movements()'s scratch space
  std::vector<char> taken;
};
/// extract_outbound_movements() in `buffers` (their contents afterwards are unspecified).
SessionExtraction extract_outbound_movements(const PointingSession& session, const std::string& subject,
                                             const PointingOptions& options, ExtractionBuffers& buffers);

/// Section 3.2.1 per subject: the pooled Delta-PS [deg], outliers and bias removed, sine fit.
struct SubjectPointingFit {
  std::string subject;
  std::size_t movements = 0, kept = 0, outliers = 0;
  double mean_deg = 0.0, sd_deg = 0.0;  ///< of all pooled Delta-PS (the outlier rule's)
  double bias_deg = 0.0;                ///< mean of the kept points (subtracted if remove_bias)
  SineFit fit;                          ///< of kept Delta-PS - bias [deg] against angle [rad]
  double residual_deg2 = 0.0;           ///< sum of squared fit residuals [deg^2] (Table 3-1's)
  /// The Table 3-1 row (phase in [0, 360) deg).
  SubjectFit row() const;
};

/// Marks outliers of `movements` (all of one subject) and fits. `drift_correction` chooses the
/// corrected or the screen angle. Throws nothing; a failed fit is in fit.status.
SubjectPointingFit fit_subject_movements(const std::string& subject,
                                         std::vector<PointingMovement*>& movements,
                                         const PointingOptions& options, bool drift_correction);

/// Indices of the points within k SD (sample SD) of the mean; all when fewer than 3 points.
std::vector<bool> within_sd(const std::vector<double>& x, double k);

/// The across-subject mean Delta-PS curve (Figure 3-5): per subject, the mean of its kept,
/// bias-removed Delta-PS in each angle bin; then the mean over subjects per bin; its sine fit.
struct MeanCurve {
  std::vector<double> angle_deg;   ///< bin centres [deg]
  std::vector<double> mean_deg;    ///< across-subject mean Delta-PS [deg] (bins with data)
  std::vector<std::size_t> subjects;  ///< subjects contributing to each bin
  SineFit fit;
};
MeanCurve mean_curve(const std::vector<PointingMovement>& movements,
                     const std::vector<SubjectPointingFit>& fits, const PointingOptions& options,
                     bool drift_correction);

/// The sine fit of one subject in one condition (radius x speed): its kept, bias-removed points.
struct ConditionFit {
  std::string subject;
  double radius_deg = 0.0;
  std::string speed;
  std::size_t points = 0;
  SineFit fit;  ///< status too_few_points below 8 points
};
/// Every (subject, radius, speed) condition's fit, with the angle options.drift_correction chooses.
std::vector<ConditionFit> condition_fits(const std::vector<PointingMovement>& movements,
                                         const std::vector<SubjectPointingFit>& fits,
                                         const PointingOptions& options);

/// Whether the amplitude depends on a factor (radius or speed): the amplitudes of the
/// condition fits, tested by the two-way mixed ANOVA of numerics/statistics.hpp with the factor fixed,
/// subject random and the levels of the other factor as replicates (the factor is tested
/// against factor x subject, a repeated-measures test).
struct AmplitudeDependence {
  std::string factor;                       ///< "radius" or "speed"
  std::vector<std::string> levels;          ///< e.g. "15", "22.5" or "comfortable", "fast"
  std::vector<double> mean_amplitude_deg;   ///< per level, over subjects and replicates
  MixedAnovaResult anova;
  bool significant = false;                 ///< anova.ok and fixed.p < significance
  std::string test;                         ///< description of the test, for reports
};
AmplitudeDependence amplitude_dependence(const std::vector<ConditionFit>& conditions,
                                         const std::vector<std::string>& subjects,
                                         const std::string& factor,
                                         const PointingOptions& options);

/// Writes fits in the columns study/experiment.hpp reads (subject, amplitude_deg,
/// frequency_cycles_per_rev, phase_deg, residual), 17 significant digits, followed by "mean"
/// and "sd" rows over the subjects as Table 3-1 lists them (when there are two or more).
void write_subject_fits_csv(std::ostream& out, const std::vector<SubjectFit>& fits,
                            const std::string& comment = "");

}  // namespace wristlab
