#include "wristlab/recordings/joint_signals.hpp"

#include <algorithm>
#include <cmath>

#include "wristlab/common/error.hpp"
#include "wristlab/common/text.hpp"
#include "wristlab/common/units.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/numerics/signal.hpp"

namespace wristlab {
std::string SignalOptions::validate() const {
  if (filter_order < 2 || filter_order > 8 || filter_order % 2 != 0)
    return "filter_order must be even and in 2..8 (got " + std::to_string(filter_order) + ")";
  if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz))
    return "cutoff_hz must be positive (got " + message_number(cutoff_hz) + ")";
  if (!(segment_fraction > 0.0 && segment_fraction < 1.0))
    return "segment_fraction must lie in (0, 1) (got " + message_number(segment_fraction) + ")";
  if (!(min_peak_speed_deg_s > 0.0) || !std::isfinite(min_peak_speed_deg_s))
    return "min_peak_speed_deg_s must be positive (got " + message_number(min_peak_speed_deg_s) + ")";
  if (!(still_factor >= 1.0) || !std::isfinite(still_factor))
    return "still_factor must be >= 1 (got " + message_number(still_factor) + ")";
  if (!(min_duration_s >= 0.0) || !std::isfinite(min_duration_s))
    return "min_duration_s must be >= 0 (got " + message_number(min_duration_s) + ")";
  return "";
}

ProcessedSignals process_joint_angles(const std::vector<double>& t,
                                      const std::array<std::vector<double>, 3>& q,
                                      const SignalOptions& o) {
  if (const std::string e = o.validate(); !e.empty()) throw InputError("signal options: " + e);
  const std::size_t n = t.size();
  if (n < kMinProcessSamples)
    throw InputError("signal: " + std::to_string(n) + " samples are too few to filter (need " +
                     std::to_string(kMinProcessSamples) + ")");
  for (const auto& c : q)
    if (c.size() != n) throw InputError("signal: every angle channel needs one value per time");
  ProcessedSignals out;
  out.time = t;
  out.sample_rate_hz = static_cast<double>(n - 1) / (t[n - 1] - t[0]);
  const SosFilter f = butterworth_lowpass(o.filter_order, o.cutoff_hz, out.sample_rate_hz);
  const std::size_t pad = default_pad_length(f);
  // Section 2.2.1: filter, differentiate, filter, differentiate, filter, each filtering in
  // place in the output (no other signal-sized buffer is allocated).
  out.q = q;
  filtfilt_in_place<3>(f, {&out.q[0], &out.q[1], &out.q[2]}, pad);
  differentiate3(t, out.q, out.qd);
  filtfilt_in_place<3>(f, {&out.qd[0], &out.qd[1], &out.qd[2]}, pad);
  differentiate3(t, out.qd, out.qdd);
  filtfilt_in_place<3>(f, {&out.qdd[0], &out.qdd[1], &out.qdd[2]}, pad);
  out.speed.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out.speed[i] = angular_speed({0.0, out.q[1][i], 0.0}, {out.qd[0][i], out.qd[1][i], out.qd[2][i]});
  return out;
}

std::optional<MovementSegment> segment_at_peak(const std::vector<double>& speed,
                                               std::size_t peak, double fraction,
                                               std::size_t lo, std::size_t hi) {
  hi = std::min(hi, speed.size());
  if (peak < lo || peak >= hi) return std::nullopt;
  const double threshold = fraction * speed[peak];
  std::size_t b = peak;
  while (speed[b] >= threshold) {
    if (b == lo) return std::nullopt;
    --b;
  }
  std::size_t e = peak;
  while (speed[e] >= threshold) {
    if (e + 1 >= hi) return std::nullopt;
    ++e;
  }
  return MovementSegment{b, e + 1, peak};
}

std::vector<MovementSegment> detect_movements(const std::vector<double>& time,
                                              const std::vector<double>& speed,
                                              const SignalOptions& o) {
  std::vector<double> sorted;
  std::vector<char> taken;
  return detect_movements(time, speed, o, sorted, taken);
}

std::vector<MovementSegment> detect_movements(const std::vector<double>& time,
                                              const std::vector<double>& speed,
                                              const SignalOptions& o, std::vector<double>& sorted,
                                              std::vector<char>& taken) {
  if (const std::string e = o.validate(); !e.empty()) throw InputError("signal options: " + e);
  const std::size_t n = speed.size();
  std::vector<MovementSegment> found;
  if (n < 3 || time.size() != n) return found;
  // The still-period level: the 25th percentile of speed (movements fill less than 3/4).
  sorted.assign(speed.begin(), speed.end());
  auto q25 = sorted.begin() + static_cast<std::ptrdiff_t>(n / 4);
  std::nth_element(sorted.begin(), q25, sorted.end());
  const double threshold = std::max(kDeg * o.min_peak_speed_deg_s, o.still_factor * *q25);
  // Candidate peaks: local maxima above the threshold, highest first.
  std::vector<std::size_t> peaks;
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (speed[i] >= threshold && speed[i] >= speed[i - 1] && speed[i] > speed[i + 1])
      peaks.push_back(i);
  std::sort(peaks.begin(), peaks.end(), [&](std::size_t a, std::size_t b) {
    return speed[a] > speed[b] || (speed[a] == speed[b] && a < b);
  });
  taken.assign(n, 0);
  for (std::size_t p : peaks) {
    if (taken[p]) continue;
    // Limits: the nearest taken samples on either side.
    std::size_t lo = p, hi = p + 1;
    const double thr = o.segment_fraction * speed[p];
    while (lo > 0 && !taken[lo - 1] && speed[lo] >= thr) --lo;
    while (hi < n && !taken[hi] && speed[hi - 1] >= thr) ++hi;
    const auto seg = segment_at_peak(speed, p, o.segment_fraction, lo, hi);
    if (!seg) {
      taken[p] = 1;  // a ripple on another movement's flank or an incomplete movement
      continue;
    }
    for (std::size_t i = seg->begin; i < seg->end; ++i) taken[i] = 1;
    if (time[seg->end - 1] - time[seg->begin] < o.min_duration_s) continue;
    found.push_back(*seg);
  }
  std::sort(found.begin(), found.end(),
            [](const MovementSegment& a, const MovementSegment& b) { return a.begin < b.begin; });
  return found;
}

}  // namespace wristlab
