#pragma once
/// \file common/units.hpp
/// Units shared by every module. Angles are radians inside the code; degrees appear only at the
/// edges (configs, files, reports, the command line) and are converted with kDeg.

#include <numbers>

namespace wristlab {

/// Radians per degree, pi / 180: an angle in degrees times kDeg is in radians, an angle in
/// radians divided by kDeg is in degrees.
inline constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace wristlab
