#pragma once
/// \file numerics/statistics.hpp
/// Descriptive statistics and the two-way mixed-model ANOVA of Section 2.2.3 (impedance element
/// fixed, subject random). Distributions are Boost.Math's.

#include <cstddef>
#include <string>
#include <vector>

namespace wristlab {

/// Mean, sample standard deviation and the 95 % confidence interval of the mean
/// (Student's t with n - 1 degrees of freedom).
struct Descriptive {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;         ///< sample SD (n - 1); 0 for n < 2
  double se = 0.0;         ///< standard error of the mean, sd / sqrt(n)
  double ci95_low = 0.0;   ///< mean - t(0.975, n-1) se; equals mean for n < 2
  double ci95_high = 0.0;  ///< mean + t(0.975, n-1) se
};
/// Descriptive statistics of x (all zero for an empty x).
Descriptive describe(const std::vector<double>& x);

/// Two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom (>= 1).
double student_t_975(double dof);
/// Upper-tail probability P(F > f) of the F distribution with (d1, d2) degrees of freedom.
double f_upper_tail(double f, double d1, double d2);

/// One effect of an ANOVA table.
struct AnovaEffect {
  double ss = 0.0, df = 0.0, ms = 0.0;
  double F = 0.0;  ///< ms / ms of its error term
  double p = 1.0;  ///< P(F_{df, df_error} > F)
};

/// Two-way ANOVA, factor A fixed (a levels), factor B random (b levels), with replication:
/// A is tested against the A x B interaction, B and A x B against the within-cell error
/// (the mixed model of Section 2.2.3). Unbalanced cells are handled by the unweighted-means
/// method (cell means with the harmonic-mean cell size), exact for balanced data.
struct MixedAnovaResult {
  AnovaEffect fixed;        ///< factor A (impedance element), tested against interaction
  AnovaEffect random;       ///< factor B (subject), tested against error
  AnovaEffect interaction;  ///< A x B, tested against error
  AnovaEffect error;        ///< within cells (F, p unused)
  std::string message;      ///< empty when every cell had data; otherwise what was missing
  bool ok = false;          ///< whether the table could be computed (a, b >= 2, all cells)
};

/// cells[i][j] holds the observations of level i of the fixed factor and level j of the
/// random factor. Every cell needs at least one value; the error term needs some cell with two.
MixedAnovaResult mixed_two_way_anova(const std::vector<std::vector<std::vector<double>>>& cells);

}  // namespace wristlab
