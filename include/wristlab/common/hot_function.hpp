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
/// Elsewhere it is `flatten` alone, or nothing. Under AddressSanitizer it is nothing: the
/// instrumented, fully inlined body takes GCC tens of minutes to compile, and the sanitizer
/// build checks memory, not speed.

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WRISTLAB_ADDRESS_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define WRISTLAB_ADDRESS_SANITIZER 1
#endif

#if defined(WRISTLAB_ADDRESS_SANITIZER)
#define WRISTLAB_HOT_FUNCTION
#elif defined(__GNUC__) && defined(__x86_64__) && defined(__linux__)
#define WRISTLAB_HOT_FUNCTION [[gnu::flatten, gnu::target_clones("avx", "default")]]
#elif defined(__GNUC__)
#define WRISTLAB_HOT_FUNCTION [[gnu::flatten]]
#else
#define WRISTLAB_HOT_FUNCTION
#endif
