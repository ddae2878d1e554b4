#pragma once
/// \file numerics/banded_cholesky.hpp
/// Cholesky factorisation A = L L^T of a symmetric band matrix of half band width b (A(i, j) = 0
/// for |i - j| > b), written out for the second-order check of numerics/newton_kkt.hpp: H + rho
/// J^T J of a collocation in time order is banded (each point's variables, coupled to the other
/// points of their interval by the defects), and a band of that width factorises in a small
/// fraction of the instructions of Eigen's SimplicialLLT, whose minimum-degree ordering and
/// symbolic analysis were redone at every check.
///
/// The lower band is stored by columns: A(i, j), j <= i <= j + b, at band_[j (b + 1) + i - j].

#include <Eigen/Core>

#include <vector>

namespace wristlab {

class BandedCholesky {
 public:
  /// An n x n zero matrix of half band width b (>= 0), to be filled with add().
  void reset(int n, int b);
  /// A(i, j) += v for |i - j| <= b (either triangle: the entry is stored once).
  void add(int i, int j, double v) {
    if (i < j) std::swap(i, j);
    band_[static_cast<std::size_t>(j) * ld_ + static_cast<std::size_t>(i - j)] += v;
  }
  /// Factorises in place. False when a pivot is not positive and finite: A is not (numerically)
  /// positive definite.
  bool factorize();
  /// Solves A x = b in place with the factorisation.
  void solve(Eigen::VectorXd& x) const;
  int size() const { return n_; }
  int half_band() const { return b_; }

 private:
  double& at(int i, int j) { return band_[static_cast<std::size_t>(j) * ld_ + static_cast<std::size_t>(i - j)]; }
  double at(int i, int j) const { return band_[static_cast<std::size_t>(j) * ld_ + static_cast<std::size_t>(i - j)]; }
  int n_ = 0, b_ = 0;
  std::size_t ld_ = 1;
  std::vector<double> band_;
};

}  // namespace wristlab
