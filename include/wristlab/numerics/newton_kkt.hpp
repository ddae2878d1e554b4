#pragma once
/// \file numerics/newton_kkt.hpp
/// Equality-constrained sparse NLPs (numerics/sparse_nlp.hpp) by Newton's method on their KKT
/// conditions, with the problem's exact Hessian of the Lagrangian:
///
///     minimise f(x)  subject to  g(x) = g_lower (= g_upper),  x_i = x_lower_i where fixed,
///
/// every other bound inactive at the answer. Each iteration solves the KKT system
///
///     [ H(x, lambda)  J(x)^T ] [ dx         ]     [ -grad f(x) ]
///     [ J(x)          0      ] [ lambda_new ]  =  [ -c(x)      ],   c = g - g_lower,
///
/// over the free variables by a band LU with partial pivoting (numerics/banded_lu.hpp) in a
/// banded order of the unknowns (each multiplier right after the middle one of the variables its
/// constraint involves; the band widths are found once; it replaced Eigen's SparseLU, which
/// took 1.3-1.8x the instructions on the free trajectories), starting from lambda = 0, then
/// steps x + a dx, lambda + a (lambda_new - lambda). Three attempts, each from the start, the
/// first that converges answering: whole steps (a = 1) for the first 10 iterations (fastest where
/// it works, 4-5 iterations on the free trajectories); damped, a halved until
/// |grad f + J^T lambda|^2 + |c|^2 decreases (Armijo); and descent, a line-search SQP: the
/// Hessian block H + delta I (delta = 1e-4, x8, ... as Ipopt's, 0 when not needed) until the step
/// has positive curvature or descends the l1 merit f + nu |c|_1 (nu >= 1.1 max|lambda_new|), a
/// halved until Armijo holds on that merit (an inertia-free test: the LU gives no inertia).
/// SparseNlpOptions::newton_whole_steps and newton_descent_first choose the order. Near the
/// answer a = 1, delta = 0 and the convergence is quadratic. No barrier: it is meant for problems
/// started close to a strict local minimum (the free trajectories from a minimum-jerk path),
/// and it reports failure rather than guess: an inequality constraint or a non-fixed bound that
/// is active or violated at the answer, no Hessian, a singular KKT matrix, no convergence within
/// the iterations, or a KKT point that is not a strict local minimum (H + rho J^T J not positive
/// definite on the free variables, rho = 1e4 max|H| / max|J|^2, the last iteration's H, by a band
/// Cholesky in the variables' order, numerics/banded_cholesky.hpp: Newton's method converges to
/// saddles too), each with its reason; the caller then solves with Ipopt
/// (solve_sparse_nlp). Plain C++ and Eigen, no global state: safe on any number of threads.

#include <Eigen/Core>

#include "wristlab/numerics/sparse_nlp.hpp"

namespace wristlab {

/// Solves `nlp` from x0 by Newton's method on the KKT conditions. Converged when
/// |c|_inf <= options.constraint_tolerance and |grad f + J^T lambda|_inf <= options.tolerance
/// max(1, |grad f|_inf); at most options.max_iterations iterations. Never throws for a
/// numerical failure: it is the summary (message "newton: ...").
SparseNlpResult solve_sparse_newton(SparseNlp& nlp, const Eigen::VectorXd& x0,
                                    const SparseNlpOptions& options = {});

}  // namespace wristlab
