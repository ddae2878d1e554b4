#pragma once
/// \file numerics/dual2.hpp
/// Dual2<N>: a second-order forward-mode dual number (a truncated Taylor expansion) with a fixed
/// number of seeded inputs: the value, its gradient and its Hessian with respect to N inputs,
/// propagated together in one evaluation of a function written once for any scalar type
/// (model/dynamics_kernel.hpp). It is what numerics/local_function.hpp uses for the Hessians of
/// a transcription, in place of Eigen's AutoDiffScalar nested in itself: a plain struct whose
/// operators inline into straight-line loops over fixed-size arrays, and which keeps only the
/// N (N + 1) / 2 entries of the symmetric Hessian, where the nested type keeps N^2 and builds
/// expression templates of expression templates.
///
/// The rules, for f(a, b) with gradients a', b' and Hessians a'', b'':
///     (a b)'' = a'' b + b'' a + a' b'^T + b' a'^T,
///     g(a)''  = g'(a) a'' + g''(a) a' a'^T,
/// and a / b = a * (1 / b). Only what the kernels use is defined (as in numerics/dual.hpp).

#include <Eigen/Core>
#include <cmath>

namespace wristlab {

/// value + sum_i gradient[i] e_i + 1/2 sum_ij hessian(i, j) e_i e_j, e_i the seeded inputs.
template <int N>
struct Dual2 {
  static_assert(N > 0, "Dual2<N> needs at least one input");
  /// Entries of the packed Hessian: the upper triangle by columns, (i, j) with i <= j at
  /// j (j + 1) / 2 + i.
  static constexpr int kPacked = N * (N + 1) / 2;
  using Gradient = Eigen::Array<double, N, 1>;
  using Packed = Eigen::Array<double, kPacked, 1>;
  double value = 0.0;
  Gradient gradient = Gradient::Zero();  ///< d value / d input_i
  Packed hessian = Packed::Zero();       ///< d^2 value / d input_i d input_j, packed

  Dual2() = default;
  /// A constant: all derivatives zero (implicit, like a double in a formula).
  Dual2(double v) : value(v) {}  // NOLINT(google-explicit-constructor)
  Dual2(double v, const Gradient& g, const Packed& h) : value(v), gradient(g), hessian(h) {}
  /// The input `index` of value v: gradient e_index, Hessian zero.
  static Dual2 variable(double v, int index) {
    Dual2 x(v);
    x.gradient[index] = 1.0;
    return x;
  }
  /// The Hessian entry (i, j), either order.
  double second(int i, int j) const { return i <= j ? hessian[j * (j + 1) / 2 + i] : hessian[i * (i + 1) / 2 + j]; }

  Dual2& operator+=(const Dual2& b) {
    value += b.value;
    gradient += b.gradient;
    hessian += b.hessian;
    return *this;
  }
  Dual2& operator-=(const Dual2& b) {
    value -= b.value;
    gradient -= b.gradient;
    hessian -= b.hessian;
    return *this;
  }
  Dual2& operator*=(const Dual2& b) { return *this = *this * b; }
  Dual2& operator/=(const Dual2& b) { return *this = *this / b; }
  Dual2& operator+=(double b) { return value += b, *this; }
  Dual2& operator-=(double b) { return value -= b, *this; }
  Dual2& operator*=(double b) {
    value *= b;
    gradient *= b;
    hessian *= b;
    return *this;
  }
  Dual2& operator/=(double b) { return *this *= 1.0 / b; }

  friend Dual2 operator-(const Dual2& a) { return Dual2(-a.value, -a.gradient, -a.hessian); }
  friend Dual2 operator+(const Dual2& a) { return a; }

  friend Dual2 operator+(Dual2 a, const Dual2& b) { return a += b; }
  friend Dual2 operator-(Dual2 a, const Dual2& b) { return a -= b; }
  friend Dual2 operator*(const Dual2& a, const Dual2& b) {
    Dual2 r(a.value * b.value, a.gradient * b.value + b.gradient * a.value, a.hessian * b.value + b.hessian * a.value);
    r.add_symmetric_outer(a.gradient, b.gradient);
    return r;
  }
  friend Dual2 operator/(const Dual2& a, const Dual2& b) { return a * b.reciprocal(); }

  friend Dual2 operator+(Dual2 a, double b) { return a += b; }
  friend Dual2 operator+(double a, Dual2 b) { return b += a; }
  friend Dual2 operator-(Dual2 a, double b) { return a -= b; }
  friend Dual2 operator-(double a, const Dual2& b) {
    Dual2 r = -b;
    r.value += a;
    return r;
  }
  friend Dual2 operator*(Dual2 a, double b) { return a *= b; }
  friend Dual2 operator*(double a, Dual2 b) { return b *= a; }
  friend Dual2 operator/(Dual2 a, double b) { return a /= b; }
  friend Dual2 operator/(double a, const Dual2& b) { return b.reciprocal() * a; }

  // Comparisons look at the values (the branches of a kernel follow the value).
  friend bool operator<(const Dual2& a, const Dual2& b) { return a.value < b.value; }
  friend bool operator>(const Dual2& a, const Dual2& b) { return a.value > b.value; }
  friend bool operator<=(const Dual2& a, const Dual2& b) { return a.value <= b.value; }
  friend bool operator>=(const Dual2& a, const Dual2& b) { return a.value >= b.value; }
  friend bool operator==(const Dual2& a, const Dual2& b) { return a.value == b.value; }
  friend bool operator!=(const Dual2& a, const Dual2& b) { return a.value != b.value; }
  friend bool operator<(const Dual2& a, double b) { return a.value < b; }
  friend bool operator>(const Dual2& a, double b) { return a.value > b; }
  friend bool operator<=(const Dual2& a, double b) { return a.value <= b; }
  friend bool operator>=(const Dual2& a, double b) { return a.value >= b; }
  friend bool operator<(double a, const Dual2& b) { return a < b.value; }
  friend bool operator>(double a, const Dual2& b) { return a > b.value; }

  friend Dual2 sin(const Dual2& x) {
    const double s = std::sin(x.value), c = std::cos(x.value);
    return x.chain(s, c, -s);
  }
  friend Dual2 cos(const Dual2& x) {
    const double s = std::sin(x.value), c = std::cos(x.value);
    return x.chain(c, -s, -c);
  }
  friend Dual2 exp(const Dual2& x) {
    const double e = std::exp(x.value);
    return x.chain(e, e, e);
  }
  friend Dual2 sqrt(const Dual2& x) {
    const double root = std::sqrt(x.value);
    const double d = 0.5 / root;
    return x.chain(root, d, -0.5 * d / x.value);
  }

 private:
  // hessian += u v^T + v u^T.
  void add_symmetric_outer(const Gradient& u, const Gradient& v) {
    int p = 0;
    for (int j = 0; j < N; ++j)
      for (int i = 0; i <= j; ++i, ++p) hessian[p] += u[i] * v[j] + u[j] * v[i];
  }
  // 1 / x: derivatives -1 / x^2 and 2 / x^3.
  Dual2 reciprocal() const {
    const double r = 1.0 / value;
    return chain(r, -r * r, 2.0 * r * r * r);
  }
  // f(x) from f(x.value), f'(x.value) and f''(x.value).
  Dual2 chain(double f, double df, double ddf) const {
    Dual2 r(f, gradient * df, hessian * df);
    int p = 0;
    for (int j = 0; j < N; ++j) {
      const double gj = ddf * gradient[j];
      for (int i = 0; i <= j; ++i, ++p) r.hessian[p] += gj * gradient[i];
    }
    return r;
  }
};

}  // namespace wristlab

namespace Eigen {
/// Dual2<N> as an Eigen scalar: a real, unvectorised type with the costs of a double.
template <int N>
struct NumTraits<wristlab::Dual2<N>> : NumTraits<double> {
  using Real = wristlab::Dual2<N>;
  using NonInteger = wristlab::Dual2<N>;
  using Nested = wristlab::Dual2<N>;
  using Literal = double;
  enum { RequireInitialization = 1 };
};
/// A double and a Dual2<N> in one Eigen expression (a constant matrix times a dual vector).
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<wristlab::Dual2<N>, double, BinOp> {
  using ReturnType = wristlab::Dual2<N>;
};
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<double, wristlab::Dual2<N>, BinOp> {
  using ReturnType = wristlab::Dual2<N>;
};
}  // namespace Eigen
