#pragma once
/// \file numerics/quadrature.hpp
/// Numerical integration rules.

#include <vector>

namespace wristlab {

/// Gauss-Legendre nodes and weights of n points on [-1, 1] (Newton on the Legendre polynomial
/// P_n): exact for polynomials of degree up to 2n - 1. n >= 1.
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace wristlab
