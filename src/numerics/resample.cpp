#include "wristlab/numerics/resample.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wristlab/common/error.hpp"

namespace wristlab {

std::vector<double> uniform_grid(double t0, double t_end, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw InputError("resampling: the rate must be > 0 Hz");
  if (!(t_end >= t0)) throw InputError("resampling: the end time is before the start");
  // Points k / rate_hz from t0, each computed from k (no accumulated rounding).
  const auto count = static_cast<std::size_t>(std::floor((t_end - t0) * rate_hz + 1e-9)) + 1;
  std::vector<double> grid(count);
  for (std::size_t k = 0; k < count; ++k) grid[k] = t0 + static_cast<double>(k) / rate_hz;
  return grid;
}

std::vector<double> natural_cubic_spline(const std::vector<double>& t, const std::vector<double>& x,
                                         const std::vector<double>& at) {
  const std::size_t n = t.size();
  if (n < 3 || x.size() != n) throw InputError("spline: needs at least 3 samples and as many times as values");
  for (std::size_t i = 1; i < n; ++i)
    if (!(t[i] > t[i - 1])) throw InputError("spline: times must increase strictly");
  // Second derivatives m[i] (m[0] = m[n-1] = 0) from the tridiagonal system of C2 continuity,
  // solved by the Thomas algorithm (diagonally dominant: stable without pivoting).
  std::vector<double> m(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double rhs = 6.0 * ((x[i + 1] - x[i]) / h1 - (x[i] - x[i - 1]) / h0);
    const double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / diag;
    d[i] = (rhs - h0 * d[i - 1]) / diag;
  }
  for (std::size_t i = n - 2; i >= 1; --i) m[i] = d[i] - c[i] * m[i + 1];
  std::vector<double> out(at.size());
  for (std::size_t k = 0; k < at.size(); ++k) {
    const double s = at[k];
    if (!(s >= t.front() && s <= t.back()))
      throw InputError("spline: time " + std::to_string(s) + " is outside the samples");
    // The interval [t[i], t[i+1]] holding s.
    std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin());
    i = std::min(i == 0 ? 0 : i - 1, n - 2);
    const double h = t[i + 1] - t[i], a = (t[i + 1] - s) / h, b = (s - t[i]) / h;
    out[k] = a * x[i] + b * x[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0;
  }
  return out;
}

}  // namespace wristlab
