#include "wristlab/numerics/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wristlab {
namespace {

// Printed statistical tables give 4-5 significant digits.
constexpr double kTableTol = 5e-4;
// Closed-form cases: only rounding.
constexpr double kExactTol = 1e-10;

TEST(Describe, MeanSdAndConfidenceIntervalOfOneToFive) {
  const Descriptive d = describe({1, 2, 3, 4, 5});
  EXPECT_NEAR(d.mean, 3.0, kExactTol);
  EXPECT_NEAR(d.sd, std::sqrt(2.5), kExactTol);
  // t(0.975, 4) = 2.7764 (tables).
  EXPECT_NEAR(d.ci95_high - d.mean, 2.7764 * std::sqrt(2.5 / 5.0), kTableTol);
}

TEST(Distributions, StudentAndFisherMatchTables) {
  EXPECT_NEAR(student_t_975(9), 2.2622, kTableTol);
  EXPECT_NEAR(student_t_975(1e9), 1.9600, kTableTol);
  EXPECT_NEAR(f_upper_tail(5.117, 1, 9), 0.05, kTableTol);  // F(0.95; 1, 9) = 5.117
  EXPECT_NEAR(f_upper_tail(3.48, 4, 10), 0.05, 1e-3);       // F(0.95; 4, 10) = 3.48
}

// 2 x 2 cells of 2 values, worked by hand: cell means 2, 6 / 3, 11; SS_A = 18, SS_B = 72,
// SS_AB = 8, SS_E = 8; F_A = 18 / 8 on (1, 1) df, whose tail is that of a Cauchy variable:
// P(F > 2.25) = 1 - (2/pi) atan(1.5).
TEST(MixedAnova, HandWorkedTwoByTwoExample) {
  const MixedAnovaResult r = mixed_two_way_anova({{{1, 3}, {5, 7}}, {{2, 4}, {10, 12}}});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.fixed.ss, 18.0, kExactTol);
  EXPECT_NEAR(r.random.ss, 72.0, kExactTol);
  EXPECT_NEAR(r.interaction.ss, 8.0, kExactTol);
  EXPECT_NEAR(r.error.ss, 8.0, kExactTol);
  EXPECT_NEAR(r.fixed.F, 2.25, kExactTol);
  EXPECT_NEAR(r.random.F, 36.0, kExactTol);
  EXPECT_NEAR(r.interaction.F, 4.0, kExactTol);
  EXPECT_NEAR(r.fixed.p, 1.0 - 2.0 / std::numbers::pi * std::atan(1.5), 1e-9);
}

TEST(MixedAnova, BalancedSumsOfSquaresAddUpToTotal) {
  std::vector<std::vector<std::vector<double>>> cells(3, std::vector<std::vector<double>>(4));
  double sum = 0.0;
  std::vector<double> all;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 5; ++k) {
        const double v = std::sin(1.3 * i + 0.7 * j * j + 2.1 * k) + i;
        cells[i][j].push_back(v);
        all.push_back(v);
        sum += v;
      }
  double ss_total = 0.0;
  for (double v : all) ss_total += (v - sum / all.size()) * (v - sum / all.size());
  const MixedAnovaResult r = mixed_two_way_anova(cells);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.fixed.ss + r.random.ss + r.interaction.ss + r.error.ss, ss_total, 1e-9);
  EXPECT_EQ(r.error.df, 3 * 4 * 4);
}

TEST(MixedAnova, EmptyCellIsReportedNotComputed) {
  const MixedAnovaResult r = mixed_two_way_anova({{{1, 2}, {}}, {{2, 3}, {4, 5}}});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("empty"), std::string::npos);
}

}  // namespace
}  // namespace wristlab
