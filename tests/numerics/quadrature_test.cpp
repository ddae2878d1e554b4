#include "wristlab/numerics/quadrature.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wristlab {
namespace {

// n-point Gauss-Legendre integrates x^k on [-1, 1] exactly for k <= 2n - 1; what remains is
// the rounding of n terms of size <= 1 (nodes converged to 1e-16): 1e-13 covers n <= 40.
constexpr double kRoundingTol = 1e-13;

TEST(GaussLegendre, ExactForPolynomialsUpToDegreeTwoNMinusOne) {
  for (int n = 1; n <= 40; ++n) {
    std::vector<double> x, w;
    gauss_legendre(n, x, w);
    ASSERT_EQ(x.size(), static_cast<std::size_t>(n));
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += w[i] * std::pow(x[i], k);
      const double exact = k % 2 == 0 ? 2.0 / (k + 1) : 0.0;
      EXPECT_NEAR(sum, exact, kRoundingTol) << "n = " << n << ", x^" << k;
    }
  }
}

TEST(GaussLegendre, NodesAreSymmetricInsideTheIntervalWithPositiveWeights) {
  std::vector<double> x, w;
  gauss_legendre(9, x, w);
  for (int i = 0; i < 9; ++i) {
    EXPECT_GT(x[i], -1.0);
    EXPECT_LT(x[i], 1.0);
    EXPECT_GT(w[i], 0.0);
    EXPECT_NEAR(x[i], -x[8 - i], kRoundingTol);
    EXPECT_NEAR(w[i], w[8 - i], kRoundingTol);
  }
}

// A smooth non-polynomial: the error falls like 1 / (2n)!; for cos on [-1, 1] it is 2.8e-7 at
// n = 4 (as with NumPy's leggauss) and at rounding level from n = 8.
TEST(GaussLegendre, ConvergesSpectrallyOnASmoothFunction) {
  const double exact = 2.0 * std::sin(1.0);
  auto error = [&](int n) {
    std::vector<double> x, w;
    gauss_legendre(n, x, w);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += w[i] * std::cos(x[i]);
    return std::abs(sum - exact);
  };
  EXPECT_LT(error(4), 1e-6);
  EXPECT_GT(error(4), 1e-9);  // not yet exact: the check has resolution
  EXPECT_LT(error(8), kRoundingTol);
}

}  // namespace
}  // namespace wristlab
