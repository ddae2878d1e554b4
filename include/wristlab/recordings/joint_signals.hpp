#pragma once
/// \file recordings/joint_signals.hpp
/// The processing of recorded joint angles (Section 2.2.1): the chain
/// angle -> filter -> differentiate -> filter -> differentiate -> filter, and movement
/// detection and segmentation on the speed of Eq. 2-1.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "wristlab/common/options.hpp"

namespace wristlab {

/// Options of the processing chain (Section 2.2.1): the [signal] table of the torque and the
/// pointing analyses.
struct SignalOptions {
  int filter_order = 4;           ///< Butterworth order per pass; even, 2..8 (Section 2.2.1: 4)
  double cutoff_hz = 20.0;        ///< low-pass cut-off [Hz], (0, fs/2) (Section 2.2.1: 20 Hz)
  double segment_fraction = 0.05; ///< segment ends where speed first drops below this fraction
                                  ///< of the peak, (0, 1) (Section 2.2.1: 5 %)
  /// smallest peak speed that counts as a movement [deg/s] (0.2 rad/s; a 15 deg movement of
  /// 1.5 s peaks at 19 deg/s)
  double min_peak_speed_deg_s = 11.459155902616464;
  double still_factor = 5.0;      ///< a peak must also exceed this multiple of the still-period
                                  ///< speed level (the 25th percentile of speed), >= 1
  double min_duration_s = 0.05;   ///< shorter segments are noise, not movements [s], >= 0

  template <class Fields>
  void fields(Fields& f) {
    f("filter_order", filter_order, Range{2, 8}, "", "Butterworth order per pass, even (Section 2.2.1: 4)");
    f("cutoff_hz", cutoff_hz, Range{1e-6, 1e5}, "Hz", "low-pass cut-off, below half the sample rate (Section 2.2.1: 20 Hz)");
    f("segment_fraction", segment_fraction, Range{1e-6, 0.999}, "",
      "a movement ends where its speed first drops below this fraction of its peak (Section 2.2.1: 5 %)");
    f("min_peak_speed_deg_s", min_peak_speed_deg_s, Range{1e-6, 1e5}, "deg/s",
      "smallest peak speed that counts as a movement");
    f("still_factor", still_factor, Range{1.0, 1e6}, "",
      "a peak must also exceed this multiple of the still-period speed (the 25th percentile)");
    f("min_duration_s", min_duration_s, Range{0.0, 100.0}, "s", "shorter segments are noise, not movements");
  }
  /// Empty string when valid, otherwise names the option, its value and the rule.
  std::string validate() const;
};

/// Joint angles, velocities and accelerations after the Section 2.2.1 chain, per channel
/// (alpha, beta, gamma) [rad, rad/s, rad/s^2], with the Eq. 2-1 speed [rad/s].
struct ProcessedSignals {
  std::vector<double> time;                ///< [s]
  std::array<std::vector<double>, 3> q;    ///< filtered angles
  std::array<std::vector<double>, 3> qd;   ///< filtered velocities
  std::array<std::vector<double>, 3> qdd;  ///< filtered accelerations
  std::vector<double> speed;               ///< Eq. 2-1 from q[1] and qd
  double sample_rate_hz = 0.0;             ///< from the mean sample spacing
  std::size_t size() const { return time.size(); }
};

/// Smallest number of samples the chain accepts (the filter needs room to settle).
constexpr std::size_t kMinProcessSamples = 16;

/// Section 2.2.1: q -> filter; differentiate -> filter = qdot; differentiate -> filter = qddot;
/// then the Eq. 2-1 speed. Angles in channels (alpha, beta, gamma) [rad], t increasing [s].
/// Throws InputError for invalid options or fewer than kMinProcessSamples samples.
ProcessedSignals process_joint_angles(const std::vector<double>& t,
                                      const std::array<std::vector<double>, 3>& q,
                                      const SignalOptions& options = {});

/// One movement: samples [begin, end) of a recording, with its speed peak.
struct MovementSegment {
  std::size_t begin = 0, end = 0, peak = 0;
};

/// Section 2.2.1: from the peak at index `peak` outward to the first sample on each side whose
/// speed is below fraction * speed[peak]; those two samples are included. Never crosses
/// `lo` or `hi` (exclusive upper limit). Returns nothing when a side reaches the limit without
/// dropping below the threshold (an incomplete movement).
std::optional<MovementSegment> segment_at_peak(const std::vector<double>& speed,
                                               std::size_t peak, double fraction,
                                               std::size_t lo, std::size_t hi);

/// Detection: every peak of the speed that stands out of the still periods (above
/// max(min_peak_speed, still_factor x 25th percentile of speed)) is one movement, segmented by
/// segment_at_peak(). Peaks are taken from the highest down; a segment never overlaps
/// another; incomplete movements at the recording's ends and segments shorter than
/// min_duration_s are dropped. Result in time order.
std::vector<MovementSegment> detect_movements(const std::vector<double>& time,
                                              const std::vector<double>& speed,
                                              const SignalOptions& options = {});
/// detect_movements() with its signal-sized scratch space (a copy of the speed for the
/// percentile, the taken samples) in `sorted` and `taken`, for a caller that detects in
/// recording after recording to reuse.
std::vector<MovementSegment> detect_movements(const std::vector<double>& time,
                                              const std::vector<double>& speed,
                                              const SignalOptions& options, std::vector<double>& sorted,
                                              std::vector<char>& taken);

}  // namespace wristlab
