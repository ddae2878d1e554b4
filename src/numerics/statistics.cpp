#include "wristlab/numerics/statistics.hpp"

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace wristlab {

Descriptive describe(const std::vector<double>& x) {
  Descriptive d;
  d.n = x.size();
  if (d.n == 0) return d;
  double sum = 0.0;
  for (double v : x) sum += v;
  d.mean = sum / static_cast<double>(d.n);
  d.ci95_low = d.ci95_high = d.mean;
  if (d.n < 2) return d;
  double ss = 0.0;
  for (double v : x) ss += (v - d.mean) * (v - d.mean);
  d.sd = std::sqrt(ss / static_cast<double>(d.n - 1));
  d.se = d.sd / std::sqrt(static_cast<double>(d.n));
  const double h = student_t_975(static_cast<double>(d.n - 1)) * d.se;
  d.ci95_low = d.mean - h;
  d.ci95_high = d.mean + h;
  return d;
}

double student_t_975(double dof) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), 0.975);
}

double f_upper_tail(double f, double d1, double d2) {
  if (!(f > 0.0)) return 1.0;
  if (std::isinf(f)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(d1, d2), f));
}

MixedAnovaResult mixed_two_way_anova(const std::vector<std::vector<std::vector<double>>>& cells) {
  MixedAnovaResult r;
  const std::size_t a = cells.size();
  const std::size_t b = a ? cells[0].size() : 0;
  if (a < 2 || b < 2) {
    r.message = "needs at least 2 levels of each factor";
    return r;
  }
  // Cell means and the harmonic-mean cell size.
  std::vector<std::vector<double>> m(a, std::vector<double>(b, 0.0));
  double inv_n = 0.0, ss_error = 0.0, df_error = 0.0;
  for (std::size_t i = 0; i < a; ++i) {
    if (cells[i].size() != b) {
      r.message = "every level of the fixed factor needs the same random levels";
      return r;
    }
    for (std::size_t j = 0; j < b; ++j) {
      const auto& c = cells[i][j];
      if (c.empty()) {
        r.message = "cell (" + std::to_string(i) + ", " + std::to_string(j) + ") is empty";
        return r;
      }
      double s = 0.0;
      for (double v : c) s += v;
      m[i][j] = s / static_cast<double>(c.size());
      for (double v : c) ss_error += (v - m[i][j]) * (v - m[i][j]);
      df_error += static_cast<double>(c.size()) - 1.0;
      inv_n += 1.0 / static_cast<double>(c.size());
    }
  }
  if (df_error < 1.0) {
    r.message = "no replication: the error term has no degrees of freedom";
    return r;
  }
  const double nh = static_cast<double>(a * b) / inv_n;
  std::vector<double> row(a, 0.0), col(b, 0.0);
  double grand = 0.0;
  for (std::size_t i = 0; i < a; ++i)
    for (std::size_t j = 0; j < b; ++j) {
      row[i] += m[i][j] / static_cast<double>(b);
      col[j] += m[i][j] / static_cast<double>(a);
      grand += m[i][j] / static_cast<double>(a * b);
    }
  double ss_a = 0.0, ss_b = 0.0, ss_ab = 0.0;
  for (std::size_t i = 0; i < a; ++i) ss_a += (row[i] - grand) * (row[i] - grand);
  for (std::size_t j = 0; j < b; ++j) ss_b += (col[j] - grand) * (col[j] - grand);
  for (std::size_t i = 0; i < a; ++i)
    for (std::size_t j = 0; j < b; ++j) {
      const double e = m[i][j] - row[i] - col[j] + grand;
      ss_ab += e * e;
    }
  const double da = static_cast<double>(a), db = static_cast<double>(b);
  r.fixed = {nh * db * ss_a, da - 1.0, 0, 0, 1};
  r.random = {nh * da * ss_b, db - 1.0, 0, 0, 1};
  r.interaction = {nh * ss_ab, (da - 1.0) * (db - 1.0), 0, 0, 1};
  r.error = {ss_error, df_error, ss_error / df_error, 0, 1};
  for (AnovaEffect* e : {&r.fixed, &r.random, &r.interaction}) e->ms = e->ss / e->df;
  auto test = [](AnovaEffect& e, const AnovaEffect& against) {
    e.F = against.ms > 0.0 ? e.ms / against.ms : (e.ms > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    e.p = f_upper_tail(e.F, e.df, against.df);
  };
  test(r.fixed, r.interaction);
  test(r.random, r.error);
  test(r.interaction, r.error);
  r.ok = true;
  return r;
}

}  // namespace wristlab
