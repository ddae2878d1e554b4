#include "wristlab/signal.hpp"

#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <numbers>
#include <sstream>

#include "wristlab/error.hpp"
#include "wristlab/kinematics.hpp"

namespace wristlab {
namespace {

// DC gain of one section.
double dc_gain(const Biquad& s) { return (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2); }

// Samples of N channels to filter in place: the first of each channel, their number and the
// direction (+1 forward, -1 backward).
template <std::size_t N>
struct Stretch {
  std::array<double*, N> first;
  std::size_t n;
  std::ptrdiff_t step;
};

// One causal pass of the cascade in place over the concatenation of `stretches`, N channels at
// once (independent recursions interleaved for instruction-level parallelism), each section
// starting from the steady state of a constant input u0 (direct form II transposed:
// y = b0 x + z1, z1 = b1 x - a1 y + z2, z2 = b2 x - a2 y).
template <std::size_t N>
void pass_in_place(const SosFilter& f, std::array<double, N> u0,
                   std::initializer_list<Stretch<N>> stretches) {
  for (const Biquad& s : f.sections) {
    const double g = dc_gain(s);
    std::array<double, N> z1, z2;
    for (std::size_t c = 0; c < N; ++c) {
      z2[c] = (s.b2 - s.a2 * g) * u0[c];
      z1[c] = (s.b1 - s.a1 * g) * u0[c] + z2[c];
    }
    for (const Stretch<N>& st : stretches) {
      std::array<double*, N> ptr = st.first;
      for (std::size_t i = 0; i < st.n; ++i) {
        for (std::size_t c = 0; c < N; ++c) {
          const double in = *ptr[c];
          const double y = s.b0 * in + z1[c];
          z1[c] = s.b1 * in - s.a1 * y + z2[c];
          z2[c] = s.b2 * in - s.a2 * y;
          *ptr[c] = y;
          ptr[c] += st.step;
        }
      }
    }
    for (std::size_t c = 0; c < N; ++c) u0[c] *= g;
  }
}

// Zero-phase filtering of N channels of equal length in place (see filtfilt()). Only the
// odd-reflection pads (pad samples at each end) are held apart: the forward pass runs over
// front pad, signal and back pad, the backward pass over back pad and signal (its output over
// the front pad is not needed). No copy of the signal is made.
template <std::size_t N>
void filtfilt_in_place(const SosFilter& f, const std::array<std::vector<double>*, N>& x,
                       std::size_t pad_length) {
  const std::size_t n = x[0]->size();
  if (n < 2) throw InputError("filtfilt: needs at least 2 samples (got " + std::to_string(n) + ")");
  const std::size_t pad = std::min(pad_length, n - 1);
  std::array<std::vector<double>, N> front, back;
  std::array<double, N> first, last;
  Stretch<N> fwd_front{{}, pad, 1}, fwd_x{{}, n, 1}, fwd_back{{}, pad, 1};
  Stretch<N> bwd_back{{}, pad, -1}, bwd_x{{}, n, -1};
  for (std::size_t c = 0; c < N; ++c) {
    // Odd reflection about the end values keeps the value and the slope continuous.
    std::vector<double>& v = *x[c];
    front[c].resize(pad);
    back[c].resize(pad);
    for (std::size_t i = 0; i < pad; ++i) front[c][i] = 2.0 * v[0] - v[pad - i];
    for (std::size_t i = 0; i < pad; ++i) back[c][i] = 2.0 * v[n - 1] - v[n - 2 - i];
    first[c] = pad ? front[c][0] : v[0];
    fwd_front.first[c] = front[c].data();
    fwd_x.first[c] = v.data();
    fwd_back.first[c] = back[c].data();
    bwd_back.first[c] = back[c].data() + (pad ? pad - 1 : 0);
    bwd_x.first[c] = v.data() + (n - 1);
  }
  pass_in_place<N>(f, first, {fwd_front, fwd_x, fwd_back});
  for (std::size_t c = 0; c < N; ++c) last[c] = pad ? back[c][pad - 1] : (*x[c])[n - 1];
  pass_in_place<N>(f, last, {bwd_back, bwd_x});
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

SosFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz) {
  if (order < 2 || order > 8 || order % 2 != 0)
    throw InputError("Butterworth filter: order must be even and in 2..8 (got " +
                     std::to_string(order) + ")");
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    throw InputError("Butterworth filter: sampling rate must be positive (got " +
                     num(sample_rate_hz) + " Hz)");
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate_hz))
    throw InputError("Butterworth filter: cut-off " + num(cutoff_hz) +
                     " Hz must lie in (0, sampling rate / 2 = " + num(0.5 * sample_rate_hz) +
                     " Hz)");
  // Analog prototype poles Wc exp(i theta_k) in the left half plane, pre-warped cut-off, and
  // the bilinear transform s = K (1 - z^-1) / (1 + z^-1), K = 2 fs, per conjugate pair.
  const double K = 2.0 * sample_rate_hz;
  const double Wc = K * std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  SosFilter f;
  for (int k = 1; k <= order / 2; ++k) {
    const double theta = std::numbers::pi * (2.0 * k + order - 1.0) / (2.0 * order);
    const double a = -2.0 * Wc * std::cos(theta);  // s^2 + a s + Wc^2
    const double d0 = K * K + a * K + Wc * Wc;
    Biquad s;
    s.b0 = Wc * Wc / d0;
    s.b1 = 2.0 * s.b0;
    s.b2 = s.b0;
    s.a1 = (2.0 * Wc * Wc - 2.0 * K * K) / d0;
    s.a2 = (K * K - a * K + Wc * Wc) / d0;
    f.sections.push_back(s);
  }
  return f;
}

std::complex<double> frequency_response(const SosFilter& f, double frequency_hz,
                                        double sample_rate_hz) {
  const std::complex<double> z1 =
      std::polar(1.0, -2.0 * std::numbers::pi * frequency_hz / sample_rate_hz);  // z^-1
  std::complex<double> h = 1.0;
  for (const Biquad& s : f.sections)
    h *= (s.b0 + z1 * (s.b1 + z1 * s.b2)) / (1.0 + z1 * (s.a1 + z1 * s.a2));
  return h;
}

std::vector<double> filter_forward(const SosFilter& f, const std::vector<double>& x) {
  std::vector<double> y = x;
  if (!y.empty()) pass_in_place<1>(f, {y[0]}, {{{y.data()}, y.size(), 1}});
  return y;
}

std::size_t default_pad_length(const SosFilter& f) {
  // Pole radius r of a section: sqrt(a2); a time constant is -1 / ln r samples.
  double tau = 0.0;
  for (const Biquad& s : f.sections) {
    const double r = std::sqrt(std::max(0.0, s.a2));
    if (r > 0.0 && r < 1.0) tau = std::max(tau, -1.0 / std::log(r));
  }
  const std::size_t scipy = 3 * (2 * f.sections.size() + 1);
  return std::max(scipy, static_cast<std::size_t>(std::ceil(12.0 * tau)));
}

std::vector<double> filtfilt(const SosFilter& f, const std::vector<double>& x,
                             std::size_t pad_length) {
  std::vector<double> y = x;
  filtfilt_in_place<1>(f, {&y}, pad_length);
  return y;
}

std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 3 || t.size() != n)
    throw InputError("differentiate: needs at least 3 samples and as many times as values");
  std::vector<double> d(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
    d[i] = (h1 * h1 * x[i + 1] - h2 * h2 * x[i - 1] + (h2 * h2 - h1 * h1) * x[i]) /
           (h1 * h2 * (h1 + h2));
  }
  {
    const double h1 = t[1] - t[0], h2 = t[2] - t[1];
    d[0] = -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * x[0] + (h1 + h2) / (h1 * h2) * x[1] -
           h1 / (h2 * (h1 + h2)) * x[2];
  }
  {
    const double h1 = t[n - 2] - t[n - 3], h2 = t[n - 1] - t[n - 2];
    d[n - 1] = h2 / (h1 * (h1 + h2)) * x[n - 3] - (h1 + h2) / (h1 * h2) * x[n - 2] +
               (2.0 * h2 + h1) / (h2 * (h1 + h2)) * x[n - 1];
  }
  return d;
}

std::string SignalOptions::validate() const {
  if (filter_order < 2 || filter_order > 8 || filter_order % 2 != 0)
    return "filter_order must be even and in 2..8 (got " + std::to_string(filter_order) + ")";
  if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz))
    return "cutoff_hz must be positive (got " + num(cutoff_hz) + ")";
  if (!(segment_fraction > 0.0 && segment_fraction < 1.0))
    return "segment_fraction must lie in (0, 1) (got " + num(segment_fraction) + ")";
  if (!(min_peak_speed > 0.0) || !std::isfinite(min_peak_speed))
    return "min_peak_speed must be positive (got " + num(min_peak_speed) + ")";
  if (!(still_factor >= 1.0) || !std::isfinite(still_factor))
    return "still_factor must be >= 1 (got " + num(still_factor) + ")";
  if (!(min_duration_s >= 0.0) || !std::isfinite(min_duration_s))
    return "min_duration_s must be >= 0 (got " + num(min_duration_s) + ")";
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
  for (std::size_t j = 0; j < 3; ++j) out.qd[j] = differentiate(t, out.q[j]);
  filtfilt_in_place<3>(f, {&out.qd[0], &out.qd[1], &out.qd[2]}, pad);
  for (std::size_t j = 0; j < 3; ++j) out.qdd[j] = differentiate(t, out.qd[j]);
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
  if (const std::string e = o.validate(); !e.empty()) throw InputError("signal options: " + e);
  const std::size_t n = speed.size();
  std::vector<MovementSegment> found;
  if (n < 3 || time.size() != n) return found;
  // The still-period level: the 25th percentile of speed (movements fill less than 3/4).
  std::vector<double> sorted = speed;
  auto q25 = sorted.begin() + static_cast<std::ptrdiff_t>(n / 4);
  std::nth_element(sorted.begin(), q25, sorted.end());
  const double threshold = std::max(o.min_peak_speed, o.still_factor * *q25);
  // Candidate peaks: local maxima above the threshold, highest first.
  std::vector<std::size_t> peaks;
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (speed[i] >= threshold && speed[i] >= speed[i - 1] && speed[i] > speed[i + 1])
      peaks.push_back(i);
  std::sort(peaks.begin(), peaks.end(), [&](std::size_t a, std::size_t b) {
    return speed[a] > speed[b] || (speed[a] == speed[b] && a < b);
  });
  std::vector<char> taken(n, 0);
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
