#include "wristlab/common/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace wristlab {

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& fn,
                  const std::function<void(std::size_t)>& on_tick, double tick_s,
                  const std::function<bool()>& stop) {
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1,
                                                      std::max<std::size_t>(n, 1));
  std::atomic<std::size_t> next{0}, done{0}, running{workers};
  std::mutex m;
  std::condition_variable cv;
  auto work = [&] {
    for (std::size_t i = next++; i < n && !(stop && stop()); i = next++) {
      fn(i);
      ++done;
    }
    if (--running == 0) {
      std::lock_guard<std::mutex> lock(m);
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers);
  for (std::size_t k = 0; k < workers; ++k) pool.emplace_back(work);
  {
    // The calling thread reports progress until every worker has finished.
    std::unique_lock<std::mutex> lock(m);
    using Clock = std::chrono::steady_clock;
    const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(tick_s));
    while (running.load() > 0) {
      cv.wait_for(lock, tick, [&] { return running.load() == 0; });
      if (on_tick) on_tick(done.load());
    }
  }
  for (std::thread& t : pool) t.join();
}

}  // namespace wristlab
