#pragma once
/// \file execution/distributed.hpp
/// Running one study over several processes: MPI ranks when started with mpirun (and built
/// with MPI), or slices of the work for a scheduler's job array (--shard I/N). Both split the
/// study's work items as WorkSlice does (common/work_slice.hpp).

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wristlab/common/work_slice.hpp"

namespace wristlab {

/// "I/N" (1-based I, as schedulers number array tasks) -> WorkSlice{I-1, N}; throws InputError.
WorkSlice parse_shard(const std::string& spec);

/// The MPI environment of this process. Initialises MPI only when the build has MPI and the
/// process was started by an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE, PMI_SIZE or
/// PMIX_RANK); otherwise it is a single process of rank 0. Finalises MPI on destruction.
class MpiContext {
 public:
  MpiContext(int* argc, char*** argv);
  ~MpiContext();
  MpiContext(const MpiContext&) = delete;
  MpiContext& operator=(const MpiContext&) = delete;

  bool active() const { return active_; }  ///< MPI was initialised
  int rank() const { return rank_; }
  int size() const { return size_; }
  WorkSlice slice() const { return {static_cast<std::size_t>(rank_), static_cast<std::size_t>(size_)}; }

  /// Every rank's string, in rank order, on rank 0 (other ranks get an empty vector).
  std::vector<std::string> gather(const std::string& mine) const;
  /// Waits until every rank is here (nothing without MPI).
  void barrier() const;
  /// Stops all ranks after an error on one of them.
  [[noreturn]] void abort(int code) const;

  /// Whether this build has MPI.
  static bool built_with_mpi();

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

/// A counter shared by all ranks, for dynamic scheduling: next() returns 0, 1, 2, ... over all
/// ranks together, each value to exactly one caller, in the order the calls reach rank 0 (an
/// MPI window on rank 0 and MPI_Fetch_and_op, so no rank has to answer requests: a rank busy
/// with a slow item holds back nobody). Without active MPI it counts locally. Constructed and
/// destroyed collectively (every rank at the same point); next() is thread-safe.
class SharedCounter {
 public:
  explicit SharedCounter(const MpiContext& mpi);
  ~SharedCounter();
  SharedCounter(const SharedCounter&) = delete;
  SharedCounter& operator=(const SharedCounter&) = delete;
  std::size_t next();

 private:
  struct Window;
  std::unique_ptr<Window> window_;
  std::mutex mutex_;
  std::size_t local_ = 0;
};

}  // namespace wristlab
