#pragma once
// Shared by the libFuzzer harnesses (scripts/fuzz): a reader may refuse its input with an
// InputError and nothing else; any other exception, a crash, a sanitizer report or a broken
// property is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace wristlab::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A property of the reader that did not hold: abort, so libFuzzer keeps the input.
inline void require(bool property) {
  if (!property) std::abort();
}

}  // namespace wristlab::fuzz
