#pragma once
/// \file io/atomic_file.hpp
/// Outputs appear whole or not at all: written to a temporary file beside the target, then
/// renamed over it.

#include <functional>
#include <iosfwd>
#include <string>

namespace wristlab {

/// Calls `write` on a stream to a temporary file next to `path`, flushes it and renames it to
/// `path`. If `write` throws or the stream fails, the temporary file is removed, `path` is left
/// as it was, and the exception propagates (InputError for I/O failures). Creates missing
/// parent folders.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace wristlab
