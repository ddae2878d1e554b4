#pragma once
/// \file numerics/signal.hpp
/// Digital signal processing of sampled signals: Butterworth low-pass design, zero-phase
/// (forward-backward) filtering and differentiation, the methods of Section 2.2.1. The chain
/// that applies them to recorded joint angles is recordings/joint_signals.hpp.

#include <array>
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace wristlab {

/// One second-order section (biquad) of a digital filter:
/// H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

/// A digital filter as a cascade of second-order sections (numerically robust form).
struct SosFilter {
  std::vector<Biquad> sections;
};

/// Digital Butterworth low-pass of even `order` (2, 4, 6, 8) with -3 dB at `cutoff_hz` for one
/// pass, by the bilinear transform with pre-warping, for a sampling rate `sample_rate_hz`.
/// Requires 0 < cutoff_hz < sample_rate_hz / 2; throws InputError otherwise.
SosFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz);

/// Complex frequency response of one pass of the filter at `frequency_hz`.
std::complex<double> frequency_response(const SosFilter& filter, double frequency_hz,
                                        double sample_rate_hz);

/// One causal pass of the filter over x (direct form II transposed), starting from the steady
/// state of a constant input x[0] (so a constant signal passes unchanged).
std::vector<double> filter_forward(const SosFilter& filter, const std::vector<double>& x);

/// Zero-phase filtering: forward pass, then backward pass (gain |H|^2, phase 0). The signal is
/// extended at both ends by odd reflection about its end values (pad_length samples, clipped to
/// size - 1) and each pass starts from the steady state of its first value, which keeps
/// constant and linear trends undistorted at the edges. Requires x.size() >= 2.
std::vector<double> filtfilt(const SosFilter& filter, const std::vector<double>& x,
                             std::size_t pad_length);

/// filtfilt() of N channels of equal length in place, their recursions interleaved (each
/// channel's result is exactly filtfilt() of it alone). Defined for N = 1 and N = 3.
template <std::size_t N>
void filtfilt_in_place(const SosFilter& filter, const std::array<std::vector<double>*, N>& channels,
                       std::size_t pad_length);

/// Default pad length for filtfilt: twelve time constants of the slowest pole (the start-up
/// transient of a sloped signal decays by e^-12 inside the padding), at least
/// 3 (2 sections + 1) samples as SciPy's sosfiltfilt.
std::size_t default_pad_length(const SosFilter& filter);

/// Derivative of samples x(t) with respect to t: second-order central differences for
/// non-uniform spacing inside, second-order one-sided differences at both ends (as
/// numpy.gradient with edge_order=2). Requires at least 3 samples and increasing t.
std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& x);

/// differentiate() of three channels sampled at the same times, into `out` (resized): the
/// spacing is worked out once per sample for all three, each result is exactly differentiate()
/// of its channel.
void differentiate3(const std::vector<double>& t, const std::array<std::vector<double>, 3>& x,
                    std::array<std::vector<double>, 3>& out);

}  // namespace wristlab
