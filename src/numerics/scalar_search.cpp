#include "wristlab/numerics/scalar_search.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <sstream>

namespace wristlab {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative resolution of Brent's methods: sqrt(machine epsilon) for minimisation (a minimum is
// resolved from function values only to that order), 2 eps for roots.
const double kBrentMinRelative = std::sqrt(DBL_EPSILON);
constexpr double kBrentRootRelative = 2.0 * DBL_EPSILON;

double finite_or_inf(double v) { return std::isfinite(v) ? v : kInf; }

}  // namespace

std::string validate(const ScanOptions& o) {
  std::ostringstream os;
  if (o.scan_points < 3) os << "scan_points (" << o.scan_points << ") must be >= 3";
  else if (!(o.x_tolerance > 0.0) || !std::isfinite(o.x_tolerance))
    os << "x_tolerance (" << o.x_tolerance << ") must be positive";
  else if (o.max_iterations < 1) os << "max_iterations (" << o.max_iterations << ") must be >= 1";
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Brent's methods (R. P. Brent, Algorithms for Minimization without Derivatives, 1973)
// ---------------------------------------------------------------------------------------------

ScalarMinimum brent_minimize(const ScalarFunction& f, double a, double b, double x_tolerance,
                             int max_iterations) {
  const double c = 0.5 * (3.0 - std::sqrt(5.0));  // golden-section ratio
  ScalarMinimum r;
  if (!(a < b) || !std::isfinite(a) || !std::isfinite(b)) {
    r.summary.message = "brent_minimize: the interval is empty or not finite";
    return r;
  }
  double x = a + c * (b - a), w = x, v = x;
  double fx = finite_or_inf(f(x)), fw = fx, fv = fx;
  int evaluations = 1;
  double d = 0.0, e = 0.0;
  int it = 0;
  bool converged = false;
  for (; it < max_iterations; ++it) {
    const double m = 0.5 * (a + b);
    const double tol = kBrentMinRelative * std::abs(x) + x_tolerance / 3.0;
    const double t2 = 2.0 * tol;
    if (std::abs(x - m) <= t2 - 0.5 * (b - a)) {
      converged = true;
      break;
    }
    // Try a parabola through (v, w, x); fall back to a golden-section step.
    double p = 0.0, q = 0.0, rr = 0.0;
    if (std::abs(e) > tol) {
      rr = (x - w) * (fx - fv);
      q = (x - v) * (fx - fw);
      p = (x - v) * q - (x - w) * rr;
      q = 2.0 * (q - rr);
      if (q > 0.0) p = -p;
      else q = -q;
      rr = e;
      e = d;
    }
    if (std::isfinite(p) && std::isfinite(q) && std::abs(p) < std::abs(0.5 * q * rr) &&
        p > q * (a - x) && p < q * (b - x)) {
      d = p / q;
      const double u = x + d;
      if (u - a < t2 || b - u < t2) d = x < m ? tol : -tol;
    } else {
      e = (x < m ? b : a) - x;
      d = c * e;
    }
    const double u = x + (std::abs(d) >= tol ? d : (d > 0.0 ? tol : -tol));
    const double fu = finite_or_inf(f(u));
    ++evaluations;
    // Shrink the bracket and keep the three best points.
    if (fu <= fx) {
      if (u < x) b = x;
      else a = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
    } else {
      if (u < x) a = u;
      else b = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  r.x = x;
  r.value = fx;
  r.local_minima = 1;
  r.summary.iterations = it;
  r.summary.evaluations = evaluations;
  if (!std::isfinite(fx)) {
    r.summary.status = SolverStatus::kFailed;
    r.summary.message = "brent_minimize: the function is not finite near the minimum";
  } else if (converged) {
    r.summary.status = SolverStatus::kConverged;
    r.summary.message = "bracket below tolerance";
  } else {
    r.summary.status = SolverStatus::kMaxIterations;
    r.summary.message = "brent_minimize: " + std::to_string(max_iterations) + " iterations";
  }
  return r;
}

ScalarRoot brent_root(const ScalarFunction& f, double a, double b, double fa, double fb,
                      double x_tolerance, int max_iterations) {
  ScalarRoot r;
  if (!std::isfinite(fa) || !std::isfinite(fb) || (fa > 0.0) == (fb > 0.0)) {
    if (fa == 0.0 || fb == 0.0) {
      r.x = fa == 0.0 ? a : b;
      r.summary.status = SolverStatus::kConverged;
      r.summary.message = "root at an end of the bracket";
      return r;
    }
    r.summary.message = "brent_root: f(a) and f(b) do not bracket a root";
    return r;
  }
  double c = a, fc = fa, d = b - a, e = d;
  int it = 0, evaluations = 0;
  bool converged = false;
  for (; it < max_iterations; ++it) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a, fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the best estimate
      a = b, b = c, c = a;
      fa = fb, fb = fc, fc = fa;
    }
    const double tol = kBrentRootRelative * std::abs(b) + 0.5 * x_tolerance;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) {
      converged = true;
      break;
    }
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      // Secant or inverse quadratic interpolation.
      double p, q;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, rr = fb / fc;
        p = s * (2.0 * m * qq * (qq - rr) - (b - a) * (rr - 1.0));
        q = (qq - 1.0) * (rr - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      else p = -p;
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {  // bisection
      d = m;
      e = m;
    }
    a = b, fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = f(b);
    ++evaluations;
    if (!std::isfinite(fb)) {
      r.x = b;
      r.value = fb;
      r.summary.iterations = it + 1;
      r.summary.evaluations = evaluations;
      r.summary.message = "brent_root: the function is not finite inside the bracket";
      return r;
    }
  }
  r.x = b;
  r.value = fb;
  r.summary.iterations = it;
  r.summary.evaluations = evaluations;
  r.summary.status = converged ? SolverStatus::kConverged : SolverStatus::kMaxIterations;
  r.summary.message = converged ? "bracket below tolerance"
                                : "brent_root: " + std::to_string(max_iterations) + " iterations";
  return r;
}

// ---------------------------------------------------------------------------------------------
// Scans
// ---------------------------------------------------------------------------------------------

ScalarMinimum minimize_scalar_global(const ScalarFunction& f, double lo, double hi,
                                     const ScanOptions& o) {
  ScalarMinimum best;
  if (const std::string e = validate(o); !e.empty()) {
    best.summary.message = "minimize_scalar_global: " + e;
    return best;
  }
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    best.summary.message = "minimize_scalar_global: the interval is empty or not finite";
    return best;
  }
  // Dense scan.
  const int n = o.scan_points;
  std::vector<double> xs(static_cast<std::size_t>(n)), fs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    xs[i] = i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
    fs[i] = finite_or_inf(f(xs[i]));
  }
  int evaluations = n, iterations = 0;
  // Local minima of the scan (the first of a run of equal values), best first; refine each.
  std::vector<int> minima;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(fs[i])) continue;
    const bool left = i == 0 || fs[i] < fs[i - 1];
    const bool right = i == n - 1 || fs[i] <= fs[i + 1];
    if (left && right) minima.push_back(i);
  }
  if (minima.empty()) {
    best.summary.evaluations = evaluations;
    best.summary.message = "minimize_scalar_global: the function is not finite anywhere on the scan";
    return best;
  }
  constexpr std::size_t kMaxRefined = 16;  // enough for any smooth cost; bounds the work on noise
  std::sort(minima.begin(), minima.end(), [&](int a, int b) { return fs[a] < fs[b] || (fs[a] == fs[b] && a < b); });
  if (minima.size() > kMaxRefined) minima.resize(kMaxRefined);
  bool have = false;
  for (int i : minima) {
    const double a = xs[std::max(i - 1, 0)], b = xs[std::min(i + 1, n - 1)];
    ScalarMinimum m = brent_minimize(f, a, b, o.x_tolerance, o.max_iterations);
    evaluations += m.summary.evaluations;
    iterations += m.summary.iterations;
    if (m.summary.status == SolverStatus::kFailed || m.value > fs[i]) {
      // Keep the scanned point when the refinement did not improve on it.
      m.x = xs[i];
      m.value = fs[i];
    }
    if (!have || m.value < best.value) {
      best = m;
      have = true;
    }
  }
  best.local_minima = static_cast<int>(minima.size());
  best.summary.evaluations = evaluations;
  best.summary.iterations = iterations;
  return best;
}

ScalarRoots find_roots(const ScalarFunction& f, double lo, double hi, const ScanOptions& o) {
  ScalarRoots out;
  if (const std::string e = validate(o); !e.empty()) {
    out.summary.message = "find_roots: " + e;
    return out;
  }
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    out.summary.message = "find_roots: the interval is empty or not finite";
    return out;
  }
  const int n = o.scan_points;
  double x_prev = lo, f_prev = f(lo);
  int evaluations = 1, iterations = 0;
  bool all_converged = true;
  std::string failure;
  for (int i = 1; i < n; ++i) {
    const double x = i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
    const double fx = f(x);
    ++evaluations;
    if (std::isfinite(f_prev) && std::isfinite(fx)) {
      if (f_prev == 0.0) {
        out.roots.push_back(x_prev);
      } else if ((f_prev > 0.0) != (fx > 0.0) && fx != 0.0) {
        const ScalarRoot r = brent_root(f, x_prev, x, f_prev, fx, o.x_tolerance, o.max_iterations);
        evaluations += r.summary.evaluations;
        iterations += r.summary.iterations;
        if (r.summary.ok()) out.roots.push_back(r.x);
        else {
          all_converged = false;
          failure = r.summary.message;
        }
      }
    }
    x_prev = x;
    f_prev = fx;
  }
  if (std::isfinite(f_prev) && f_prev == 0.0) out.roots.push_back(x_prev);
  out.summary.evaluations = evaluations;
  out.summary.iterations = iterations;
  if (out.roots.empty()) {
    out.summary.status = SolverStatus::kFailed;
    out.summary.message = failure.empty() ? "find_roots: no sign change on the interval" : failure;
  } else if (!all_converged) {
    out.summary.status = SolverStatus::kMaxIterations;
    out.summary.message = failure;
  } else {
    out.summary.status = SolverStatus::kConverged;
    out.summary.message = std::to_string(out.roots.size()) + " root(s)";
  }
  return out;
}

}  // namespace wristlab
