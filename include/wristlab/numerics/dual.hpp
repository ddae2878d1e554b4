#pragma once
/// \file numerics/dual.hpp
/// Dual<N>: a forward-mode dual number with a fixed number of derivatives, a value and its
/// gradient with respect to N seeded inputs, for the templated kernels (model/dynamics_kernel.hpp)
/// in the hot loops of an optimisation. It is a plain struct whose operators inline into
/// straight-line code, the derivatives in pairs of SIMD lanes, where Eigen's AutoDiffScalar
/// (unsupported/Eigen/AutoDiff) builds expression templates that, inside Eigen's own products,
/// are evaluated by out-of-line loops over one lane at a time.
///
/// Each operator computes the value and the derivatives by the same formula, in the same
/// order, as AutoDiffScalar<Matrix<double, N, 1>>, so a kernel gives bit for bit the same
/// numbers with either type (e.g. a / b: derivatives (a' b - b' a) * (1 / b^2), not
/// (a' - b' a / b) / b). Only what the kernels use is defined.

#include <Eigen/Core>
#include <cmath>

namespace wristlab {

/// value + sum_i derivative[i] e_i, e_i the seeded directions.
template <int N>
struct Dual {
  static_assert(N > 0, "Dual<N> needs at least one derivative");
  /// Lanes stored: N rounded up to even, so that they pair in SIMD registers. A padding lane
  /// starts at zero, carries no meaning and is never read.
  static constexpr int kLanes = (N + 1) / 2 * 2;
  using Lanes = Eigen::Array<double, kLanes, 1>;
  double value = 0.0;
  Lanes derivative = Lanes::Zero();  ///< d value / d input_i, i < N

  Dual() = default;
  /// A constant: all derivatives zero (implicit, like a double in a formula).
  Dual(double v) : value(v) {}  // NOLINT(google-explicit-constructor)
  /// A value and its derivatives.
  Dual(double v, const Lanes& d) : value(v), derivative(d) {}
  /// The input `index` of value v: derivative e_index.
  static Dual variable(double v, int index) {
    Dual x(v);
    x.derivative[index] = 1.0;
    return x;
  }

  Dual& operator+=(const Dual& b) { return *this = *this + b; }
  Dual& operator-=(const Dual& b) { return *this = *this - b; }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }
  Dual& operator+=(double b) { return value += b, *this; }
  Dual& operator-=(double b) { return value -= b, *this; }
  Dual& operator*=(double b) { return *this = *this * b; }
  Dual& operator/=(double b) { return *this = *this / b; }

  friend Dual operator-(const Dual& a) {
    return Dual(-a.value, -a.derivative);
  }
  friend Dual operator+(const Dual& a) { return a; }

  friend Dual operator+(const Dual& a, const Dual& b) {
    return Dual(a.value + b.value, a.derivative + b.derivative);
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    return Dual(a.value - b.value, a.derivative - b.derivative);
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    return Dual(a.value * b.value, a.derivative * b.value + b.derivative * a.value);
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    const double inverse_square = 1.0 / (b.value * b.value);
    return Dual(a.value / b.value, (a.derivative * b.value - b.derivative * a.value) * inverse_square);
  }

  friend Dual operator+(const Dual& a, double b) {
    Dual r = a;
    r.value += b;
    return r;
  }
  friend Dual operator+(double a, const Dual& b) { return b + a; }
  friend Dual operator-(const Dual& a, double b) {
    Dual r = a;
    r.value -= b;
    return r;
  }
  friend Dual operator-(double a, const Dual& b) {
    Dual r = -b;
    r.value = a - b.value;
    return r;
  }
  friend Dual operator*(const Dual& a, double b) {
    return Dual(a.value * b, a.derivative * b);
  }
  friend Dual operator*(double a, const Dual& b) { return b * a; }
  friend Dual operator/(const Dual& a, double b) {
    return Dual(a.value / b, a.derivative * (1.0 / b));
  }
  friend Dual operator/(double a, const Dual& b) {
    return Dual(a / b.value, b.derivative * (-a / (b.value * b.value)));
  }

  // Comparisons look at the values (the branches of a kernel follow the value).
  friend bool operator<(const Dual& a, const Dual& b) { return a.value < b.value; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.value > b.value; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.value <= b.value; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.value >= b.value; }
  friend bool operator==(const Dual& a, const Dual& b) { return a.value == b.value; }
  friend bool operator!=(const Dual& a, const Dual& b) { return a.value != b.value; }
  friend bool operator<(const Dual& a, double b) { return a.value < b; }
  friend bool operator>(const Dual& a, double b) { return a.value > b; }
  friend bool operator<=(const Dual& a, double b) { return a.value <= b; }
  friend bool operator>=(const Dual& a, double b) { return a.value >= b; }
  friend bool operator<(double a, const Dual& b) { return a < b.value; }
  friend bool operator>(double a, const Dual& b) { return a > b.value; }

  friend Dual sin(const Dual& x) { return x.chain(std::sin(x.value), std::cos(x.value)); }
  friend Dual cos(const Dual& x) { return x.chain(std::cos(x.value), -std::sin(x.value)); }
  friend Dual exp(const Dual& x) {
    const double e = std::exp(x.value);
    return x.chain(e, e);
  }
  friend Dual sqrt(const Dual& x) {
    const double root = std::sqrt(x.value);
    return x.chain(root, 0.5 / root);
  }

 private:
  // f(x) from f(x.value) and f'(x.value).
  Dual chain(double f, double df) const {
    return Dual(f, derivative * df);
  }
};

}  // namespace wristlab

namespace Eigen {
/// Dual<N> as an Eigen scalar: a real, unvectorised type with the costs of a double (the costs
/// of AutoDiffScalar, so that Eigen unrolls and sums products in the same order).
template <int N>
struct NumTraits<wristlab::Dual<N>> : NumTraits<double> {
  using Real = wristlab::Dual<N>;
  using NonInteger = wristlab::Dual<N>;
  using Nested = wristlab::Dual<N>;
  using Literal = double;
  enum { RequireInitialization = 1 };
};
/// A double and a Dual<N> in one Eigen expression (a constant times a dual vector).
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<wristlab::Dual<N>, double, BinOp> {
  using ReturnType = wristlab::Dual<N>;
};
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<double, wristlab::Dual<N>, BinOp> {
  using ReturnType = wristlab::Dual<N>;
};
}  // namespace Eigen
