#pragma once
/// \file model/subject_sampling.hpp
/// Monte Carlo subjects: parameter sets drawn from distributions, seeded, reproducible sample by
/// sample (sample k depends only on the seed and k, not on how many threads or ranks draw).

#include <cstdint>
#include <string>
#include <vector>

#include "wristlab/model/parameters.hpp"
#include "wristlab/common/options.hpp"

namespace wristlab {

/// How one parameter (or *_scale factor) is drawn.
struct ParameterDraw {
  enum class Kind {
    kNormal,     ///< a = mean, b = standard deviation
    kLognormal,  ///< a = median, b = standard deviation of the natural log (> 0)
    kUniform,    ///< a = low, b = high
  };
  std::string key;  ///< "K_aa" (the value) or "K_aa_scale" (a factor on the base value)
  Kind kind = Kind::kNormal;
  double a = 0.0;
  double b = 0.0;
};

/// A Monte Carlo design over subjects.
struct MonteCarloDesign {
  std::size_t samples = 100;  ///< subjects to draw; [1, 1e6]
  std::uint64_t seed = 1;     ///< the whole sample follows from it
  /// Each subject is first placed on the segment between the male and female presets,
  /// p = male + u (female - male), u ~ U(0, 1) shared by all parameters (so K stays positive
  /// definite as a convex combination); the draws then apply on top.
  bool between_presets = false;
  std::vector<ParameterDraw> draws;
  /// A drawn set that fails validate() (e.g. K not positive definite) is drawn again, at most
  /// this many times, then the design is refused.
  int max_redraws = 100;

  /// The keys of [sweep] kind = "monte_carlo" ([sweep.draws] is read beside them).
  template <class Fields>
  void fields(Fields& f) {
    f("samples", samples, Range{1, 1000000}, "", "subjects to draw");
    f("seed", seed, Range{0, 4611686018427387904.0}, "", "the whole sample follows from it");
    f("between_presets", between_presets, "place each subject between the male and female presets first");
    f("max_redraws", max_redraws, Range{0, 100000}, "", "redraws of an invalid parameter set before the design is refused");
  }
};

/// "" when valid, else what is wrong (key, value, rule).
std::string validate(const MonteCarloDesign& d);

/// Subject k of the design on top of `base` (k < samples). Throws InputError if no valid set
/// was drawn within max_redraws.
Parameters sample_subject(const Parameters& base, const MonteCarloDesign& d, std::size_t k);

/// All subjects, in order.
std::vector<Parameters> sample_subjects(const Parameters& base, const MonteCarloDesign& d);

}  // namespace wristlab
