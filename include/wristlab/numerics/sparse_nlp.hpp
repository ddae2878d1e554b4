#pragma once
/// \file numerics/sparse_nlp.hpp
/// Large sparse nonlinear programs solved by Ipopt (3.11, MUMPS) with exact first derivatives
/// and, when the problem provides it, the exact Hessian of the Lagrangian:
///
///     minimise f(x)  subject to  g_lower <= g(x) <= g_upper,  x_lower <= x <= x_upper.
///
/// The problem states the sparsity of its constraint Jacobian and of the lower triangle of the
/// Hessian once; check_derivatives() compares both (and the gradient) with central differences.
/// The collocation transcription (numerics/collocation.hpp) is one such problem.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wristlab/numerics/solver_summary.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// One structural nonzero of a sparse matrix (0-based row and column).
struct SparseEntry {
  int row = 0;
  int col = 0;
};

/// The problem, as Ipopt sees it. Each solve uses its own object (it may cache evaluations),
/// so the methods are not const; they must be deterministic.
class SparseNlp {
 public:
  virtual ~SparseNlp() = default;
  virtual int variables() const = 0;
  virtual int constraints() const = 0;
  /// Bounds; use +-infinity for none (an equality has g_lower = g_upper).
  virtual void bounds(Eigen::VectorXd& x_lower, Eigen::VectorXd& x_upper, Eigen::VectorXd& g_lower,
                      Eigen::VectorXd& g_upper) const = 0;
  virtual double objective(const Eigen::VectorXd& x) = 0;
  virtual void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) = 0;
  virtual void constraint_values(const Eigen::VectorXd& x, Eigen::VectorXd& g) = 0;
  /// The structural nonzeros of dg/dx, in the order jacobian_values() fills them.
  virtual const std::vector<SparseEntry>& jacobian_structure() const = 0;
  virtual void jacobian_values(const Eigen::VectorXd& x, double* values) = 0;
  /// Whether hessian_structure() and hessian_values() are available.
  virtual bool has_hessian() const { return false; }
  /// The structural nonzeros of the lower triangle (row >= col) of the Lagrangian's Hessian.
  virtual const std::vector<SparseEntry>& hessian_structure() const;
  /// objective_factor * d2f/dx2 + sum_j multipliers_j d2g_j/dx2, entries as in hessian_structure().
  virtual void hessian_values(const Eigen::VectorXd& x, double objective_factor,
                              const Eigen::VectorXd& multipliers, double* values);
};

/// The Hessian Ipopt uses.
enum class HessianMode {
  kExact,          ///< "exact": the problem's hessian_values()
  kLimitedMemory,  ///< "limited-memory": Ipopt's L-BFGS approximation
};
constexpr std::array<Spelling<HessianMode>, 2> option_spellings(HessianMode) {
  return {{{HessianMode::kExact, "exact", "the problem's exact Hessian"},
           {HessianMode::kLimitedMemory, "limited_memory", "Ipopt's L-BFGS approximation"}}};
}
/// "exact", "limited-memory".
const char* to_string(HessianMode m);

/// Which solver solve_sparse_nlp() uses.
enum class SparseSolver {
  kNewton,  ///< "newton": Newton on the KKT conditions (numerics/newton_kkt.hpp), Ipopt where it does not apply
  kIpopt,   ///< "ipopt": Ipopt (MUMPS) always
};
constexpr std::array<Spelling<SparseSolver>, 2> option_spellings(SparseSolver) {
  return {{{SparseSolver::kNewton, "newton",
            "Newton on the KKT conditions (thread-safe); Ipopt where it does not apply or fails"},
           {SparseSolver::kIpopt, "ipopt", "Ipopt with MUMPS (one solve at a time per process)"}}};
}

/// Options of solve_sparse_ipopt() and solve_sparse_nlp().
struct SparseNlpOptions {
  double tolerance = 1e-10;             ///< Ipopt tol (scaled KKT error); > 0
  double constraint_tolerance = 1e-10;  ///< Ipopt constr_viol_tol, and the violation accepted here
  int max_iterations = 500;             ///< Ipopt max_iter; >= 1
  HessianMode hessian = HessianMode::kExact;  ///< falls back to limited memory without has_hessian()
  SparseSolver solver = SparseSolver::kNewton;  ///< solve_sparse_nlp()'s choice
  /// Newton's whole-step attempt takes whole steps for this many first iterations; with 0 the
  /// damped attempt comes before it (then with 10); the descent attempt last, or first with
  /// newton_descent_first (numerics/newton_kkt.hpp). Chosen by the problem's owner, not a config
  /// key.
  int newton_whole_steps = 10;
  /// Newton's descent attempt (a regularised SQP on the l1 merit, numerics/newton_kkt.hpp)
  /// before the others rather than after them. Chosen by the problem's owner, not a config key.
  bool newton_descent_first = false;

  /// The Ipopt keys of a config (the Hessian is chosen by the problem's owner).
  template <class Fields>
  void fields(Fields& f) {
    f("tolerance", tolerance, Range{1e-14, 1e-2}, "", "Ipopt's tol (scaled KKT error)");
    f("constraint_tolerance", constraint_tolerance, Range{1e-14, 1e-2}, "", "Ipopt's constr_viol_tol");
    f("max_iterations", max_iterations, Range{1, 100000}, "", "Ipopt's max_iter (Newton's: at most 50)");
    f("solver", solver, "the NLP solver");
  }
};
/// "" when valid, else the option, its value and the rule it broke.
std::string validate(const SparseNlpOptions& o);

/// The answer of the sparse solver.
struct SparseNlpResult {
  Eigen::VectorXd x;             ///< the last iterate
  double objective = 0.0;        ///< f(x)
  double max_violation = 0.0;    ///< largest violation of a bound or a constraint at x
  SolverSummary summary;         ///< Ipopt's status (message: its return code), iterations
};

/// Solves `nlp` from x0 with Ipopt (quiet, adaptive barrier, MUMPS). Ipopt's MUMPS is not
/// safe for concurrent solves in one process, so calls are serialised by the process-wide
/// lock that solve_ipopt() uses. Never throws for a numerical failure: it is the summary.
SparseNlpResult solve_sparse_ipopt(SparseNlp& nlp, const Eigen::VectorXd& x0,
                                   const SparseNlpOptions& options = {});

/// Solves `nlp` as options.solver says: "newton" tries solve_sparse_newton() (at most
/// min(max_iterations, 50) iterations) and, when it does not apply or does not converge,
/// solve_sparse_ipopt() from x0 (its message then ends with Newton's reason in brackets);
/// "ipopt" calls solve_sparse_ipopt() alone. Only the Ipopt solves take the process-wide lock.
SparseNlpResult solve_sparse_nlp(SparseNlp& nlp, const Eigen::VectorXd& x0, const SparseNlpOptions& options = {});

/// Largest absolute differences between the problem's derivatives and central differences of
/// its values at x (step h max(1, |x_i|)); the Hessian check uses differences of the
/// Lagrangian's gradient with the given multipliers.
struct DerivativeCheck {
  double gradient = 0.0;   ///< max |df/dx - FD|
  double jacobian = 0.0;   ///< max |dg/dx - FD| over all entries (structural or not)
  double hessian = 0.0;    ///< max |H - FD| over the lower triangle (0 without has_hessian())
  double jacobian_scale = 0.0;  ///< max |dg/dx|, to judge the errors relative to
  double hessian_scale = 0.0;   ///< max |H|
};
DerivativeCheck check_derivatives(SparseNlp& nlp, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& multipliers, double h = 1e-6);

}  // namespace wristlab
