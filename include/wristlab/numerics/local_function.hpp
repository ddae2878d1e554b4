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
/// AffineTailFunction and SquaredResidualFunction take second derivatives over the inputs a
/// function is nonlinear in only, given the coefficient of the inputs it is affine in (issue
/// 25: min_torque's inverse dynamics are affine in qddot, min_torque_change's acceleration in
/// tau); InputSquaresFunction is a constant quadratic in closed form.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <utility>
#include <vector>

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

/// y = f(z) in plain doubles, for an evaluation without derivatives: f(z, y) with Eigen vectors
/// of sizes NIn and NOut.
template <int NIn, int NOut, class F>
void evaluate_values(const F& f, const double* z, double* y) {
  const Eigen::Matrix<double, NIn, 1> zd = Eigen::Map<const Eigen::Matrix<double, NIn, 1>>(z);
  Eigen::Matrix<double, NOut, 1> yd;
  f(zd, yd);
  for (int r = 0; r < NOut; ++r) y[r] = yd[r];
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
      evaluate_values<NIn, NOut>(f_, z, y);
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

namespace local_function_detail {

/// z's first NNonlinear entries seeded as the variables of the dual type D, the rest constants.
template <class D, int NIn, int NNonlinear>
Eigen::Matrix<D, NIn, 1> seed_head(const double* z) {
  Eigen::Matrix<D, NIn, 1> za;
  for (int i = 0; i < NIn; ++i) za[i] = i < NNonlinear ? D::variable(z[i], i) : D(z[i]);
  return za;
}

/// A(x) and its derivatives over x, for the affine inputs' coefficient functor.
template <int NNonlinear, int NOut, int NAffine, class A>
Eigen::Matrix<Dual<NNonlinear>, NOut, NAffine> coefficient_with_derivatives(const A& a, const double* z) {
  Eigen::Matrix<Dual<NNonlinear>, NNonlinear, 1> x;
  for (int i = 0; i < NNonlinear; ++i) x[i] = Dual<NNonlinear>::variable(z[i], i);
  Eigen::Matrix<Dual<NNonlinear>, NOut, NAffine> coefficient;
  a(x, coefficient);
  return coefficient;
}

/// A(x) in double.
template <int NNonlinear, int NOut, int NAffine, class A>
Eigen::Matrix<double, NOut, NAffine> coefficient_value(const A& a, const double* z) {
  const Eigen::Matrix<double, NNonlinear, 1> x = Eigen::Map<const Eigen::Matrix<double, NNonlinear, 1>>(z);
  Eigen::Matrix<double, NOut, NAffine> coefficient;
  a(x, coefficient);
  return coefficient;
}

}  // namespace local_function_detail

/// y = f(z) for z = (x, u), x the first NNonlinear inputs, u the other NIn - NNonlinear, with f
/// affine in u: f(x, u) = A(x) u + b(x). From the functor `f(const Eigen::Matrix<S, NIn, 1>& z,
/// Eigen::Matrix<S, NOut, 1>& y)` (called for S = double, Dual<NNonlinear> and
/// Dual2<NNonlinear>, u as constants) and the functor `a(const Eigen::Matrix<S, NNonlinear, 1>& x,
/// Eigen::Matrix<S, NOut, NIn - NNonlinear>& A)` giving A(x) = df/du (S = double and
/// Dual<NNonlinear>). The derivatives, over the NNonlinear inputs only:
///
///     df/dz = [ df/dx, A(x) ],
///     sum_i w_i d2f_i/dz2 = [ sum_i w_i d2f_i/dx2   d(A^T w)/dx ]
///                           [ (d(A^T w)/dx)^T       0           ]
///
/// the same numbers as AutoDiffFunction<NIn, NOut> to roundoff at about (NNonlinear / NIn)^2 of
/// its second-order work (for min_torque_change's dynamics 6 of 9 inputs: 21 packed Hessian
/// entries a dual number where AutoDiffFunction carries 45).
template <int NIn, int NOut, int NNonlinear, class F, class A>
class AffineTailFunction final : public LocalFunction {
 public:
  static constexpr int kAffine = NIn - NNonlinear;
  static_assert(NNonlinear >= 1 && NNonlinear < NIn, "NNonlinear must be in [1, NIn)");

  AffineTailFunction(F f, A a) : f_(std::move(f)), a_(std::move(a)) {}
  int inputs() const override { return NIn; }
  int outputs() const override { return NOut; }

  void evaluate(const double* z, double* y, double* jacobian) const override {
    if (!jacobian) {
      evaluate_values<NIn, NOut>(f_, z, y);
      return;
    }
    using D = Dual<NNonlinear>;
    const Eigen::Matrix<D, NIn, 1> za = local_function_detail::seed_head<D, NIn, NNonlinear>(z);
    Eigen::Matrix<D, NOut, 1> ya;
    f_(za, ya);
    Eigen::Map<Eigen::Matrix<double, NOut, NIn>> J(jacobian);
    for (int r = 0; r < NOut; ++r) {
      y[r] = ya[r].value;
      J.row(r).template head<NNonlinear>() = ya[r].derivative.template head<NNonlinear>().matrix().transpose();
    }
    J.template rightCols<kAffine>() = local_function_detail::coefficient_value<NNonlinear, NOut, kAffine>(a_, z);
  }

  bool weighted_hessian(const double* z, const double* weights, double* hessian) const override {
    using D2 = Dual2<NNonlinear>;
    const Eigen::Matrix<D2, NIn, 1> za = local_function_detail::seed_head<D2, NIn, NNonlinear>(z);
    Eigen::Matrix<D2, NOut, 1> ya;
    f_(za, ya);
    typename D2::Packed sum = D2::Packed::Zero();
    for (int r = 0; r < NOut; ++r)
      if (weights[r] != 0.0) sum += weights[r] * ya[r].hessian;
    Eigen::Map<Eigen::Matrix<double, NIn, NIn>> H(hessian);
    H.setZero();
    Eigen::Matrix<double, NNonlinear, NNonlinear> xx;
    unpack_symmetric<NNonlinear>(sum, xx);
    H.template topLeftCorner<NNonlinear, NNonlinear>() = xx;
    // The mixed block: d/dx of sum_i w_i A_ij(x).
    const auto coefficient = local_function_detail::coefficient_with_derivatives<NNonlinear, NOut, kAffine>(a_, z);
    for (int j = 0; j < kAffine; ++j) {
      Eigen::Matrix<double, NNonlinear, 1> d = Eigen::Matrix<double, NNonlinear, 1>::Zero();
      for (int r = 0; r < NOut; ++r)
        if (weights[r] != 0.0) d += weights[r] * coefficient(r, j).derivative.template head<NNonlinear>().matrix();
      H.col(NNonlinear + j).template head<NNonlinear>() = d;
      H.row(NNonlinear + j).template head<NNonlinear>() = d.transpose();
    }
    return true;
  }

 private:
  F f_;
  A a_;
};

/// L(z) = |r(z)|^2 (one output) for a residual r of NRes entries that is affine in its last
/// NIn - NNonlinear inputs u, r(x, u) = A(x) u + b(x), from the functors of AffineTailFunction
/// (`r` for double, Dual<NNonlinear> and Dual2<NNonlinear>; `a` giving A(x) = dr/du). The
/// Hessian is 2 J^T J + 2 sum_i r_i d^2 r_i / dz^2, J = [dr/dx, A(x)], the second term's
/// (x, x) block from one evaluation of r in Dual2<NNonlinear> (u constant), its (x, u) block
/// d(A^T r)/dx (r held) from A(x) in Dual<NNonlinear>, its (u, u) block zero: the same numbers
/// as AutoDiffFunction on |r|^2 to roundoff, with second derivatives over x alone.
template <int NIn, int NRes, int NNonlinear, class F, class A>
class SquaredResidualFunction final : public LocalFunction {
 public:
  static constexpr int kAffine = NIn - NNonlinear;
  static_assert(NNonlinear >= 1 && NNonlinear < NIn, "NNonlinear must be in [1, NIn)");

  SquaredResidualFunction(F f, A a) : f_(std::move(f)), a_(std::move(a)) {}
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
    using D = Dual<NNonlinear>;
    const Eigen::Matrix<D, NIn, 1> za = local_function_detail::seed_head<D, NIn, NNonlinear>(z);
    Eigen::Matrix<D, NRes, 1> r;
    f_(za, r);
    const Eigen::Matrix<double, NRes, kAffine> Au = local_function_detail::coefficient_value<NNonlinear, NRes, kAffine>(a_, z);
    Eigen::Map<Eigen::Matrix<double, 1, NIn>> g(jacobian);
    g.setZero();
    y[0] = 0.0;
    for (int k = 0; k < NRes; ++k) {
      y[0] += r[k].value * r[k].value;
      g.template head<NNonlinear>() += 2.0 * r[k].value * r[k].derivative.template head<NNonlinear>().matrix().transpose();
      g.template tail<kAffine>() += 2.0 * r[k].value * Au.row(k);
    }
  }

  bool weighted_hessian(const double* z, const double* weights, double* hessian) const override {
    using D2 = Dual2<NNonlinear>;
    const Eigen::Matrix<D2, NIn, 1> za = local_function_detail::seed_head<D2, NIn, NNonlinear>(z);
    Eigen::Matrix<D2, NRes, 1> r;
    f_(za, r);
    const auto coefficient = local_function_detail::coefficient_with_derivatives<NNonlinear, NRes, kAffine>(a_, z);
    Eigen::Matrix<double, NRes, NIn> J;
    typename D2::Packed C = D2::Packed::Zero();  // sum r_k Hess_xx r_k
    for (int k = 0; k < NRes; ++k) {
      J.row(k).template head<NNonlinear>() = r[k].gradient.matrix().transpose();
      for (int j = 0; j < kAffine; ++j) J(k, NNonlinear + j) = coefficient(k, j).value;
      C += r[k].value * r[k].hessian;
    }
    Eigen::Map<Eigen::Matrix<double, NIn, NIn>> H(hessian);
    H.setZero();
    Eigen::Matrix<double, NNonlinear, NNonlinear> xx;
    unpack_symmetric<NNonlinear>(C, xx);
    H.template topLeftCorner<NNonlinear, NNonlinear>() = xx;
    for (int j = 0; j < kAffine; ++j) {  // sum_k r_k d2 r_k / dx du_j = d/dx sum_k r_k A_kj(x)
      Eigen::Matrix<double, NNonlinear, 1> d = Eigen::Matrix<double, NNonlinear, 1>::Zero();
      for (int k = 0; k < NRes; ++k) d += r[k].value * coefficient(k, j).derivative.template head<NNonlinear>().matrix();
      H.col(NNonlinear + j).template head<NNonlinear>() = d;
      H.row(NNonlinear + j).template head<NNonlinear>() = d.transpose();
    }
    H = weights[0] * 2.0 * (J.transpose() * J + H);
    return true;
  }

 private:
  F f_;
  A a_;
};

/// L(z) = sum of the squares of the inputs `rows` (a constant quadratic, e.g. a control's
/// |u|^2): its gradient and Hessian in closed form, without dual numbers.
template <int NIn>
class InputSquaresFunction final : public LocalFunction {
 public:
  /// `rows`: the indices of the squared inputs, each in [0, NIn).
  explicit InputSquaresFunction(std::vector<int> rows) : rows_(std::move(rows)) {}
  int inputs() const override { return NIn; }
  int outputs() const override { return 1; }
  void evaluate(const double* z, double* y, double* jacobian) const override {
    y[0] = 0.0;
    for (int i : rows_) y[0] += z[i] * z[i];
    if (!jacobian) return;
    std::fill(jacobian, jacobian + NIn, 0.0);
    for (int i : rows_) jacobian[i] = 2.0 * z[i];
  }
  bool weighted_hessian(const double*, const double* weights, double* hessian) const override {
    std::fill(hessian, hessian + NIn * NIn, 0.0);
    for (int i : rows_) hessian[i * NIn + i] = 2.0 * weights[0];
    return true;
  }

 private:
  std::vector<int> rows_;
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
