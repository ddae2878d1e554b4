#pragma once
/// \file numerics/resample.hpp
/// Resampling of a signal sampled at irregular times onto a uniform grid, for recordings
/// written at an integrator's steps (OpenSim's CMC, RRA and forward-dynamics outputs) before
/// the filters of numerics/signal.hpp, which assume one sampling rate.

#include <vector>

namespace wristlab {

/// The uniform grid t0, t0 + 1/rate_hz, ... up to t_end (t_end itself when it falls on the grid
/// within 1e-9 of a step). Throws InputError for rate_hz <= 0 or t_end < t0.
std::vector<double> uniform_grid(double t0, double t_end, double rate_hz);

/// The natural cubic spline through (t[i], x[i]) evaluated at `at` (each within [t.front(),
/// t.back()]): C2, exact for straight lines, error O(h^4) inside for a smooth signal (O(h^2)
/// within a few steps of the ends, where the spline's second derivative is 0). t strictly
/// increasing, at least 3 samples; throws InputError otherwise or for a point outside t.
std::vector<double> natural_cubic_spline(const std::vector<double>& t, const std::vector<double>& x,
                                         const std::vector<double>& at);

}  // namespace wristlab
