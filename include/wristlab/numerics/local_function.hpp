#pragma once
/// \file numerics/local_function.hpp
/// A smooth vector function y = f(z) of a few variables with its first and second derivatives,
/// the building block of the sparse NLPs (numerics/sparse_nlp.hpp) and of the collocation
/// transcription (numerics/collocation.hpp): every nonlinear function there depends on the
/// variables of one point in time only, so its derivatives are small dense blocks.
///
/// AutoDiffFunction makes one from a functor written once for any scalar type: the values in
/// double, the Jacobian by forward-mode automatic differentiation (Eigen's AutoDiffScalar with
/// a fixed-size derivative vector, no heap allocation) and the Hessians by AD nested in AD.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <utility>

namespace wristlab {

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
/// callable for S = double and for Eigen::AutoDiffScalar types (a generic lambda does). With
/// SecondOrder false the Hessian is not provided and the functor is never instantiated for the
/// nested type (for functors whose own scalar code is AD already, e.g. a time derivative).
template <int NIn, int NOut, class F, bool SecondOrder = true>
class AutoDiffFunction final : public LocalFunction {
 public:
  using First = Eigen::AutoDiffScalar<Eigen::Matrix<double, NIn, 1>>;
  using Second = Eigen::AutoDiffScalar<Eigen::Matrix<First, NIn, 1>>;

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
    for (int i = 0; i < NIn; ++i) za[i] = First(z[i], NIn, i);
    Eigen::Matrix<First, NOut, 1> ya;
    f_(za, ya);
    Eigen::Map<Eigen::Matrix<double, NOut, NIn>> J(jacobian);
    for (int r = 0; r < NOut; ++r) {
      y[r] = ya[r].value();
      // A result that does not depend on z has an empty derivative vector.
      if (ya[r].derivatives().size() == NIn) J.row(r) = ya[r].derivatives().transpose();
      else J.row(r).setZero();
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
      return nested_hessian(z, weights, H);
    }
  }

 private:
  bool nested_hessian(const double* z, const double* weights,
                      Eigen::Map<Eigen::Matrix<double, NIn, NIn>>& H) const {
    Eigen::Matrix<Second, NIn, 1> za;
    for (int i = 0; i < NIn; ++i) {
      za[i].value() = First(z[i], NIn, i);
      za[i].derivatives() = Eigen::Matrix<First, NIn, 1>::Zero();
      za[i].derivatives()[i] = First(1.0, Eigen::Matrix<double, NIn, 1>::Zero());
    }
    Eigen::Matrix<Second, NOut, 1> ya;
    f_(za, ya);
    H.setZero();
    for (int r = 0; r < NOut; ++r) {
      if (weights[r] == 0.0 || ya[r].derivatives().size() != NIn) continue;
      for (int j = 0; j < NIn; ++j) {
        const auto& d = ya[r].derivatives()[j].derivatives();
        if (d.size() == NIn) H.col(j) += weights[r] * d;
      }
    }
    H = 0.5 * (H + H.transpose()).eval();  // exact up to roundoff; make it exactly symmetric
    return true;
  }

  F f_;
  bool affine_;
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
