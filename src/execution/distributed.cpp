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
  // Serialized: worker threads call MPI (the shared counter) one at a time, under its mutex.
  int provided = 0;
  if (!initialised && MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    throw NumericalError("MPI_Init_thread failed");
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

void MpiContext::barrier() const {
#ifdef WRISTLAB_HAVE_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

#ifdef WRISTLAB_HAVE_MPI
struct SharedCounter::Window {
  MPI_Win win = MPI_WIN_NULL;
  long long* base = nullptr;
};
#else
struct SharedCounter::Window {};
#endif

SharedCounter::SharedCounter([[maybe_unused]] const MpiContext& mpi) {
#ifdef WRISTLAB_HAVE_MPI
  if (!mpi.active() || mpi.size() == 1) return;
  window_ = std::make_unique<Window>();
  const MPI_Aint bytes = mpi.rank() == 0 ? static_cast<MPI_Aint>(sizeof(long long)) : 0;
  if (MPI_Win_allocate(bytes, sizeof(long long), MPI_INFO_NULL, MPI_COMM_WORLD, &window_->base, &window_->win) !=
      MPI_SUCCESS)
    throw NumericalError("MPI_Win_allocate failed (the shared item counter)");
  if (mpi.rank() == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_->win);
    *window_->base = 0;
    MPI_Win_unlock(0, window_->win);
  }
  MPI_Barrier(MPI_COMM_WORLD);  // nobody counts before rank 0 has set the counter
#endif
}

SharedCounter::~SharedCounter() {
#ifdef WRISTLAB_HAVE_MPI
  if (window_) MPI_Win_free(&window_->win);
#endif
}

std::size_t SharedCounter::next() {
  std::lock_guard<std::mutex> lock(mutex_);
#ifdef WRISTLAB_HAVE_MPI
  if (window_) {
    const long long one = 1;
    long long got = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window_->win);
    MPI_Fetch_and_op(&one, &got, MPI_LONG_LONG, 0, 0, MPI_SUM, window_->win);
    MPI_Win_unlock(0, window_->win);
    return static_cast<std::size_t>(got);
  }
#endif
  return local_++;
}

void MpiContext::abort(int code) const {
#ifdef WRISTLAB_HAVE_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace wristlab
