#include "wristlab/model/modes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace wristlab {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// Modal assurance between a real M-normalised shape and a complex displacement vector:
// |phi^T M x|^2 / (x^H M x), in [0, 1].
double resemblance(const Eigen::Vector3d& phi, const Eigen::Vector3cd& x, const Eigen::Matrix3d& M) {
  const Eigen::Vector3cd Mx = M.cast<std::complex<double>>() * x;
  const double xx = std::real(x.dot(Mx));  // dot conjugates its first argument
  return xx > 0.0 ? std::norm(phi.cast<std::complex<double>>().dot(Mx)) / xx : 0.0;
}

}  // namespace

std::string_view to_string(ModeKind k) {
  switch (k) {
    case ModeKind::kUnderdamped: return "underdamped";
    case ModeKind::kOverdamped: return "overdamped";
    case ModeKind::kUnstable: return "unstable";
  }
  return "underdamped";
}

ModalAnalysis modal_analysis(const LinearizedModel& lin) {
  ModalAnalysis out;
  // Undamped modes: Kt phi = omega^2 M phi with phi^T M phi = 1 (Eigen normalises so).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> undamped(lin.K, lin.M);
  out.undamped_omega_squared = undamped.eigenvalues();
  out.undamped_shapes = undamped.eigenvectors();
  for (int k = 0; k < 3; ++k) {
    Eigen::Ref<Eigen::Vector3d> phi = out.undamped_shapes.col(k);
    Eigen::Index largest;
    phi.cwiseAbs().maxCoeff(&largest);
    if (phi[largest] < 0.0) phi = -phi;  // a sign convention: the largest component positive
    const double r = (lin.K * phi - out.undamped_omega_squared[k] * lin.M * phi).norm() / lin.K.norm();
    out.undamped_residual = std::max(out.undamped_residual, r);
  }

  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::PartialPivLU<Eigen::Matrix3d> Mlu(lin.M);
  A.topRightCorner<3, 3>().setIdentity();
  A.bottomLeftCorner<3, 3>() = -Mlu.solve(lin.K);
  A.bottomRightCorner<3, 3>() = -Mlu.solve(lin.B);
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> damped(A);
  const auto lambda = damped.eigenvalues();
  const auto V = damped.eigenvectors();
  for (int i = 0; i < 6; ++i) {
    const auto v = V.col(i);
    const double r = (A.cast<std::complex<double>>() * v - lambda[i] * v).norm() / v.norm();
    out.damped_residual = std::max(out.damped_residual, r);
    if (lambda[i].imag() < 0.0) continue;  // the conjugate of a pair: one row per pair
    Mode m;
    m.eigenvalue = lambda[i];
    const double mag = std::abs(lambda[i]);
    const bool real = lambda[i].imag() == 0.0;
    m.kind = lambda[i].real() > 0.0 ? ModeKind::kUnstable
                                    : (real ? ModeKind::kOverdamped : ModeKind::kUnderdamped);
    m.natural_frequency_hz = mag / kTwoPi;
    m.damping_ratio = mag > 0.0 ? -lambda[i].real() / mag : 0.0;
    m.damped_frequency_hz = std::abs(lambda[i].imag()) / kTwoPi;
    int best = 0;
    double best_mac = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double mac = resemblance(out.undamped_shapes.col(k), v.head<3>(), lin.M);
      if (mac > best_mac) {
        best_mac = mac;
        best = k;
      }
    }
    m.undamped_frequency_hz = std::sqrt(std::max(0.0, out.undamped_omega_squared[best])) / kTwoPi;
    m.shape = out.undamped_shapes.col(best);
    out.modes.push_back(m);
  }
  std::sort(out.modes.begin(), out.modes.end(), [](const Mode& a, const Mode& b) {
    return a.natural_frequency_hz < b.natural_frequency_hz;
  });
  return out;
}

}  // namespace wristlab
