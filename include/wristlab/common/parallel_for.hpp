#pragma once
/// \file common/parallel_for.hpp
/// The thread pool of the project: n independent work items on a few std::threads, with
/// progress reported from the calling thread. Used by the study runner and the analyses of
/// recordings; results are stored by item index, so they never depend on the thread count.

#include <cstddef>
#include <functional>

namespace wristlab {

/// Runs fn(0..n-1) on `threads` std::threads (the calling thread waits and calls `on_tick`
/// about every `tick_s` with the count finished so far). Exceptions from fn are the caller's
/// to prevent: fn must not throw. When `stop` returns true no further item starts.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& fn,
                  const std::function<void(std::size_t)>& on_tick = {}, double tick_s = 0.25,
                  const std::function<bool()>& stop = {});

}  // namespace wristlab
