#include "wristlab/numerics/banded_cholesky.hpp"

#include <algorithm>
#include <cmath>

namespace wristlab {

void BandedCholesky::reset(int n, int b) {
  n_ = n;
  b_ = std::max(0, std::min(b, n - 1));
  ld_ = static_cast<std::size_t>(b_ + 1);
  band_.assign(static_cast<std::size_t>(n_) * ld_, 0.0);
}

bool BandedCholesky::factorize() {
  // Column by column (right-looking): L(j, j) = sqrt(A(j, j)), L(i, j) = A(i, j) / L(j, j), then
  // the trailing band loses the outer product of column j.
  for (int j = 0; j < n_; ++j) {
    const double d = at(j, j);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double root = std::sqrt(d);
    at(j, j) = root;
    const int m = std::min(b_, n_ - 1 - j);
    double* l = &at(j, j) + 1;
    const double inv = 1.0 / root;
    for (int i = 0; i < m; ++i) l[i] *= inv;
    for (int c = 0; c < m; ++c) {
      const double lc = l[c];
      if (lc == 0.0) continue;
      double* col = &at(j + 1 + c, j + 1 + c);  // rows j + 1 + c .. j + m of column j + 1 + c
      for (int i = c; i < m; ++i) col[i - c] -= l[i] * lc;
    }
  }
  return true;
}

void BandedCholesky::solve(Eigen::VectorXd& x) const {
  for (int j = 0; j < n_; ++j) {  // L y = x
    x[j] /= at(j, j);
    const int m = std::min(b_, n_ - 1 - j);
    for (int i = 1; i <= m; ++i) x[j + i] -= at(j + i, j) * x[j];
  }
  for (int j = n_ - 1; j >= 0; --j) {  // L^T x = y
    const int m = std::min(b_, n_ - 1 - j);
    for (int i = 1; i <= m; ++i) x[j] -= at(j + i, j) * x[j + i];
    x[j] /= at(j, j);
  }
}

}  // namespace wristlab
