#pragma once
/// \file numerics/sine_fit.hpp
/// Least-squares sine fits of a curve against target angle (Sections 3.2.1 and 3.3):
///
///     y(theta) = A sin(B theta + C) (+ D)
///
/// theta the target angle [rad], B the frequency [cycles per revolution], A >= 0 in the units
/// of y, C the phase in [0, 2 pi), D an optional offset. For a fixed B the model is linear in
/// (a, b, d) of a sin(B theta) + b cos(B theta) + d, with A = hypot(a, b), C = atan2(b, a); the
/// fit scans B on a grid (the residual has a local minimum about every 1/span cycles/rev, so a
/// local search alone is not enough) and refines the best grid point by golden-section search.

#include <string>
#include <vector>

#include "wristlab/common/options.hpp"

namespace wristlab {

/// Options of fit_sine(), the [fit] table of every study (docs/options.md).
struct SineFitOptions {
  bool fit_offset = false;       ///< also fit the offset D (otherwise D = 0)
  double min_frequency = 0.25;   ///< lowest B scanned [cycles/rev], > 0
  double max_frequency = 4.0;    ///< highest B scanned [cycles/rev], > min_frequency
  int scan_points = 376;         ///< grid points over [min, max] (0.01 cycles/rev apart), >= 3
  double frequency_tolerance = 1e-9;  ///< refinement stops when the bracket is this narrow [cycles/rev]

  template <class Fields>
  void fields(Fields& f) {
    f("offset", fit_offset, "also fit the offset D (otherwise D = 0)");
    f("min_frequency_cycles_per_rev", min_frequency, Range{1e-6, 100.0}, "cycles/rev", "lowest frequency B scanned");
    f("max_frequency_cycles_per_rev", max_frequency, Range{1e-6, 100.0}, "cycles/rev",
      "highest frequency B scanned, above the lowest");
    f("scan_points", scan_points, Range{3, 1000000}, "", "grid points of the frequency scan (376: 0.01 cycles/rev apart)");
    f("frequency_tolerance", frequency_tolerance, Range{1e-15, 1.0}, "cycles/rev",
      "the golden-section refinement stops at a bracket this narrow");
  }

  /// Empty when valid, otherwise a message naming the option, its value and the rule.
  std::string validate() const;
};

/// Whether a fit could be made.
enum class SineFitStatus {
  kOk,            ///< fitted
  kTooFewPoints,  ///< fewer samples than parameters + 1
  kInvalidInput,  ///< non-finite samples, mismatched sizes or invalid options; see message
};
/// "ok", "too_few_points", "invalid_input".
const char* to_string(SineFitStatus s);

/// A fitted sinusoid and how well it fits.
struct SineFit {
  double amplitude = 0.0;   ///< A >= 0 [units of y]
  double frequency = 0.0;   ///< B [cycles/rev]
  double phase = 0.0;       ///< C in [0, 2 pi) [rad]
  double offset = 0.0;      ///< D [units of y]; 0 unless SineFitOptions::fit_offset
  double rms_residual = 0.0;  ///< sqrt(mean squared residual) [units of y]
  /// 1 - SS_res / SS_tot with SS_tot about the mean of y; 0 when y is constant. Without an
  /// offset it can be negative (a sinusoid about 0 explains less than the mean).
  double r_squared = 0.0;
  SineFitStatus status = SineFitStatus::kOk;
  std::string message;      ///< why the status is not ok
  int evaluations = 0;      ///< linear least-squares solves (grid + refinement)

  bool ok() const { return status == SineFitStatus::kOk; }
  /// The fitted curve at theta [rad].
  double operator()(double theta) const;
};

/// Least-squares fit of y(theta) (theta [rad]); see the file comment. Ties on the grid go to the
/// lowest frequency.
SineFit fit_sine(const std::vector<double>& theta, const std::vector<double>& y,
                 const SineFitOptions& options = {});

/// Peak absolute value max |y| (Section 3.2.3's "amplitude"); 0 for an empty vector.
double peak_abs(const std::vector<double>& y);

}  // namespace wristlab
