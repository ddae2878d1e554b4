#pragma once
/// \file numerics/newton_krylov.hpp
/// Jacobian-free Newton-Krylov (Knoll & Keyes 2004, J. Comput. Phys. 193:357) for a nonlinear
/// system F(x) = 0 whose Jacobian is not available: each Newton step solves J d = -F by GMRES
/// (Saad & Schultz 1986, no restart) to a relative residual `forcing`, the products J p by forward
/// differences (F(x + h p) - F(x)) / h with h = difference_step (1 + |x|_2) (|p|_2 = 1), then
/// backtracks (halving) until |F|_2 decreases by the Armijo fraction 1e-4 of the step.
/// Converged when |F(x)|_inf <= absolute_tolerance + relative_tolerance |x|_inf. Near a regular
/// root the convergence is that of inexact Newton (linear with factor `forcing`, quadratic while
/// the residual is above it), whatever the spectrum of J: it finds fixed points x = g(x) (F =
/// g(x) - x) where the plain iteration diverges, i.e. where g's Jacobian has eigenvalues outside
/// the unit disc. From far away it may stall (no descent along d): it then reports failure, and
/// callers continue from a nearby converged problem (the minimum-variance hypothesis does).
/// Plain C++ and Eigen, no global state.

#include <Eigen/Core>
#include <functional>
#include <string>

namespace wristlab {

/// F(x) into `residual` (the size of x); false when F is not defined at x (e.g. a simulation
/// that diverges there): a trial step is then shortened, a first point fails the solve.
using ResidualFunction = std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& residual)>;

struct NewtonKrylovOptions {
  double relative_tolerance = 1e-8;  ///< of |x|_inf
  double absolute_tolerance = 0.0;
  int max_newton_steps = 20;
  int max_krylov_dimension = 40;  ///< GMRES iterations a Newton step at most
  double forcing = 1e-4;          ///< GMRES stops at |J d + F|_2 <= forcing |F|_2
  double difference_step = 1e-7;  ///< relative step of the directional differences (~sqrt(eps))
  int max_backtracks = 8;         ///< halvings of a Newton step before the solve fails
};

struct NewtonKrylovResult {
  Eigen::VectorXd x, residual;  ///< the last accepted point and F there
  bool converged = false;
  int newton_steps = 0;
  int evaluations = 0;  ///< calls of F, the difference products included
  std::string message;  ///< why it stopped when not converged
};

/// Solves F(x) = 0 from x0. Never throws for a numerical failure: it is the result's message.
NewtonKrylovResult newton_krylov(const ResidualFunction& F, const Eigen::VectorXd& x0,
                                 const NewtonKrylovOptions& options = {});

}  // namespace wristlab
