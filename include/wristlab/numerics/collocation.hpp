#pragma once
/// \file numerics/collocation.hpp
/// Direct collocation of a fixed-duration optimal control problem
///
///     minimise   integral_0^T L(x, u) dt
///     subject to xdot = f(x, u),  lower <= (x, u) <= upper on [0, T],
///                bounds on (x, u) at t = 0 and at t = T,  e(x(T), u(T)) = 0,
///
/// transcribed into a sparse NLP (numerics/sparse_nlp.hpp) on N intervals (equal, or graded
/// towards both ends where boundary layers need finer steps), h_k = t_k+1 - t_k:
///  - Hermite-Simpson (separated form, the default): (x, u) at the nodes t_k and midpoints
///    t_k + h/2 are variables; per interval the midpoint defect
///    x_m - (x_k + x_k+1)/2 - h/8 (f_k - f_k+1) = 0 and the Simpson defect
///    x_k+1 - x_k - h/6 (f_k + 4 f_m + f_k+1) = 0; the cost by Simpson's rule. The state is a
///    cubic Hermite spline, the control quadratic on each interval; fourth order for smooth
///    problems.
///  - trapezoidal: (x, u) at the nodes only; x_k+1 - x_k - h/2 (f_k + f_k+1) = 0, the cost by
///    the trapezoidal rule; second order. Used as the second opinion.
/// f, L and e are LocalFunctions of one point's (x, u), so the constraint Jacobian and the
/// Lagrangian's Hessian are made of small blocks (block-diagonal Hessian) whose structural
/// zeros are found once by evaluating the functions at a few points.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wristlab/numerics/local_function.hpp"
#include "wristlab/numerics/sparse_nlp.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// The problem. z = (x, u) is one point's variables, of size states + controls.
struct OptimalControlProblem {
  int states = 0;           ///< nx >= 1
  int controls = 0;         ///< nu >= 0
  double duration = 0.0;    ///< T > 0 [s]
  std::shared_ptr<const LocalFunction> dynamics;          ///< f: z -> xdot (nx + nu -> nx)
  std::shared_ptr<const LocalFunction> running_cost;      ///< L: z -> cost rate (-> 1)
  std::shared_ptr<const LocalFunction> final_constraint;  ///< e: z(T) -> e = 0; may be null
  Eigen::VectorXd lower, upper;                  ///< path bounds on z (+-inf for none)
  Eigen::VectorXd initial_lower, initial_upper;  ///< bounds on z(0), replacing the path bounds
  Eigen::VectorXd final_lower, final_upper;      ///< bounds on z(T), replacing the path bounds
};
/// "" when valid, else what is wrong.
std::string validate(const OptimalControlProblem& p);

/// The transcriptions.
enum class Transcription {
  kHermiteSimpson,  ///< "hermite-simpson": fourth order (default)
  kTrapezoidal,     ///< "trapezoidal": second order
};
constexpr std::array<Spelling<Transcription>, 2> option_spellings(Transcription) {
  return {{{Transcription::kHermiteSimpson, "hermite_simpson", "fourth order"},
           {Transcription::kTrapezoidal, "trapezoidal", "second order"}}};
}
/// "hermite-simpson", "trapezoidal".
const char* to_string(Transcription t);

/// Options of the transcription.
struct CollocationOptions {
  int intervals = 40;  ///< N intervals on [0, T]; >= 2 (defaults of users are their own)
  Transcription transcription = Transcription::kHermiteSimpson;
  /// Node t_k = T ((1 - g) k/N + g (1 - cos(pi k/N)) / 2): 0 equal steps, towards 1 the
  /// Chebyshev-Lobatto nodes (end steps ~ pi^2 g / (4 N^2) T); in [0, 1).
  double grading = 0.0;
};
/// "" when valid, else the option, its value and the rule it broke.
std::string validate(const CollocationOptions& o);

/// The transcribed NLP. Variables: z at each collocation point in time order (nodes and
/// midpoints alternating for Hermite-Simpson); constraints: the defects of each interval in
/// order, then e.
class CollocationNlp final : public SparseNlp {
 public:
  /// Throws InputError for an invalid problem or options.
  CollocationNlp(OptimalControlProblem problem, CollocationOptions options);

  int points() const { return points_; }   ///< collocation points (2N + 1 or N + 1)
  const std::vector<double>& nodes() const { return nodes_; }  ///< t_0 = 0 .. t_N = T [s]
  double time(int point) const;            ///< [s]
  /// The NLP variables of a trajectory given as z(t).
  Eigen::VectorXd variables_of(const std::function<Eigen::VectorXd(double t)>& z_of_t) const;

  int variables() const override { return points_ * nz_; }
  int constraints() const override { return rows_; }
  void bounds(Eigen::VectorXd& x_lower, Eigen::VectorXd& x_upper, Eigen::VectorXd& g_lower,
              Eigen::VectorXd& g_upper) const override;
  double objective(const Eigen::VectorXd& x) override;
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) override;
  void constraint_values(const Eigen::VectorXd& x, Eigen::VectorXd& g) override;
  const std::vector<SparseEntry>& jacobian_structure() const override { return jac_; }
  void jacobian_values(const Eigen::VectorXd& x, double* values) override;
  bool has_hessian() const override { return has_hessian_; }
  const std::vector<SparseEntry>& hessian_structure() const override { return hess_; }
  void hessian_values(const Eigen::VectorXd& x, double objective_factor,
                      const Eigen::VectorXd& multipliers, double* values) override;

  const OptimalControlProblem& problem() const { return p_; }
  const CollocationOptions& options() const { return o_; }

 private:
  // One defect block: nx rows, sum_j a_j x(point_j) + h sum_j b_j f(z(point_j)).
  struct Defect {
    int row = 0;
    int count = 0;
    double h = 0.0;  // the interval's length [s]
    int point[3] = {0, 0, 0};
    double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
  };
  void evaluate(const Eigen::VectorXd& x, bool derivatives);

  OptimalControlProblem p_;
  CollocationOptions o_;
  int nx_, nu_, nz_, ne_, points_, rows_;
  std::vector<double> nodes_;
  std::vector<double> weights_;  // quadrature weight of each point [s]
  std::vector<Defect> defects_;
  std::vector<SparseEntry> jac_, hess_;
  // Where each nonzero's value comes from: b df/dz(r, c) of a point plus a (point >= 0), or
  // de/dz(r, c) (point -1); the Hessian's from one point's block.
  struct JacobianSource {
    int point, r, c;
    double b, a;
  };
  struct HessianSource {
    int point, r, c;
  };
  std::vector<JacobianSource> jac_source_;
  std::vector<HessianSource> hess_source_;
  bool has_hessian_ = false;
  // Evaluations at the last x.
  Eigen::VectorXd cached_x_;
  bool cached_ = false, cached_derivatives_ = false;
  Eigen::MatrixXd f_;        // nx x points
  std::vector<Eigen::MatrixXd> df_;  // nx x nz per point
  Eigen::VectorXd L_;        // points
  Eigen::MatrixXd dL_;       // nz x points
  Eigen::VectorXd e_;        // ne
  Eigen::MatrixXd de_;       // ne x nz
};

/// A solved trajectory with its interpolants.
struct OptimalTrajectory {
  Transcription transcription = Transcription::kHermiteSimpson;
  int states = 0, controls = 0, intervals = 0;
  double duration = 0.0;
  std::vector<double> nodes;          ///< interval ends t_0 = 0 .. t_N = T [s]
  std::vector<double> t;              ///< collocation point times [s]
  std::vector<Eigen::VectorXd> z;     ///< (x, u) at those times
  std::vector<Eigen::VectorXd> xdot;  ///< f(z) at those times
  /// The state at t in [0, T]: cubic Hermite (Hermite-Simpson) or quadratic (trapezoidal).
  Eigen::VectorXd state(double time) const;
  /// The control at t in [0, T]: quadratic (Hermite-Simpson) or linear (trapezoidal).
  Eigen::VectorXd control(double time) const;
  /// z(T).
  const Eigen::VectorXd& final_point() const { return z.back(); }
};

/// What solve_optimal_control() returns.
struct OptimalControlResult {
  OptimalTrajectory trajectory;
  double cost = 0.0;          ///< the transcribed objective at the solution
  double max_violation = 0.0; ///< largest defect, bound or e violation
  SolverSummary summary;      ///< Ipopt's status, iterations
};

/// Transcribes, solves from the trajectory `guess` (z of t) and interpolates.
OptimalControlResult solve_optimal_control(const OptimalControlProblem& problem,
                                           const std::function<Eigen::VectorXd(double t)>& guess,
                                           const CollocationOptions& options = {},
                                           const SparseNlpOptions& nlp_options = {});

}  // namespace wristlab
