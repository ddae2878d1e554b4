#pragma once
/// \file recordings/recording.hpp
/// Recordings of wrist and forearm movements (Section 2.2.1) and their formats (CSV, OpenSim
/// Storage).
///
/// Joint-angle recordings: header `time,alpha,beta,gamma` (time in s; angles in the unit of
/// RecordingOptions::angle_unit), or `time,alpha_deg,beta_deg,gamma_deg` /
/// `time,alpha_rad,beta_rad,gamma_rad`, where the header declares the unit.
///
/// Any of these in a .mat file or under other names: RecordingOptions::mapping.
///
/// Orientation recordings of two sensors, the forearm (reference) sensor and the hand sensor,
/// each per sample as a unit quaternion (`forearm_qw,forearm_qx,forearm_qy,forearm_qz,
/// hand_qw,...`) or a rotation matrix (`forearm_r11,forearm_r12,...,forearm_r33,hand_r11,...`,
/// row-major), both mapping sensor components into the tracker's frame. Joint angles follow by
/// inverse kinematics in the Euler sequence alpha, beta, gamma (Ry Rz Rx, model/kinematics.hpp)
/// relative to a calibration pose held at neutral:
///
///     R_joint(t) = C^T R_f(0) R_f(t)^T R_h(t) R_h(0)^T C,
///
/// with R_f(0), R_h(0) the sensor orientations in the calibration pose and C the stationary
/// (anatomical) frame in tracker components at calibration (identity when the tracker's axes
/// are x normal to the palm, y along the forearm to the elbow, z towards the thumb). The
/// forearm sensor carries the stationary frame: it must be on a segment that does not pronate
/// (upper arm, support, or a forearm segment whose rotation is to be removed).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"
#include "wristlab/io/column_mapping.hpp"
#include "wristlab/io/csv.hpp"

namespace wristlab {

/// Unit of angle columns without a unit suffix.
enum class AngleUnit { kRadians, kDegrees };
constexpr std::array<Spelling<AngleUnit>, 2> option_spellings(AngleUnit) {
  return {{{AngleUnit::kRadians, "radians", ""}, {AngleUnit::kDegrees, "degrees", ""}}};
}

/// What a synthetic recording is written as.
enum class RecordingFormat {
  kJointAngles,   ///< time, alpha, beta, gamma
  kOrientations,  ///< two sensors' orientations (the forearm's and the hand's)
};
constexpr std::array<Spelling<RecordingFormat>, 2> option_spellings(RecordingFormat) {
  return {{{RecordingFormat::kJointAngles, "joint_angles", "time, alpha, beta, gamma"},
           {RecordingFormat::kOrientations, "orientations", "two sensors' orientations"}}};
}

/// Checks applied when reading any recording: the [recordings] table of the torque and the
/// pointing analyses.
struct RecordingOptions {
  AngleUnit angle_unit = AngleUnit::kRadians;  ///< for columns alpha, beta, gamma (no suffix)
  double max_gap_factor = 1.5;  ///< a time step above this multiple of the median step is a
                                ///< gap and refused, > 1 (jitter of a ~300 Hz tracker passes)
  std::size_t min_samples = 16; ///< shorter recordings are too short to filter, >= 3
  /// Orientation recordings: the calibration pose is the mean of the samples in the first
  /// calibration_s seconds (0: the first sample only) [s], >= 0.
  double calibration_s = 0.0;
  /// Orientation recordings: the stationary frame's axes in tracker components at calibration
  /// (columns x, y, z); must be a rotation.
  Eigen::Matrix3d stationary_in_tracker = Eigen::Matrix3d::Identity();
  /// Which columns are alpha, beta, gamma (and time), with signs and offsets, or OpenSim's
  /// names of a model's coordinates (io/column_mapping.hpp); applies to every format.
  ColumnMapping mapping;
  /// Resample onto a uniform grid at this rate, by a natural cubic spline, before the filters
  /// (numerics/resample.hpp) [Hz]; 0: no resampling, and a gap is refused. With resampling a
  /// gap is a step above max_gap_factor times the longer of the median step and 1/resample_hz.
  double resample_hz = 0.0;

  template <class Fields>
  void fields(Fields& f) {
    f("angle_unit", angle_unit, "unit of the angle columns alpha, beta, gamma without a unit suffix");
    f("max_gap_factor", max_gap_factor, Range{1.000001, 1e6}, "",
      "a time step above this multiple of the median step is a gap, and the recording is refused");
    f("min_samples", min_samples, Range{3, 1e9}, "", "shorter recordings are too short to filter");
    f("calibration_s", calibration_s, Range{0.0, 1e4}, "s",
      "orientation recordings: the calibration pose is the mean over this first stretch (0: the first sample)");
    f("", mapping, "the mapping of the file's columns");
    f("resample_hz", resample_hz, Range{0.0, 1e6}, "Hz",
      "resample onto a uniform grid at this rate (natural cubic spline) before the filters; 0: off, gaps refused");
  }
};

/// Joint angles over time, the input of the analysis.
struct JointRecording {
  std::string source;                        ///< file name, for messages
  std::vector<double> time;                  ///< [s], strictly increasing
  std::array<std::vector<double>, 3> q;      ///< alpha, beta, gamma [rad]
  std::size_t size() const { return time.size(); }
};

/// Two-sensor orientations over time.
struct OrientationRecording {
  std::string source;
  std::vector<double> time;                  ///< [s]
  std::vector<Eigen::Matrix3d> forearm;      ///< forearm sensor orientation in tracker frame
  std::vector<Eigen::Matrix3d> hand;         ///< hand sensor orientation in tracker frame
};

/// Reads a joint-angle or an orientation recording, whichever the header shows, and returns
/// joint angles [rad]. Refused with an InputError naming file, line, row and column: wrong
/// column count or unknown header, non-numeric or non-finite cells, non-increasing or
/// duplicated time, gaps, too few samples, non-unit quaternions, non-rotation matrices.
/// An OpenSim Storage file (.sto, .mot; io/storage.hpp) is a joint-angle recording whose unit
/// its inDegrees key gives (angle_unit must be left at radians); a .mat file (io/mat_file.hpp)
/// one in angle_unit. In those, and in a CSV file read with a mapping, columns other than
/// time, alpha, beta, gamma (after the mapping: the other coordinates of an OpenSim model)
/// are left out.
JointRecording read_recording(const std::string& path, const RecordingOptions& options = {});
/// As read_recording(), from a table already read.
JointRecording recording_from_table(const CsvTable& table, const RecordingOptions& options = {});

/// Whether a header is an orientation recording (quaternion or matrix columns).
bool is_orientation_header(const std::vector<std::string>& header);

/// Inverse kinematics relative to the calibration pose (see the file comment) [rad].
/// Throws InputError when the recording is empty or the two sensors' sample counts differ.
JointRecording joint_angles_from_orientations(const OrientationRecording& r,
                                              const RecordingOptions& options = {});

/// Writes a joint-angle recording with header `time,alpha,beta,gamma` (radians) or
/// `time,alpha_deg,beta_deg,gamma_deg`.
void write_joint_recording(std::ostream& out, const JointRecording& r, AngleUnit unit);
/// Writes an orientation recording with quaternion columns (w >= 0).
void write_orientation_recording(std::ostream& out, const OrientationRecording& r);

}  // namespace wristlab
