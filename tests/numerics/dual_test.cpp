#include "wristlab/numerics/dual.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace wristlab {
namespace {

using D = Dual<2>;
using Reference = Eigen::AutoDiffScalar<Eigen::Vector2d>;

// x = 0.7 + e0, y = -1.3 + e1: each result's derivatives are its partials in x and y.
const D x = D::variable(0.7, 0), y = D::variable(-1.3, 1);

void expect_partials(const D& f, double value, double dfdx, double dfdy) {
  // The closed forms below are the same quantities by other arithmetic: a few ulps of values ~1.
  constexpr double kTol = 1e-15;
  EXPECT_NEAR(f.value, value, kTol);
  EXPECT_NEAR(f.derivative[0], dfdx, kTol);
  EXPECT_NEAR(f.derivative[1], dfdy, kTol);
}

TEST(Dual, ArithmeticHasTheClosedFormPartials) {
  const double a = 0.7, b = -1.3;
  expect_partials(x + y, a + b, 1, 1);
  expect_partials(x - y, a - b, 1, -1);
  expect_partials(-x, -a, -1, 0);
  expect_partials(x * y, a * b, b, a);
  expect_partials(x / y, a / b, 1 / b, -a / (b * b));
  expect_partials(x + 2.0, a + 2, 1, 0);
  expect_partials(2.0 + y, 2 + b, 0, 1);
  expect_partials(x - 2.0, a - 2, 1, 0);
  expect_partials(2.0 - y, 2 - b, 0, -1);
  expect_partials(3.0 * x, 3 * a, 3, 0);
  expect_partials(y * 3.0, 3 * b, 0, 3);
  expect_partials(x / 4.0, a / 4, 0.25, 0);
  expect_partials(2.0 / y, 2 / b, 0, -2 / (b * b));
  D z = x;
  z += y;
  z *= y;  // (x + y) y
  z -= 1.0;
  z /= 2.0;
  expect_partials(z, ((a + b) * b - 1) / 2, b / 2, (a + 2 * b) / 2);
}

TEST(Dual, FunctionsHaveTheirDerivatives) {
  const double a = 0.7;
  expect_partials(sin(x), std::sin(a), std::cos(a), 0);
  expect_partials(cos(x), std::cos(a), -std::sin(a), 0);
  expect_partials(sqrt(x), std::sqrt(a), 0.5 / std::sqrt(a), 0);
  expect_partials(exp(x), std::exp(a), std::exp(a), 0);
}

// A composite against central differences of its double version: step 1e-6 gives truncation
// ~h^2 |f'''| ~ 1e-12 and roundoff ~eps |f| / h ~ 1e-10; 1e-8 leaves room.
TEST(Dual, CompositeEqualsCentralDifferences) {
  const auto f = [](auto u, auto v) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    return decltype(u)(sqrt(u * u + v * v + 1.0) * sin(u * v) / (2.0 + cos(v)) - 3.0 * u);
  };
  const D exact = f(x, y);
  constexpr double h = 1e-6;
  EXPECT_DOUBLE_EQ(exact.value, f(0.7, -1.3));
  EXPECT_NEAR(exact.derivative[0], (f(0.7 + h, -1.3) - f(0.7 - h, -1.3)) / (2 * h), 1e-8);
  EXPECT_NEAR(exact.derivative[1], (f(0.7, -1.3 + h) - f(0.7, -1.3 - h)) / (2 * h), 1e-8);
}

// Every operator repeats Eigen's AutoDiffScalar formula in its order: the same bits.
TEST(Dual, EqualsEigensAutoDiffScalarBitForBit) {
  const auto f = [](auto u, auto v) {
    using std::cos;
    using std::exp;
    using std::sin;
    using std::sqrt;
    // Typed: an AutoDiffScalar expression held in `auto` would dangle.
    decltype(u) w = (u * v - 0.3) / (v * v + 2.0) + 1.5 / u - v / 3.0 + (2.0 - u) * 0.7;
    w += sin(u) * cos(v) + sqrt(u * u + 1.0);
    w += exp(0.5 * v - u);
    w -= -v;
    w *= u;
    w /= v;
    return w;
  };
  const D mine = f(x, y);
  const Reference eigen = f(Reference(0.7, 2, 0), Reference(-1.3, 2, 1));
  EXPECT_EQ(mine.value, eigen.value());
  EXPECT_EQ(mine.derivative[0], eigen.derivatives()[0]);
  EXPECT_EQ(mine.derivative[1], eigen.derivatives()[1]);
}

TEST(Dual, ComparisonsLookAtTheValue) {
  EXPECT_TRUE(y < x);
  EXPECT_TRUE(x > 0.5);
  EXPECT_TRUE(0.5 < x);
  EXPECT_FALSE(x == D(0.7 + 1e-12));
  EXPECT_TRUE(x == D(0.7));  // the derivatives do not take part
}

// In Eigen's fixed-size products, as the kernels use it.
TEST(Dual, WorksInEigenProducts) {
  Eigen::Matrix<D, 2, 2> A;
  A << x, 1.0, y, x * y;
  const Eigen::Matrix<D, 2, 1> v(x, 2.0);
  const Eigen::Matrix<D, 2, 1> Av = A * v;
  // Av = (x^2 + 2, x y + 2 x y) = (x^2 + 2, 3 x y)
  expect_partials(Av[0], 0.49 + 2, 1.4, 0);
  expect_partials(Av[1], 3 * 0.7 * -1.3, 3 * -1.3, 3 * 0.7);
  expect_partials((0.5 * v).squaredNorm(), 0.25 * (0.49 + 4), 0.35, 0);
}

}  // namespace
}  // namespace wristlab
