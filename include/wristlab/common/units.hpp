#pragma once
/// \file common/units.hpp
/// Units at the edges: radians and SI inside, degrees only where a key or column says so.

#include <numbers>

namespace wristlab {

/// Radians per degree.
inline constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace wristlab
