#include "wristlab/common/parallel_for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace wristlab {
namespace {

TEST(ParallelFor, RunsEveryItemExactlyOnceWhateverTheThreadCount) {
  for (int threads : {0, 1, 2, 7, 100}) {
    for (std::size_t n : {0u, 1u, 5u, 1000u}) {
      std::vector<std::atomic<int>> runs(n);
      std::vector<std::size_t> ticks;  // on_tick runs on the calling thread only
      parallel_for(n, threads, [&](std::size_t i) { ++runs[i]; },
                   [&](std::size_t done) { ticks.push_back(done); }, 0.001);
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(runs[i].load(), 1) << i << " of " << n;
      for (std::size_t k = 0; k < ticks.size(); ++k) {
        EXPECT_LE(ticks[k], n);
        if (k > 0) {
          EXPECT_GE(ticks[k], ticks[k - 1]) << "progress never goes back";
        }
      }
    }
  }
}

TEST(ParallelFor, NoItemStartsOnceStopIsRequested) {
  std::atomic<int> started{0};
  parallel_for(1000, 2, [&](std::size_t) { ++started; }, {}, 0.25,
               [&] { return started.load() >= 10; });
  // Each of the two workers may have passed the stop test just before the tenth item started.
  EXPECT_GE(started.load(), 10);
  EXPECT_LE(started.load(), 12);
}

}  // namespace
}  // namespace wristlab
