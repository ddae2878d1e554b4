#pragma once
/// \file numerics/random.hpp
/// Reproducible random draws: one engine per work item, seeded from (seed, item), and draws
/// from the engine's raw output only, so that a sample is the same whatever the standard
/// library, the thread count or the process that computes it.

#include <cmath>
#include <cstdint>
#include <random>

namespace wristlab {

/// SplitMix64: decorrelates the per-item seeds derived from (seed, item).
inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// The engine of work item `item` of a set seeded with `seed`.
inline std::mt19937_64 item_engine(std::uint64_t seed, std::uint64_t item) {
  return std::mt19937_64(splitmix(seed ^ splitmix(item + 1)));
}

/// Uniform on (0, 1) from 53 random bits (never 0, so that log() is finite).
inline double uniform01(std::mt19937_64& g) { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; }

/// Standard normal by Box-Muller (one draw per pair of uniforms).
inline double standard_normal(std::mt19937_64& g) {
  const double u1 = uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace wristlab
