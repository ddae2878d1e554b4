#pragma once
/// \file numerics/random.hpp
/// Seeded random streams that give the same numbers on every standard library, thread and
/// process: an item of a study derives its own stream from (seed, index, ...) by SplitMix64,
/// so a split of the items over threads, processes or MPI ranks draws the same numbers.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace wristlab {

/// SplitMix64's finaliser: decorrelates seeds derived from consecutive integers.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// The seed of sub-stream `index` of stream `seed` (e.g. the trial k of item i:
/// derive_seed(derive_seed(seed, i), k)).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t index) {
  return splitmix64(seed ^ splitmix64(index + 1));
}

/// A stream of uniform and standard normal numbers from a 64-bit Mersenne twister, drawn from
/// its raw output (53-bit uniforms, Box-Muller normals) so that the numbers do not depend on
/// the standard library's distributions.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}
  /// Uniform on (0, 1).
  double uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  /// An integer uniform on [0, n), n >= 1 (by rejection, unbiased).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return x % n;
  }
  /// Standard normal (Box-Muller, one of the pair).
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace wristlab
