#include "wristlab/numerics/banded_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace wristlab {
namespace {

// A random symmetric band matrix of half band width b, shifted by `shift` on the diagonal.
Eigen::MatrixXd banded_cholesky_random_matrix(int n, int b, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = j; i <= std::min(n - 1, j + b); ++i) a(i, j) = a(j, i) = u(rng);
  a.diagonal().array() += shift;
  return a;
}

void banded_cholesky_fill(const Eigen::MatrixXd& a, int b, BandedCholesky& c) {
  c.reset(static_cast<int>(a.rows()), b);
  for (int j = 0; j < a.cols(); ++j)
    for (int i = j; i <= std::min(static_cast<int>(a.rows()) - 1, j + b); ++i)
      c.add(j, i, a(i, j));  // the upper triangle's order: add() stores either once
}

TEST(BandedCholesky, SolvesLikeADenseCholesky) {
  for (int b : {0, 1, 5, 12}) {
    const int n = 40;
    // A diagonal shift of 2 (b + 1) makes it diagonally dominant, hence positive definite.
    const Eigen::MatrixXd a = banded_cholesky_random_matrix(n, b, 2.0 * (b + 1), static_cast<unsigned>(b + 7));
    BandedCholesky c;
    banded_cholesky_fill(a, b, c);
    ASSERT_TRUE(c.factorize()) << b;
    const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd x = rhs;
    c.solve(x);
    const Eigen::VectorXd expected = a.llt().solve(rhs);
    // Both backward stable on a matrix of condition number below 10: agreement to 1e-13.
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-13) << b;
  }
}

TEST(BandedCholesky, RefusesAnIndefiniteMatrix) {
  // The same matrices with their smallest eigenvalue moved to -0.1: indefinite, which the
  // factorisation must report (and a dense LDL^T agrees that one eigenvalue is negative).
  for (int b : {1, 5, 12}) {
    const int n = 40;
    Eigen::MatrixXd a = banded_cholesky_random_matrix(n, b, 0.0, static_cast<unsigned>(b + 11));
    const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues()[0];
    a.diagonal().array() += -lowest - 0.1;
    ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues()[0], 0.0);
    BandedCholesky c;
    banded_cholesky_fill(a, b, c);
    EXPECT_FALSE(c.factorize()) << b;
    // Shifted to +0.1 instead it is positive definite and accepted.
    a.diagonal().array() += 0.2;
    banded_cholesky_fill(a, b, c);
    EXPECT_TRUE(c.factorize()) << b;
  }
}

}  // namespace
}  // namespace wristlab
