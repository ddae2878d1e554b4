// Newton's method on the KKT conditions (numerics/newton_kkt.hpp): exact on a quadratic
// program, the same answer as Ipopt on a nonlinear one, and a refusal (then Ipopt) where it
// does not apply.

#include "wristlab/numerics/newton_kkt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "wristlab/numerics/collocation.hpp"
#include "wristlab/numerics/local_function.hpp"

namespace wristlab {
namespace {

constexpr double kNoBound = std::numeric_limits<double>::infinity();

template <int NIn, int NOut, class F>
std::shared_ptr<const LocalFunction> newton_local(F f, bool affine = false) {
  return std::make_shared<AutoDiffFunction<NIn, NOut, F>>(std::move(f), affine);
}

// x'' = u - k sin(x), x: 0 -> 1 at rest in T = 1, min integral u^2 (k = 0: a double integrator,
// whose answer is x = 3 t^2 - 2 t^3, u = 6 - 12 t).
OptimalControlProblem newton_swing(double k) {
  OptimalControlProblem p;
  p.states = 2;
  p.controls = 1;
  p.duration = 1.0;
  p.dynamics = newton_local<3, 2>(
      [k](const auto& z, auto& y) {
        using std::sin;
        y << z[1], z[2] - k * sin(z[0]);
      },
      k == 0.0);
  p.running_cost = newton_local<3, 1>([](const auto& z, auto& y) { y[0] = z[2] * z[2]; });
  p.lower = Eigen::Vector3d::Constant(-kNoBound);
  p.upper = Eigen::Vector3d::Constant(kNoBound);
  p.initial_lower = Eigen::Vector3d(0, 0, -kNoBound);
  p.initial_upper = Eigen::Vector3d(0, 0, kNoBound);
  p.final_lower = Eigen::Vector3d(1, 0, -kNoBound);
  p.final_upper = Eigen::Vector3d(1, 0, kNoBound);
  return p;
}

Eigen::VectorXd newton_zero_guess(double) { return Eigen::Vector3d::Zero(); }

TEST(NewtonKkt, SolvesAQuadraticProgramInOneStep) {
  // Linear defects and a quadratic cost: the KKT conditions are linear, so the first Newton
  // step lands on the answer, which Hermite-Simpson represents exactly (cubic state, linear
  // control). Left: the roundoff of one sparse LU solve of a system of ~50 unknowns.
  CollocationOptions co;
  co.intervals = 8;
  CollocationNlp nlp(newton_swing(0.0), co);
  const SparseNlpResult r = solve_sparse_newton(nlp, nlp.variables_of(newton_zero_guess));
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  EXPECT_EQ(r.summary.iterations, 1);
  EXPECT_EQ(r.summary.message, "newton: converged");
  for (int pt = 0; pt < nlp.points(); ++pt) {
    const double t = nlp.time(pt);
    EXPECT_NEAR(r.x[pt * 3], 3 * t * t - 2 * t * t * t, 1e-12) << t;
    EXPECT_NEAR(r.x[pt * 3 + 2], 6 - 12 * t, 1e-11) << t;
  }
  EXPECT_NEAR(r.objective, 12.0, 1e-11);
}

TEST(NewtonKkt, AgreesWithIpoptOnANonlinearProblem) {
  // Two solvers of one discrete problem: both meet the KKT conditions to 1e-10, and the
  // problem is well conditioned (the reduced Hessian ~ 1), so their answers differ by ~1e-10.
  CollocationOptions co;
  co.intervals = 20;
  CollocationNlp a(newton_swing(3.0), co), b(newton_swing(3.0), co);
  const SparseNlpResult newton = solve_sparse_newton(a, a.variables_of(newton_zero_guess));
  const SparseNlpResult ipopt = solve_sparse_ipopt(b, b.variables_of(newton_zero_guess));
  ASSERT_TRUE(newton.summary.ok()) << newton.summary.message;
  ASSERT_TRUE(ipopt.summary.ok()) << ipopt.summary.message;
  EXPECT_GT(newton.summary.iterations, 1);  // nonlinear: more than one step
  EXPECT_LT((newton.x - ipopt.x).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(newton.objective, ipopt.objective, 1e-9 * ipopt.objective);
  EXPECT_LE(newton.max_violation, 1e-10);
}

TEST(NewtonKkt, AnActiveBoundIsLeftToIpopt) {
  // u <= 5 cuts the unconstrained answer (u(0) = 6): Newton, which ignores inactive-looking
  // bounds, must refuse its answer, and solve_sparse_nlp must then give Ipopt's, whose control
  // touches the bound.
  OptimalControlProblem p = newton_swing(0.0);
  p.upper[2] = 5.0;
  p.initial_upper[2] = 5.0;
  CollocationOptions co;
  co.intervals = 8;
  CollocationNlp nlp(p, co);
  const SparseNlpResult refused = solve_sparse_newton(nlp, nlp.variables_of(newton_zero_guess));
  EXPECT_FALSE(refused.summary.ok());
  EXPECT_NE(refused.summary.message.find("active at the answer"), std::string::npos) << refused.summary.message;
  const SparseNlpResult r = solve_sparse_nlp(nlp, nlp.variables_of(newton_zero_guess));
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  EXPECT_NE(r.summary.message.find("Ipopt Solve_Succeeded (newton: "), std::string::npos) << r.summary.message;
  EXPECT_NEAR(r.x[2], 5.0, 1e-7);  // u(0) on its bound, to Ipopt's bound relaxation
}

TEST(NewtonKkt, AnInequalityConstraintIsRefused) {
  // Newton's method here handles equalities only.
  OptimalControlProblem p = newton_swing(0.0);
  CollocationNlp nlp(p, CollocationOptions{4});
  struct WithInequality final : SparseNlp {
    CollocationNlp& inner;
    explicit WithInequality(CollocationNlp& n) : inner(n) {}
    int variables() const override { return inner.variables(); }
    int constraints() const override { return inner.constraints(); }
    void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
      inner.bounds(xl, xu, gl, gu);
      gu[0] = 1.0;
    }
    double objective(const Eigen::VectorXd& x) override { return inner.objective(x); }
    void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { inner.gradient(x, g); }
    void constraint_values(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { inner.constraint_values(x, g); }
    const std::vector<SparseEntry>& jacobian_structure() const override { return inner.jacobian_structure(); }
    void jacobian_values(const Eigen::VectorXd& x, double* v) override { inner.jacobian_values(x, v); }
    bool has_hessian() const override { return true; }
    const std::vector<SparseEntry>& hessian_structure() const override { return inner.hessian_structure(); }
    void hessian_values(const Eigen::VectorXd& x, double f, const Eigen::VectorXd& l, double* v) override {
      inner.hessian_values(x, f, l, v);
    }
  } nlp2(nlp);
  const SparseNlpResult r = solve_sparse_newton(nlp2, nlp.variables_of(newton_zero_guess));
  EXPECT_FALSE(r.summary.ok());
  EXPECT_EQ(r.summary.message, "newton: constraint 0 is an inequality");
}

TEST(NewtonKkt, TheSecondOrderCheckRefusesASaddle) {
  // x'' = u, rest at 0 at both ends, minimise integral (u^2 - c x^2): x = 0 is a KKT point for
  // every c, a strict minimum while c is below the first eigenvalue of d^4/dt^4 with clamped
  // ends, (4.7300407)^4 = 500.56 (the clamped beam), and a saddle above it. The check (band
  // Cholesky of H + rho J^T J) must accept it at c = 100 and refuse it at c = 2000, factors of
  // 5 and 4 from the threshold, well outside the discretisation's error at N = 20.
  for (const double c : {100.0, 2000.0}) {
    OptimalControlProblem p = newton_swing(0.0);
    p.running_cost = newton_local<3, 1>([c](const auto& z, auto& y) { y[0] = z[2] * z[2] - c * z[0] * z[0]; });
    p.final_lower = Eigen::Vector3d(0, 0, -kNoBound);
    p.final_upper = Eigen::Vector3d(0, 0, kNoBound);
    CollocationOptions co;
    co.intervals = 20;
    CollocationNlp nlp(p, co);
    const SparseNlpResult r = solve_sparse_newton(nlp, nlp.variables_of(newton_zero_guess));
    if (c < 500.0) {
      EXPECT_TRUE(r.summary.ok()) << r.summary.message;
    } else {
      EXPECT_FALSE(r.summary.ok());
      EXPECT_NE(r.summary.message.find("not a strict local minimum"), std::string::npos) << r.summary.message;
    }
  }
}

TEST(NewtonKkt, TheDescentAttemptAgreesWithIpopt) {
  // The regularised SQP on the l1 merit as the first attempt: it converges itself (no earlier
  // attempt named in the message) to the KKT point Ipopt finds, within 1e-8 as above.
  CollocationOptions co;
  co.intervals = 20;
  CollocationNlp a(newton_swing(3.0), co), b(newton_swing(3.0), co);
  SparseNlpOptions o;
  o.newton_descent_first = true;
  const SparseNlpResult newton = solve_sparse_newton(a, a.variables_of(newton_zero_guess), o);
  const SparseNlpResult ipopt = solve_sparse_ipopt(b, b.variables_of(newton_zero_guess));
  ASSERT_TRUE(newton.summary.ok()) << newton.summary.message;
  ASSERT_TRUE(ipopt.summary.ok()) << ipopt.summary.message;
  EXPECT_EQ(newton.summary.message, "newton: converged");
  EXPECT_LT((newton.x - ipopt.x).cwiseAbs().maxCoeff(), 1e-8);
}

}  // namespace
}  // namespace wristlab
