#include "wristlab/execution/distributed.hpp"

#include <gtest/gtest.h>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

TEST(Distributed, ShardSpecIsOneBasedAndChecked) {
  const WorkSlice s = parse_shard("2/8");
  EXPECT_EQ(s.part, 1u);
  EXPECT_EQ(s.parts, 8u);
  for (const char* bad : {"0/4", "5/4", "1/0", "x/2", "2", "1/2/3", "1/ 2"})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

TEST(Distributed, WithoutALauncherItIsOneProcess) {
  // The test binary is not started by mpirun: no MPI initialisation, rank 0 of 1.
  int argc = 0;
  char** argv = nullptr;
  MpiContext mpi(&argc, &argv);
  EXPECT_FALSE(mpi.active());
  EXPECT_EQ(mpi.rank(), 0);
  EXPECT_EQ(mpi.size(), 1);
  EXPECT_EQ(mpi.gather("abc"), std::vector<std::string>{"abc"});
}

}  // namespace
}  // namespace wristlab
