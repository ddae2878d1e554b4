#include "linear_checks.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

// Symmetry and semidefiniteness are judged relative to the matrix's size: the rounding of the
// products that build such matrices is ~1e-16 relative, far below this.
constexpr double kRelativeSymmetryTol = 1e-10;

double scale_of(const Eigen::MatrixXd& M) { return M.size() == 0 ? 1.0 : std::max(1e-300, M.cwiseAbs().maxCoeff()); }

void require_symmetric(const char* fn, const std::string& name, const Eigen::MatrixXd& M) {
  if (M.size() == 0) return;
  const double asym = (M - M.transpose()).cwiseAbs().maxCoeff();
  if (asym > kRelativeSymmetryTol * scale_of(M)) {
    std::ostringstream os;
    os << fn << ": " << name << " must be symmetric (largest |M - M'| is " << asym << ")";
    throw InputError(os.str());
  }
}

}  // namespace

std::string shape_message(const char* fn, const std::string& name, const Eigen::MatrixXd& M, const std::string& expected) {
  std::ostringstream os;
  os << fn << ": " << name << " must be " << expected << ", got " << M.rows() << " x " << M.cols();
  return os.str();
}

void require_shape(const char* fn, const std::string& name, const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols)
    throw InputError(shape_message(fn, name, M, std::to_string(rows) + " x " + std::to_string(cols)));
}

void require_finite(const char* fn, const std::string& name, const Eigen::MatrixXd& M) {
  if (!M.allFinite()) throw InputError(std::string(fn) + ": " + name + " has a non-finite element");
}

void require_psd(const char* fn, const std::string& name, const Eigen::MatrixXd& M) {
  require_symmetric(fn, name, M);
  if (M.size() == 0) return;
  // Positive semidefinite to the tolerance exactly when M + tol I is positive definite: a
  // Cholesky factorisation of the shifted matrix (robust also for the rank-deficient matrices
  // G' G that costs are built of, where a pivoted LDL' meets rounding-sized pivots).
  const double shift = kRelativeSymmetryTol * scale_of(M);
  const Eigen::MatrixXd shifted = 0.5 * (M + M.transpose()) + shift * Eigen::MatrixXd::Identity(M.rows(), M.cols());
  if (Eigen::LLT<Eigen::MatrixXd>(shifted).info() != Eigen::Success) {
    std::ostringstream os;
    os << fn << ": " << name << " must be positive semidefinite (it has an eigenvalue below " << -shift << ")";
    throw InputError(os.str());
  }
}

void require_pd(const char* fn, const std::string& name, const Eigen::MatrixXd& M) {
  require_symmetric(fn, name, M);
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (M + M.transpose()));
  if (llt.info() != Eigen::Success) throw InputError(std::string(fn) + ": " + name + " must be positive definite");
}

}  // namespace wristlab
