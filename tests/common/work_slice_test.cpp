#include "wristlab/common/work_slice.hpp"

#include <gtest/gtest.h>

namespace wristlab {
namespace {

TEST(WorkSlice, SlicesPartitionTheItems) {
  // Every item belongs to exactly one of the N parts.
  for (std::size_t n : {1u, 2u, 3u, 7u}) {
    for (std::size_t item = 0; item < 100; ++item) {
      int owners = 0;
      for (std::size_t part = 0; part < n; ++part) owners += WorkSlice{part, n}.owns(item);
      EXPECT_EQ(owners, 1);
    }
  }
}

}  // namespace
}  // namespace wristlab
