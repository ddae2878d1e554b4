#include "wristlab/numerics/anderson_mixing.hpp"

#include <Eigen/QR>

namespace wristlab {

AndersonMixing::AndersonMixing(int memory, double damping) : m_(memory < 0 ? 0 : memory), beta_(damping) {}

Eigen::VectorXd AndersonMixing::next(const Eigen::VectorXd& v, const Eigen::VectorXd& g) {
  const Eigen::VectorXd f = g - v;
  if (!f_.empty() && f.norm() > f_.back().norm()) {
    v_.clear();
    f_.clear();
  }
  v_.push_back(v);
  f_.push_back(f);
  if (static_cast<int>(v_.size()) > m_ + 1) {
    v_.erase(v_.begin());
    f_.erase(f_.begin());
  }
  const auto k = static_cast<Eigen::Index>(v_.size()) - 1;
  if (k == 0) return v + beta_ * f;
  Eigen::MatrixXd dF(f.size(), k), dV(f.size(), k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const auto i = static_cast<std::size_t>(j);
    dF.col(j) = f_[i + 1] - f_[i];
    dV.col(j) = v_[i + 1] - v_[i];
  }
  const Eigen::VectorXd gamma = dF.colPivHouseholderQr().solve(f);
  return v - dV * gamma + beta_ * (f - dF * gamma);
}

}  // namespace wristlab
