#include "wristlab/numerics/sine_fit.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace wristlab {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Linear least squares for one frequency: coefficients (a, b[, d]) and the residual sum of squares.
struct LinearFit {
  double a = 0.0, b = 0.0, d = 0.0, ss_res = 0.0;
};

class Fitter {
 public:
  Fitter(const std::vector<double>& theta, const std::vector<double>& y, bool offset)
      : theta_(theta), y_(y), offset_(offset) {
    for (double v : y_) yy_ += v * v;
  }

  // `exact_residual`: sum the residuals explicitly; otherwise use the normal-equation identity
  // SS_res = y^T y - c^T A^T y (cheaper, accurate to ~1e-13 relative, enough to rank a scan).
  LinearFit solve(double frequency, bool exact_residual = false) {
    ++evaluations;
    // Normal equations from scalar sums (no allocation): columns sin(B theta), cos(B theta)[, 1].
    Sums m;
    for (std::size_t k = 0; k < theta_.size(); ++k) {
      const double x = frequency * theta_[k];
      m.add(std::sin(x), std::cos(x), y_[k]);
    }
    return solve_sums(m, frequency, exact_residual);
  }

  // The residual sums of squares of the grid B_j = b0 + j step, j < n (the normal-equation
  // identity, as solve()). sin and cos of B_j theta come from those of B_{j-1} theta by the
  // angle-addition rotation by step theta, which is exact in arithmetic; its round-off, about
  // 1e-16 a step, is reset by exact values every kExactEvery points, so the values differ from
  // solve()'s by ~1e-15 relative, far below the differences a scan ranks.
  std::vector<double> scan(double b0, double step, int n) {
    constexpr int kExactEvery = 16;
    const std::size_t m = theta_.size();
    std::vector<double> sn(m), cs(m), rs(m), rc(m), out(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < m; ++k) {
      rs[k] = std::sin(step * theta_[k]);
      rc[k] = std::cos(step * theta_[k]);
    }
    for (int j = 0; j < n; ++j) {
      ++evaluations;
      const double frequency = b0 + j * step;
      Sums s;
      if (j % kExactEvery == 0) {
        for (std::size_t k = 0; k < m; ++k) {
          const double x = frequency * theta_[k];
          sn[k] = std::sin(x);
          cs[k] = std::cos(x);
          s.add(sn[k], cs[k], y_[k]);
        }
      } else {
        for (std::size_t k = 0; k < m; ++k) {
          const double a = sn[k] * rc[k] + cs[k] * rs[k];
          const double b = cs[k] * rc[k] - sn[k] * rs[k];
          sn[k] = a;
          cs[k] = b;
          s.add(a, b, y_[k]);
        }
      }
      out[static_cast<std::size_t>(j)] = solve_sums(s, frequency, false).ss_res;
    }
    return out;
  }

  int evaluations = 0;

 private:
  struct Sums {
    double ss = 0.0, sc = 0.0, cc = 0.0, s1 = 0.0, c1 = 0.0, ys = 0.0, yc = 0.0, y1 = 0.0;
    void add(double sn, double cs, double y) {
      ss += sn * sn;
      sc += sn * cs;
      cc += cs * cs;
      s1 += sn;
      c1 += cs;
      ys += y * sn;
      yc += y * cs;
      y1 += y;
    }
  };

  LinearFit solve_sums(const Sums& m, double frequency, bool exact_residual) const {
    const double ss = m.ss, sc = m.sc, cc = m.cc, s1 = m.s1, c1 = m.c1, ys = m.ys, yc = m.yc, y1 = m.y1;
    LinearFit f;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    // At most three unknowns on well-scaled columns; full pivoting guards the near-collinear
    // case (sin(B theta) ~ 0 for tiny B theta).
    if (offset_) {
      Eigen::Matrix3d a;
      a << ss, sc, s1, sc, cc, c1, s1, c1, static_cast<double>(theta_.size());
      c = a.fullPivLu().solve(Eigen::Vector3d(ys, yc, y1));
    } else {
      Eigen::Matrix2d a;
      a << ss, sc, sc, cc;
      c.head<2>() = a.fullPivLu().solve(Eigen::Vector2d(ys, yc));
    }
    f.a = c[0];
    f.b = c[1];
    f.d = c[2];
    if (!exact_residual) {
      f.ss_res = std::max(0.0, yy_ - (c[0] * ys + c[1] * yc + c[2] * y1));
      return f;
    }
    for (std::size_t k = 0; k < theta_.size(); ++k) {
      const double x = frequency * theta_[k];
      const double r = y_[k] - (f.a * std::sin(x) + f.b * std::cos(x) + f.d);
      f.ss_res += r * r;
    }
    return f;
  }

  const std::vector<double>& theta_;
  const std::vector<double>& y_;
  bool offset_;
  double yy_ = 0.0;  // y^T y
};

}  // namespace

std::string SineFitOptions::validate() const {
  std::ostringstream os;
  if (!(min_frequency > 0.0 && std::isfinite(min_frequency)))
    os << "min_frequency_cycles_per_rev = " << min_frequency << " must be > 0";
  else if (!(max_frequency > min_frequency && std::isfinite(max_frequency)))
    os << "max_frequency_cycles_per_rev = " << max_frequency << " must be > min_frequency_cycles_per_rev = "
       << min_frequency;
  else if (scan_points < 3)
    os << "scan_points = " << scan_points << " must be >= 3";
  else if (!(frequency_tolerance > 0.0))
    os << "frequency_tolerance = " << frequency_tolerance << " must be > 0";
  return os.str();
}

const char* to_string(SineFitStatus s) {
  switch (s) {
    case SineFitStatus::kOk: return "ok";
    case SineFitStatus::kTooFewPoints: return "too_few_points";
    case SineFitStatus::kInvalidInput: return "invalid_input";
  }
  return "invalid_input";
}

double SineFit::operator()(double theta) const {
  return amplitude * std::sin(frequency * theta + phase) + offset;
}

SineFit fit_sine(const std::vector<double>& theta, const std::vector<double>& y,
                 const SineFitOptions& o) {
  SineFit out;
  // Check the input: sizes, finiteness, options, enough samples.
  if (const std::string problem = o.validate(); !problem.empty()) {
    out.status = SineFitStatus::kInvalidInput;
    out.message = "invalid options: " + problem;
    return out;
  }
  if (theta.size() != y.size()) {
    out.status = SineFitStatus::kInvalidInput;
    out.message = "theta has " + std::to_string(theta.size()) + " samples, y has " +
                  std::to_string(y.size());
    return out;
  }
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!std::isfinite(theta[k]) || !std::isfinite(y[k])) {
      out.status = SineFitStatus::kInvalidInput;
      out.message = "sample " + std::to_string(k) + " is not finite";
      return out;
    }
  }
  const std::size_t unknowns = o.fit_offset ? 4 : 3;  // A, B, C (, D)
  if (y.size() < unknowns + 1) {
    out.status = SineFitStatus::kTooFewPoints;
    out.message = std::to_string(y.size()) + " samples; the fit needs at least " +
                  std::to_string(unknowns + 1);
    return out;
  }

  Fitter fitter(theta, y, o.fit_offset);
  // Scan the frequency grid for the global minimum of the residual.
  const double step = (o.max_frequency - o.min_frequency) / (o.scan_points - 1);
  int best = 0;
  double best_ss = std::numeric_limits<double>::infinity();
  const std::vector<double> grid_ss = fitter.scan(o.min_frequency, step, o.scan_points);
  for (int k = 0; k < o.scan_points; ++k) {
    const double ss = grid_ss[static_cast<std::size_t>(k)];
    if (ss < best_ss) {
      best_ss = ss;
      best = k;
    }
  }
  // Refine by golden-section search on the bracket around the best grid point.
  double lo = o.min_frequency + std::max(best - 1, 0) * step;
  double hi = o.min_frequency + std::min(best + 1, o.scan_points - 1) * step;
  const double inv_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - inv_phi * (hi - lo), x2 = lo + inv_phi * (hi - lo);
  double f1 = fitter.solve(x1).ss_res, f2 = fitter.solve(x2).ss_res;
  while (hi - lo > o.frequency_tolerance) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - inv_phi * (hi - lo);
      f1 = fitter.solve(x1).ss_res;
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + inv_phi * (hi - lo);
      f2 = fitter.solve(x2).ss_res;
    }
  }
  // Keep the refined point only if it beats the grid (it always should, up to round-off).
  double frequency = 0.5 * (lo + hi);
  LinearFit f = fitter.solve(frequency, true);
  if (const LinearFit grid = fitter.solve(o.min_frequency + best * step, true);
      grid.ss_res < f.ss_res) {
    frequency = o.min_frequency + best * step;
    f = grid;
  }

  // Amplitude-phase form with A >= 0 and C in [0, 2 pi).
  out.frequency = frequency;
  out.amplitude = std::hypot(f.a, f.b);
  double c = std::atan2(f.b, f.a);
  if (c < 0.0) c += kTwoPi;
  if (c >= kTwoPi) c -= kTwoPi;
  out.phase = c;
  out.offset = f.d;
  const double n = static_cast<double>(y.size());
  out.rms_residual = std::sqrt(f.ss_res / n);
  double mean = 0.0;
  for (double v : y) mean += v / n;
  double ss_tot = 0.0;
  for (double v : y) ss_tot += (v - mean) * (v - mean);
  out.r_squared = ss_tot > 0.0 ? 1.0 - f.ss_res / ss_tot : 0.0;
  out.evaluations = fitter.evaluations;
  return out;
}

double peak_abs(const std::vector<double>& y) {
  double m = 0.0;
  for (double v : y) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace wristlab
