#pragma once
/// \file numerics/anderson_mixing.hpp
/// Anderson mixing (Anderson 1965; "type II" in Fang & Saad 2009) of a fixed-point iteration
/// v -> g(v) that converges slowly or oscillates: from the residuals f_k = g(v_k) - v_k of the
/// last m + 1 iterates, the next iterate is v_{k+1} = v_k - dV gamma + beta (f_k - dF gamma),
/// gamma the least-squares fit of f_k by the residuals' differences dF (dV the differences of the
/// iterates) and beta the damping (1: g_k - dG gamma). With m = 0, or after a restart, it is the
/// damped iteration v_{k+1} = v_k + beta f_k. A residual larger than the last one (an overshooting
/// extrapolation) restarts the memory. Used by the re-linearisations of the stochastic control
/// hypotheses (a nominal movement re-linearised until it converges).

#include <Eigen/Core>
#include <vector>

namespace wristlab {

class AndersonMixing {
 public:
  /// memory m >= 0: past residual differences used; damping beta in (0, 1].
  explicit AndersonMixing(int memory, double damping = 1.0);
  /// The next iterate from the current one v and its image g = g(v) (same size every call).
  Eigen::VectorXd next(const Eigen::VectorXd& v, const Eigen::VectorXd& g);
  /// Forgets the past iterates: the next call is a plain (damped) step.
  void reset() {
    v_.clear();
    f_.clear();
  }

 private:
  int m_;
  double beta_;
  std::vector<Eigen::VectorXd> v_, f_;
};

}  // namespace wristlab
