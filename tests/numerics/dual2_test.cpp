#include "wristlab/numerics/dual2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "wristlab/numerics/local_function.hpp"

namespace wristlab {
namespace {

// Every operator Dual2 defines, mixed with constants, on four inputs.
template <class S>
S dual2_sample_function(const Eigen::Matrix<S, 4, 1>& z) {
  using std::cos;
  using std::exp;
  using std::sin;
  using std::sqrt;
  const S a = sin(z[0]) * z[1] - cos(z[2]) / (z[3] + 2.0);
  const S b = exp(0.5 * z[1] - z[3]) + sqrt(z[0] * z[0] + 1.0) - 3.0 / (1.5 - z[2]);
  S c = a * b;
  c += 2.0 - z[0] * (z[1] / 4.0);
  c -= -z[3];
  c *= (1.0 + z[2]);
  c /= 0.7 + z[1] * z[1];
  if (c > 100.0) c *= 0.5;  // a comparison (the branch is not taken here)
  return c;
}

using Dual2Inner = Eigen::AutoDiffScalar<Eigen::Vector4d>;
using Dual2Nested = Eigen::AutoDiffScalar<Eigen::Matrix<Dual2Inner, 4, 1>>;

// The Hessian as local_function.hpp computed it before Dual2: AutoDiffScalar nested in itself.
Eigen::Matrix4d dual2_nested_hessian(const Eigen::Vector4d& z) {
  Eigen::Matrix<Dual2Nested, 4, 1> x;
  for (int i = 0; i < 4; ++i) {
    x[i].value() = Dual2Inner(z[i], 4, i);
    x[i].derivatives() = Eigen::Matrix<Dual2Inner, 4, 1>::Zero();
    x[i].derivatives()[i] = Dual2Inner(1.0, Eigen::Vector4d::Zero());
  }
  const Dual2Nested y = dual2_sample_function(x);
  Eigen::Matrix4d H;
  for (int j = 0; j < 4; ++j) H.col(j) = y.derivatives()[j].derivatives();
  return H;
}

Eigen::Vector4d dual2_first_order_gradient(const Eigen::Vector4d& z) {
  Eigen::Matrix<Dual2Inner, 4, 1> x;
  for (int i = 0; i < 4; ++i) x[i] = Dual2Inner(z[i], 4, i);
  return dual2_sample_function(x).derivatives();
}

TEST(Dual2, EqualsNestedAutoDiffAndCentralDifferences) {
  const Eigen::Vector4d z(0.3, -0.8, 0.45, 0.2);
  Eigen::Matrix<Dual2<4>, 4, 1> x;
  for (int i = 0; i < 4; ++i) x[i] = Dual2<4>::variable(z[i], i);
  const Dual2<4> y = dual2_sample_function(x);
  const Eigen::Matrix4d nested = dual2_nested_hessian(z);
  const Eigen::Vector4d g = dual2_first_order_gradient(z);
  // The same formulas in another order: equal to roundoff of the O(1) values.
  EXPECT_NEAR(y.value, dual2_sample_function<double>(z), 1e-14);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(y.gradient[i], g[i], 1e-13) << i;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(y.second(i, j), nested(i, j), 1e-12) << i << "," << j;
  // Central differences of the exact gradient: error h^2 f'''' / 6 ~ 1e-10 plus roundoff
  // eps |g| / h ~ 1e-11 at h = 1e-5, for third derivatives of order 10 here.
  const double h = 1e-5;
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector4d e = Eigen::Vector4d::Unit(j) * h;
    const Eigen::Vector4d fd = (dual2_first_order_gradient(z + e) - dual2_first_order_gradient(z - e)) / (2.0 * h);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(y.second(i, j), fd[i], 1e-8) << i << "," << j;
  }
}

TEST(Dual2, LocalFunctionHessianIsTheWeightedSumOfTheOutputs) {
  // Two outputs with weights: the AutoDiffFunction Hessian is sum_r w_r Hess y_r, which the
  // nested reference gives per output (y_1 = 2 f, so its Hessian is 2 Hess f).
  const auto fn = [](const auto& z, auto& y) {
    y[0] = dual2_sample_function(z);
    y[1] = 2.0 * dual2_sample_function(z);
  };
  const AutoDiffFunction<4, 2, decltype(fn)> f(fn);
  const Eigen::Vector4d z(-0.2, 0.6, 0.1, -0.4);
  const double w[2] = {0.7, -1.3};
  Eigen::Matrix4d H;
  ASSERT_TRUE(f.weighted_hessian(z.data(), w, H.data()));
  const Eigen::Matrix4d expected = (w[0] + 2.0 * w[1]) * dual2_nested_hessian(z);
  // Roundoff of O(10) entries.
  EXPECT_LT((H - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(H, H.transpose());  // exactly symmetric by construction
}

}  // namespace
}  // namespace wristlab
