#include "wristlab/numerics/signal.hpp"

#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <numbers>

#include "wristlab/common/error.hpp"
#include "wristlab/common/text.hpp"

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

// pass_in_place() with every section in one sweep over the samples: each sample goes through
// the S sections in turn (the same operations in the same order as section after section, so
// the same numbers), which reads and writes the signal once instead of S times and lets the
// sections' recursions overlap.
template <std::size_t N, std::size_t S>
void pass_fused(const SosFilter& f, std::array<double, N> u0, std::initializer_list<Stretch<N>> stretches) {
  std::array<Biquad, S> sec;
  std::array<std::array<double, N>, S> z1, z2;
  for (std::size_t k = 0; k < S; ++k) {
    sec[k] = f.sections[k];
    const double g = dc_gain(sec[k]);
    for (std::size_t c = 0; c < N; ++c) {
      z2[k][c] = (sec[k].b2 - sec[k].a2 * g) * u0[c];
      z1[k][c] = (sec[k].b1 - sec[k].a1 * g) * u0[c] + z2[k][c];
    }
    for (std::size_t c = 0; c < N; ++c) u0[c] *= g;
  }
  for (const Stretch<N>& st : stretches) {
    std::array<double*, N> ptr = st.first;
    for (std::size_t i = 0; i < st.n; ++i) {
      for (std::size_t c = 0; c < N; ++c) {
        double v = *ptr[c];
        for (std::size_t k = 0; k < S; ++k) {
          const double y = sec[k].b0 * v + z1[k][c];
          z1[k][c] = sec[k].b1 * v - sec[k].a1 * y + z2[k][c];
          z2[k][c] = sec[k].b2 * v - sec[k].a2 * y;
          v = y;
        }
        *ptr[c] = v;
        ptr[c] += st.step;
      }
    }
  }
}

// The cascade over the stretches: fused for the section counts of Butterworth filters of order
// 2 to 8, section by section otherwise.
template <std::size_t N>
void pass(const SosFilter& f, std::array<double, N> u0, std::initializer_list<Stretch<N>> stretches) {
  switch (f.sections.size()) {
    case 1: return pass_fused<N, 1>(f, u0, stretches);
    case 2: return pass_fused<N, 2>(f, u0, stretches);
    case 3: return pass_fused<N, 3>(f, u0, stretches);
    case 4: return pass_fused<N, 4>(f, u0, stretches);
    default: return pass_in_place<N>(f, u0, stretches);
  }
}

}  // namespace

// Only the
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
  pass<N>(f, first, {fwd_front, fwd_x, fwd_back});
  for (std::size_t c = 0; c < N; ++c) last[c] = pad ? back[c][pad - 1] : (*x[c])[n - 1];
  pass<N>(f, last, {bwd_back, bwd_x});
}

template void filtfilt_in_place<1>(const SosFilter&, const std::array<std::vector<double>*, 1>&,
                                   std::size_t);
template void filtfilt_in_place<3>(const SosFilter&, const std::array<std::vector<double>*, 3>&,
                                   std::size_t);

SosFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz) {
  if (order < 2 || order > 8 || order % 2 != 0)
    throw InputError("Butterworth filter: order must be even and in 2..8 (got " +
                     std::to_string(order) + ")");
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    throw InputError("Butterworth filter: sampling rate must be positive (got " +
                     message_number(sample_rate_hz) + " Hz)");
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate_hz))
    throw InputError("Butterworth filter: cut-off " + message_number(cutoff_hz) +
                     " Hz must lie in (0, sampling rate / 2 = " + message_number(0.5 * sample_rate_hz) +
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
  if (!y.empty()) pass<1>(f, {y[0]}, {{{y.data()}, y.size(), 1}});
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

void differentiate3(const std::vector<double>& t, const std::array<std::vector<double>, 3>& x,
                    std::array<std::vector<double>, 3>& out) {
  const std::size_t n = t.size();
  if (n < 3 || x[0].size() != n || x[1].size() != n || x[2].size() != n)
    throw InputError("differentiate: needs at least 3 samples and as many times as values");
  for (std::vector<double>& d : out) d.resize(n);
  double* d0 = out[0].data();
  double* d1 = out[1].data();
  double* d2 = out[2].data();
  const double* x0 = x[0].data();
  const double* x1 = x[1].data();
  const double* x2 = x[2].data();
  // differentiate()'s expressions, term for term, so that the numbers are the same.
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
    const double a = h1 * h1, b = h2 * h2, m = h2 * h2 - h1 * h1, den = h1 * h2 * (h1 + h2);
    d0[i] = (a * x0[i + 1] - b * x0[i - 1] + m * x0[i]) / den;
    d1[i] = (a * x1[i + 1] - b * x1[i - 1] + m * x1[i]) / den;
    d2[i] = (a * x2[i + 1] - b * x2[i - 1] + m * x2[i]) / den;
  }
  for (int c = 0; c < 3; ++c) {
    const std::vector<double>& v = x[c];
    std::vector<double>& d = out[c];
    {
      const double h1 = t[1] - t[0], h2 = t[2] - t[1];
      d[0] = -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * v[0] + (h1 + h2) / (h1 * h2) * v[1] -
             h1 / (h2 * (h1 + h2)) * v[2];
    }
    {
      const double h1 = t[n - 2] - t[n - 3], h2 = t[n - 1] - t[n - 2];
      d[n - 1] = h2 / (h1 * (h1 + h2)) * v[n - 3] - (h1 + h2) / (h1 * h2) * v[n - 2] +
                 (2.0 * h2 + h1) / (h2 * (h1 + h2)) * v[n - 1];
    }
  }
}

}  // namespace wristlab
