#pragma once
/// \file common/work_slice.hpp
/// Which part of a run's work items one process computes: an MPI rank's or a job-array task's
/// share. Item i goes to part i mod N, so that neighbouring targets, which cost about the
/// same, are spread over all parts.

#include <cstddef>

namespace wristlab {

/// Which slice of the work items this process computes.
struct WorkSlice {
  std::size_t part = 0;   ///< 0-based
  std::size_t parts = 1;  ///< >= 1
  bool owns(std::size_t item) const { return item % parts == part; }
};

}  // namespace wristlab
