#pragma once
// The argument checks shared by the linear-system solvers (kalman_lqg, minimum_variance): each
// throws InputError starting "<function>: <argument> ..." so that a message names the argument
// as the Python signature spells it.

#include <Eigen/Core>
#include <string>

namespace wristlab {

/// "fn: name must be <expected>, got r x c".
std::string shape_message(const char* fn, const std::string& name, const Eigen::MatrixXd& M, const std::string& expected);
/// M is rows x cols.
void require_shape(const char* fn, const std::string& name, const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols);
/// Every element finite.
void require_finite(const char* fn, const std::string& name, const Eigen::MatrixXd& M);
/// Symmetric (to 1e-10 of its largest element) and positive semidefinite (no eigenvalue below
/// -1e-10 of it): rounding of a product like B' B stays accepted.
void require_psd(const char* fn, const std::string& name, const Eigen::MatrixXd& M);
/// Symmetric and positive definite (a Cholesky factorisation exists).
void require_pd(const char* fn, const std::string& name, const Eigen::MatrixXd& M);

}  // namespace wristlab
