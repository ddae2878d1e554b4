#include "wristlab/numerics/resample.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

// Irregular times: steps of 1 to 4 ms, as an integrator's.
std::vector<double> irregular_times(double end, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(1e-3, 4e-3);
  std::vector<double> t{0.0};
  while (t.back() < end) t.push_back(t.back() + step(rng));
  return t;
}

TEST(Resample, UniformGridCountsFromTheStart) {
  const auto g = uniform_grid(0.25, 1.25, 200.0);
  ASSERT_EQ(g.size(), 201u);  // both ends on the grid
  EXPECT_EQ(g[0], 0.25);
  EXPECT_DOUBLE_EQ(g[200], 1.25);
  EXPECT_EQ(uniform_grid(0.0, 0.0999, 10.0).size(), 1u);
  EXPECT_THROW(uniform_grid(0.0, 1.0, 0.0), InputError);
  EXPECT_THROW(uniform_grid(1.0, 0.0, 10.0), InputError);
}

TEST(Resample, SplineIsExactForStraightLinesAndInterpolatesItsKnots) {
  const auto t = irregular_times(0.3, 1);
  std::vector<double> x;
  for (double s : t) x.push_back(2.0 - 3.0 * s);
  const auto at = uniform_grid(0.0, t.back(), 1000.0);
  const auto y = natural_cubic_spline(t, x, at);
  // A line has zero second derivative, the natural end condition: exact up to rounding.
  for (std::size_t k = 0; k < at.size(); ++k) EXPECT_NEAR(y[k], 2.0 - 3.0 * at[k], 1e-14);
  const auto knots = natural_cubic_spline(t, x, t);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(knots[i], x[i], 1e-14);
}

TEST(Resample, SplineOfASmoothSignalConvergesAtFourthOrderInside) {
  // sin(6 pi t) at irregular steps of 1-4 ms and at the same steps halved: inside [0.2, 0.8] s
  // (away from the natural ends) the error falls by 2^4 = 16.
  const auto worst_error = [](double shrink) {
    std::vector<double> t;
    for (double s : irregular_times(1.0 * shrink, 7)) t.push_back(s / shrink);
    std::vector<double> x;
    for (double s : t) x.push_back(std::sin(6 * std::numbers::pi * s));
    std::vector<double> inside;
    for (int k = 200; k <= 800; ++k) inside.push_back(1e-3 * k);
    const auto y = natural_cubic_spline(t, x, inside);
    double worst = 0.0;
    for (std::size_t k = 0; k < inside.size(); ++k) worst = std::max(worst, std::abs(y[k] - std::sin(6 * std::numbers::pi * inside[k])));
    return worst;
  };
  const double coarse = worst_error(1.0), fine = worst_error(2.0);
  // The interpolation bound 5/384 h^4 max|d4x/dt4| = 5/384 (4 ms)^4 (6 pi)^4 = 4.2e-7.
  EXPECT_LT(coarse, 4.2e-7);
  EXPECT_GT(coarse / fine, 10.0);  // fourth order: 16, less where the worst interval moves
  EXPECT_LT(coarse / fine, 25.0);
}

TEST(Resample, SplineRefusesBadInput) {
  EXPECT_THROW(natural_cubic_spline({0, 1}, {0, 1}, {0.5}), InputError);
  EXPECT_THROW(natural_cubic_spline({0, 1, 1}, {0, 1, 2}, {0.5}), InputError);
  EXPECT_THROW(natural_cubic_spline({0, 1, 2}, {0, 1, 2}, {2.5}), InputError);
}

}  // namespace
}  // namespace wristlab
