#include "wristlab/numerics/scalar_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wristlab {
namespace {

// Brent resolves a minimum from function values to about sqrt(eps) relative in x.
constexpr double kMinimumTolerance = 1e-7;
// Roots are resolved to the requested x tolerance (1e-12) plus a few ulps.
constexpr double kRootTolerance = 1e-11;

TEST(BrentMinimize, FindsTheMinimumOfAParabola) {
  int calls = 0;
  const auto f = [&](double x) {
    ++calls;
    return (x - 0.3) * (x - 0.3) + 2.0;
  };
  const ScalarMinimum m = brent_minimize(f, -1.0, 2.0, 1e-12, 100);
  EXPECT_TRUE(m.summary.ok()) << m.summary.message;
  EXPECT_NEAR(m.x, 0.3, kMinimumTolerance);
  EXPECT_NEAR(m.value, 2.0, 1e-14);
  EXPECT_EQ(m.summary.evaluations, calls);
}

TEST(MinimizeScalarGlobal, PicksTheLowerOfTwoWells) {
  // (x^2 - 1)^2 + 0.2 x: wells near -1 (lower) and +1. The exact minimiser solves
  // 4 x (x^2 - 1) + 0.2 = 0; Newton from -1 gives it independently.
  const auto f = [](double x) { return (x * x - 1.0) * (x * x - 1.0) + 0.2 * x; };
  double xs = -1.0;
  for (int i = 0; i < 50; ++i) xs -= (4 * xs * (xs * xs - 1) + 0.2) / (12 * xs * xs - 4);
  const ScalarMinimum m = minimize_scalar_global(f, -2.0, 2.0);
  EXPECT_TRUE(m.summary.ok()) << m.summary.message;
  EXPECT_EQ(m.local_minima, 2);
  EXPECT_NEAR(m.x, xs, kMinimumTolerance);
}

TEST(MinimizeScalarGlobal, HandlesAMinimumAtTheEndAndUndefinedRegions) {
  // Undefined (NaN) left of -0.5; decreasing towards the right end.
  const auto f = [](double x) { return x < -0.5 ? std::nan("") : -x; };
  const ScalarMinimum m = minimize_scalar_global(f, -1.0, 1.0);
  EXPECT_NEAR(m.x, 1.0, kMinimumTolerance);
  const ScalarMinimum none = minimize_scalar_global([](double) { return std::nan(""); }, 0, 1);
  EXPECT_EQ(none.summary.status, SolverStatus::kFailed);
  EXPECT_NE(none.summary.message.find("not finite"), std::string::npos);
}

TEST(MinimizeScalarGlobal, RefusesBadOptions) {
  ScanOptions o;
  o.scan_points = 2;
  const ScalarMinimum m = minimize_scalar_global([](double x) { return x * x; }, -1, 1, o);
  EXPECT_EQ(m.summary.status, SolverStatus::kFailed);
  EXPECT_NE(m.summary.message.find("scan_points (2)"), std::string::npos);
}

TEST(FindRoots, FindsEveryRootOfTheCosine) {
  const ScalarRoots r = find_roots([](double x) { return std::cos(x); }, 0.0, 10.0);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  ASSERT_EQ(r.roots.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.roots[k], (k + 0.5) * std::numbers::pi, kRootTolerance);
}

TEST(FindRoots, ReportsNoSignChange) {
  const ScalarRoots r = find_roots([](double x) { return 1.0 + x * x; }, -1.0, 1.0);
  EXPECT_EQ(r.summary.status, SolverStatus::kFailed);
  EXPECT_TRUE(r.roots.empty());
}

}  // namespace
}  // namespace wristlab
