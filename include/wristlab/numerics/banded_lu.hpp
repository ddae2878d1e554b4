#pragma once
/// \file numerics/banded_lu.hpp
/// LU factorisation with partial pivoting of a square band matrix (LAPACK's dgbtf2 algorithm,
/// written out): the KKT systems of a collocation in time order (numerics/newton_kkt.hpp) are
/// banded, of a few points' variables and defects, and a dense band of that width factorises in
/// fewer instructions than Eigen's general SparseLU on the same matrix (1.3-1.8x fewer on the
/// free trajectories, callgrind).
///
/// The band is stored by columns: A(i, j), j - ku - kl <= i <= j + kl, at band_[j * ld + i - j +
/// ku + kl], ld = 2 kl + ku + 1; the kl extra rows above hold the fill of row exchanges.

#include <Eigen/SparseCore>

#include <vector>

namespace wristlab {

class BandedLu {
 public:
  /// The band widths of a pattern: kl = max(i - j), ku = max(j - i) over its entries.
  void analyze(const Eigen::SparseMatrix<double>& a);
  /// Factorises a (the pattern analyze() saw, or a narrower one). False if a pivot is zero or
  /// not finite (a singular matrix).
  bool factorize(const Eigen::SparseMatrix<double>& a);
  /// Solves A x = b in place with the last factorisation.
  void solve(Eigen::VectorXd& b) const;
  int lower() const { return kl_; }
  int upper() const { return ku_; }

 private:
  double& at(int i, int j) { return band_[static_cast<std::size_t>(j) * ld_ + (i - j + ku_ + kl_)]; }
  double at(int i, int j) const { return band_[static_cast<std::size_t>(j) * ld_ + (i - j + ku_ + kl_)]; }
  int n_ = 0, kl_ = 0, ku_ = 0;
  std::size_t ld_ = 1;
  std::vector<double> band_;
  std::vector<int> pivot_;
  std::vector<int> lower_count_;  // per column, the rows of L down to its last nonzero
};

}  // namespace wristlab
