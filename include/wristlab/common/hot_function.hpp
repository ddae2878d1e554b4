#pragma once
/// \file common/hot_function.hpp
/// WRISTLAB_HOT_FUNCTION, for the definition of a function that an optimiser calls thousands
/// of times per prediction and whose body is templated arithmetic (a kernel on dual numbers):
///
/// - `flatten`: every call inside it is inlined, so that the small operators of a scalar type
///   and Eigen's fixed-size loops over it become straight-line code (GCC otherwise leaves
///   Eigen's assignment loops over a user-defined scalar out of line);
/// - on x86-64 Linux, a second copy for processors with AVX, picked at load time: the same
///   IEEE operations in three-operand (VEX) form, with fewer register copies. AVX has no fused
///   multiply-add (that is FMA, a separate extension, not enabled), so both copies round every
///   operation alike and give the same bits.
///
/// Elsewhere it is `flatten` alone, or nothing.

#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__)
#define WRISTLAB_HOT_FUNCTION [[gnu::flatten, gnu::target_clones("avx", "default")]]
#elif defined(__GNUC__)
#define WRISTLAB_HOT_FUNCTION [[gnu::flatten]]
#else
#define WRISTLAB_HOT_FUNCTION
#endif
