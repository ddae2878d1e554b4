#pragma once
/// \file numerics/local_function.hpp
/// A smooth vector function y = f(z) of a few variables with its first and second derivatives,
/// the building block of the sparse NLPs (numerics/sparse_nlp.hpp) and of the collocation
/// transcription (numerics/collocation.hpp): every nonlinear function there depends on the
/// variables of one point in time only, so its derivatives are small dense blocks.
///
/// AutoDiffFunction makes one from a functor written once for any scalar type: the values in
/// double, the Jacobian by forward-mode automatic differentiation (numerics/dual.hpp's Dual<N>,
/// the same numbers as Eigen's AutoDiffScalar at a lower cost) and the Hessians by a second-order dual
/// number (numerics/dual2.hpp: value, gradient and packed Hessian in one evaluation; it replaced
/// AutoDiffScalar nested in itself, which took 1.7x the instructions on min_torque).

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <utility>

#include "wristlab/numerics/dual.hpp"
#include "wristlab/numerics/dual2.hpp"

namespace wristlab {

/// The symmetric N x N matrix of a packed upper triangle (Dual2<N>::hessian's layout).
template <int N, class Packed, class Out>
void unpack_symmetric(const Packed& packed, Out& out) {
  int p = 0;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i <= j; ++i, ++p) out(i, j) = out(j, i) = packed[p];
}

/// y = f(z), z of size inputs(), y of size outputs(). Implementations are immutable and
/// thread-safe.
class LocalFunction {
 public:
  virtual ~LocalFunction() = default;
  virtual int inputs() const = 0;
  virtual int outputs() const = 0;
  /// y = f(z); when `jacobian` is not null also dy/dz into it (outputs x inputs, column-major).
  virtual void evaluate(const double* z, double* y, double* jacobian) const = 0;
  /// sum_i weights_i d^2 y_i / dz^2 (inputs x inputs, column-major, symmetric) into
  /// `hessian`. Returns false when the function has no second derivatives (the NLP then needs a
  /// quasi-Newton Hessian).
  virtual bool weighted_hessian(const double* z, const double* weights, double* hessian) const {
    (void)z, (void)weights, (void)hessian;
    return false;
  }
  /// True when f is affine (its Hessians are zero and need not be evaluated).
  virtual bool affine() const { return false; }
};

/// A LocalFunction from a functor `f(const Eigen::Matrix<S, NIn, 1>& z, Eigen::Matrix<S, NOut, 1>& y)`
/// callable for S = double, Dual and Dual2 (a generic lambda does). With
/// SecondOrder false the Hessian is not provided and the functor is never instantiated for the
/// Dual2 type (for functors whose own scalar code is AD already, e.g. a time derivative).
template <int NIn, int NOut, class F, bool SecondOrder = true>
class AutoDiffFunction final : public LocalFunction {
 public:
  using First = Dual<NIn>;
  using Second = Dual2<NIn>;

  explicit AutoDiffFunction(F f, bool is_affine = false) : f_(std::move(f)), affine_(is_affine) {}

  int inputs() const override { return NIn; }
  int outputs() const override { return NOut; }
  bool affine() const override { return affine_; }

  void evaluate(const double* z, double* y, double* jacobian) const override {
    if (!jacobian) {
      const Eigen::Matrix<double, NIn, 1> zd = Eigen::Map<const Eigen::Matrix<double, NIn, 1>>(z);
      Eigen::Matrix<double, NOut, 1> yd;
      f_(zd, yd);
      for (int r = 0; r < NOut; ++r) y[r] = yd[r];
      return;
    }
    Eigen::Matrix<First, NIn, 1> za;
    for (int i = 0; i < NIn; ++i) za[i] = First::variable(z[i], i);
    Eigen::Matrix<First, NOut, 1> ya;
    f_(za, ya);
    Eigen::Map<Eigen::Matrix<double, NOut, NIn>> J(jacobian);
    for (int r = 0; r < NOut; ++r) {
      y[r] = ya[r].value;
      J.row(r) = ya[r].derivative.template head<NIn>().matrix().transpose();
    }
  }

  bool weighted_hessian(const double* z, const double* weights, double* hessian) const override {
    Eigen::Map<Eigen::Matrix<double, NIn, NIn>> H(hessian);
    if (affine_) {
      H.setZero();
      return true;
    }
    if constexpr (!SecondOrder) {
      (void)z, (void)weights;
      return false;
    } else {
      return dual2_hessian(z, weights, H);
    }
  }

 private:
  bool dual2_hessian(const double* z, const double* weights,
                      Eigen::Map<Eigen::Matrix<double, NIn, NIn>>& H) const {
    Eigen::Matrix<Second, NIn, 1> za;
    for (int i = 0; i < NIn; ++i) za[i] = Second::variable(z[i], i);
    Eigen::Matrix<Second, NOut, 1> ya;
    f_(za, ya);
    typename Second::Packed sum = Second::Packed::Zero();
    for (int r = 0; r < NOut; ++r)
      if (weights[r] != 0.0) sum += weights[r] * ya[r].hessian;
    unpack_symmetric<NIn>(sum, H);
    return true;
  }

  F f_;
  bool affine_;
};

/// L(z) = |r(z)|^2 (one output) for a residual r of NRes entries that is affine in its last
/// NIn - NNonlinear inputs, from a functor `r(const Eigen::Matrix<S, NIn, 1>& z,
/// Eigen::Matrix<S, NRes, 1>& r)`. The Hessian is 2 J^T J + 2 sum_i r_i d^2 r_i / dz^2, both
/// terms from one evaluation of r in Dual2<NIn>: the same numbers as AutoDiffFunction on |r|^2
/// to roundoff, without the second derivatives of the squares. NNonlinear documents which
/// inputs r is nonlinear in (the affine inputs' own block of the second term is zero).
template <int NIn, int NRes, int NNonlinear, class F>
class SquaredResidualFunction final : public LocalFunction {
 public:
  using First = Dual<NIn>;
  using Second = Dual2<NIn>;
  static_assert(NNonlinear >= 1 && NNonlinear <= NIn, "NNonlinear must be in [1, NIn]");

  explicit SquaredResidualFunction(F f) : f_(std::move(f)) {}
  int inputs() const override { return NIn; }
  int outputs() const override { return 1; }

  void evaluate(const double* z, double* y, double* jacobian) const override {
    if (!jacobian) {
      const Eigen::Matrix<double, NIn, 1> zd = Eigen::Map<const Eigen::Matrix<double, NIn, 1>>(z);
      Eigen::Matrix<double, NRes, 1> r;
      f_(zd, r);
      y[0] = r.squaredNorm();
      return;
    }
    Eigen::Matrix<First, NIn, 1> za;
    for (int i = 0; i < NIn; ++i) za[i] = First::variable(z[i], i);
    Eigen::Matrix<First, NRes, 1> r;
    f_(za, r);
    Eigen::Map<Eigen::Matrix<double, 1, NIn>> g(jacobian);
    g.setZero();
    y[0] = 0.0;
    for (int k = 0; k < NRes; ++k) {
      y[0] += r[k].value * r[k].value;
      g += 2.0 * r[k].value * r[k].derivative.template head<NIn>().matrix().transpose();
    }
  }

  bool weighted_hessian(const double* z, const double* weights, double* hessian) const override {
    Eigen::Matrix<Second, NIn, 1> za;
    for (int i = 0; i < NIn; ++i) za[i] = Second::variable(z[i], i);
    Eigen::Matrix<Second, NRes, 1> r;
    f_(za, r);
    Eigen::Matrix<double, NRes, NIn> J;
    typename Second::Packed C = Second::Packed::Zero();  // sum r_k Hess r_k
    for (int k = 0; k < NRes; ++k) {
      J.row(k) = r[k].gradient.matrix().transpose();
      C += r[k].value * r[k].hessian;
    }
    Eigen::Map<Eigen::Matrix<double, NIn, NIn>> H(hessian);
    unpack_symmetric<NIn>(C, H);
    H = weights[0] * 2.0 * (J.transpose() * J + H);
    return true;
  }

 private:
  F f_;
};

/// AutoDiffFunction<NIn, NOut>(f) with the functor type deduced.
template <int NIn, int NOut, class F>
AutoDiffFunction<NIn, NOut, F> make_autodiff_function(F f, bool is_affine = false) {
  return AutoDiffFunction<NIn, NOut, F>(std::move(f), is_affine);
}

}  // namespace wristlab

namespace Eigen {
// A double times an AD scalar nested in AD (the directional derivatives some LocalFunctions
// take inside their own code): Eigen declares the mixed product only for an AD scalar's own
// real type, which for the nested type is the inner AD type, not double.
template <typename Inner, int R, int MR, typename BinOp>
struct ScalarBinaryOpTraits<double, AutoDiffScalar<Matrix<AutoDiffScalar<Inner>, R, 1, 0, MR, 1>>, BinOp> {
  using ReturnType = AutoDiffScalar<Matrix<AutoDiffScalar<Inner>, R, 1, 0, MR, 1>>;
};
template <typename Inner, int R, int MR, typename BinOp>
struct ScalarBinaryOpTraits<AutoDiffScalar<Matrix<AutoDiffScalar<Inner>, R, 1, 0, MR, 1>>, double, BinOp> {
  using ReturnType = AutoDiffScalar<Matrix<AutoDiffScalar<Inner>, R, 1, 0, MR, 1>>;
};
}  // namespace Eigen
