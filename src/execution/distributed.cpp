#include "wristlab/execution/distributed.hpp"

#include <cstdlib>

#include "wristlab/common/error.hpp"

#ifdef WRISTLAB_HAVE_MPI
#include <mpi.h>
#endif

namespace wristlab {

WorkSlice parse_shard(const std::string& spec) {
  const auto slash = spec.find('/');
  std::size_t i = 0, n = 0;
  try {
    std::size_t used_i = 0, used_n = 0;
    if (slash == std::string::npos || spec.find_first_not_of("0123456789/") != std::string::npos)
      throw InputError("");
    i = std::stoul(spec.substr(0, slash), &used_i);
    n = std::stoul(spec.substr(slash + 1), &used_n);
    if (used_i != slash || used_n != spec.size() - slash - 1) throw InputError("");
  } catch (const std::exception&) {
    throw InputError("--shard '" + spec + "': expected I/N, e.g. 2/8");
  }
  if (n < 1 || i < 1 || i > n) throw InputError("--shard '" + spec + "': need 1 <= I <= N");
  return {i - 1, n};
}

bool MpiContext::built_with_mpi() {
#ifdef WRISTLAB_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiContext::MpiContext([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#ifdef WRISTLAB_HAVE_MPI
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") ||
                        std::getenv("PMIX_RANK");
  if (!launched) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised && MPI_Init(argc, argv) != MPI_SUCCESS) throw NumericalError("MPI_Init failed");
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiContext::~MpiContext() {
#ifdef WRISTLAB_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

std::vector<std::string> MpiContext::gather(const std::string& mine) const {
  if (!active_ || size_ == 1) return {mine};
#ifdef WRISTLAB_HAVE_MPI
  const int len = static_cast<int>(mine.size());
  std::vector<int> lens(rank_ == 0 ? size_ : 0);
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets;
  std::string all;
  if (rank_ == 0) {
    int total = 0;
    for (int l : lens) {
      offsets.push_back(total);
      total += l;
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (rank_ == 0)
    for (int r = 0; r < size_; ++r)
      out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lens[r])));
  return out;
#else
  return {mine};
#endif
}

void MpiContext::abort(int code) const {
#ifdef WRISTLAB_HAVE_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace wristlab
