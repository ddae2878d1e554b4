#include "wristlab/numerics/banded_lu.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace wristlab {
namespace {

// A random band matrix of widths (kl, ku) with zero diagonal entries (as a KKT matrix's
// multiplier rows have; kl > 0 only), so that the factorisation must exchange rows.
Eigen::SparseMatrix<double> banded_lu_random_matrix(int n, int kl, int ku, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j)
    for (int i = std::max(0, j - ku); i <= std::min(n - 1, j + kl); ++i)
      if (i != j || kl == 0 || j % 3 != 2) t.emplace_back(i, j, u(rng));
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

TEST(BandedLu, SolvesLikeADenseLuAndFindsTheBandWidths) {
  for (const auto& [kl, ku] : std::vector<std::pair<int, int>>{{0, 0}, {1, 2}, {4, 4}, {7, 3}}) {
    const int n = 40;
    const Eigen::SparseMatrix<double> a = banded_lu_random_matrix(n, kl, ku, static_cast<unsigned>(kl * 10 + ku));
    BandedLu lu;
    lu.analyze(a);
    EXPECT_EQ(lu.lower(), kl);
    EXPECT_EQ(lu.upper(), ku);
    ASSERT_TRUE(lu.factorize(a)) << kl << "," << ku << " nnz " << a.nonZeros() << " " << Eigen::MatrixXd(a).diagonal().transpose();
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd x = b;
    lu.solve(x);
    const Eigen::MatrixXd dense(a);
    const Eigen::VectorXd expected = dense.fullPivLu().solve(b);
    // Both backward stable: agreement to cond(A) eps, with cond(A) below about 1e6 for these
    // matrices; the residual is checked on its own.
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff())) << kl << "," << ku;
    EXPECT_LT((dense * x - b).cwiseAbs().maxCoeff(), 1e-10) << kl << "," << ku;
  }
}

TEST(BandedLu, RefusesASingularMatrix) {
  // Two equal rows in a tridiagonal matrix: a zero pivot, reported instead of a NaN solution.
  Eigen::SparseMatrix<double> a(3, 3);
  std::vector<Eigen::Triplet<double>> t{{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 1.0}, {1, 1, 2.0}, {2, 1, 1.0}, {2, 2, 1.0}};
  a.setFromTriplets(t.begin(), t.end());
  BandedLu lu;
  lu.analyze(a);
  EXPECT_FALSE(lu.factorize(a));
}

}  // namespace
}  // namespace wristlab
