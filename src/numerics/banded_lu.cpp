#include "wristlab/numerics/banded_lu.hpp"

#include <algorithm>
#include <cmath>

namespace wristlab {

void BandedLu::analyze(const Eigen::SparseMatrix<double>& a) {
  n_ = static_cast<int>(a.rows());
  kl_ = ku_ = 0;
  for (int j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      kl_ = std::max(kl_, i - j);
      ku_ = std::max(ku_, j - i);
    }
  ld_ = static_cast<std::size_t>(2 * kl_ + ku_ + 1);
  band_.assign(static_cast<std::size_t>(n_) * ld_, 0.0);
  pivot_.assign(static_cast<std::size_t>(n_), 0);
  lower_count_.assign(static_cast<std::size_t>(n_), 0);
}

bool BandedLu::factorize(const Eigen::SparseMatrix<double>& a) {
  std::fill(band_.begin(), band_.end(), 0.0);
  for (int j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) at(static_cast<int>(it.row()), j) = it.value();
  const int kv = ku_ + kl_;  // U's upper band width after row exchanges
  for (int j = 0; j < n_; ++j) {
    const int km = std::min(kl_, n_ - 1 - j);
    int p = j;
    double best = std::abs(at(j, j));
    for (int i = j + 1; i <= j + km; ++i)
      if (std::abs(at(i, j)) > best) best = std::abs(at(i, j)), p = i;
    pivot_[static_cast<std::size_t>(j)] = p;
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    int last = std::min(j + kv, n_ - 1);
    if (p != j)
      for (int c = j; c <= last; ++c) std::swap(at(j, c), at(p, c));
    // The band is mostly structural zeros: only the rows of L's column down to its last nonzero
    // and the columns of U's row up to its last nonzero take part (skipping the rest changes no
    // number: they would subtract zero products).
    int kz = km;
    while (kz > 0 && at(j + kz, j) == 0.0) --kz;
    while (last > j && at(j, last) == 0.0) --last;
    lower_count_[static_cast<std::size_t>(j)] = kz;
    const double inv = 1.0 / at(j, j);
    double* l = &at(j + 1 < n_ ? j + 1 : j, j);
    for (int i = 0; i < kz; ++i) l[i] *= inv;
    if (kz == 0) continue;
    for (int c = j + 1; c <= last; ++c) {
      const double u = at(j, c);
      if (u == 0.0) continue;
      double* col = &at(j + 1, c);
      for (int i = 0; i < kz; ++i) col[i] -= l[i] * u;
    }
  }
  return true;
}

void BandedLu::solve(Eigen::VectorXd& b) const {
  for (int j = 0; j < n_; ++j) {
    const int p = pivot_[static_cast<std::size_t>(j)];
    if (p != j) std::swap(b[j], b[p]);
    const int km = lower_count_[static_cast<std::size_t>(j)];
    const double bj = b[j];
    for (int i = 1; i <= km; ++i) b[j + i] -= at(j + i, j) * bj;
  }
  const int kv = ku_ + kl_;
  for (int j = n_ - 1; j >= 0; --j) {
    b[j] /= at(j, j);
    const double bj = b[j];
    for (int i = std::max(0, j - kv); i < j; ++i) b[i] -= at(i, j) * bj;
  }
}

}  // namespace wristlab
