#pragma once
/// \file execution/study_run.hpp
/// How a study runs at scale: on one process with a journal that makes it resumable, as one
/// shard of several (for a scheduler's job array, joined by merge_study_shards()), or over MPI
/// ranks (dynamic scheduling from a shared counter, a journal per rank, rank 0 gathers the
/// predictions and writes the outputs; --resume continues with any number of ranks). In every case the outputs are
/// those of an uninterrupted single-process run: predictions are deterministic and travel as
/// exact text (17 significant digits).

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "wristlab/execution/distributed.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab {

/// Options of execute_study().
struct StudyExecutionOptions {
  int threads = 0;                 ///< worker threads per process (0: one per hardware thread)
  /// Worker processes of a single-process run (not with a shard or MPI): 0 chooses one per
  /// thread (`threads`) when a hypothesis serialises (HypothesisTraits::serial_solver, i.e. Ipopt
  /// solves), else none; 1 never forks; N > 1 forks N workers of one thread each. Item i goes
  /// to worker i mod N; the parent journals what they send and finishes any item they did not
  /// compute, so the outputs are those of a single-process run for any N.
  int processes = 0;
  bool resume = false;             ///< continue from the journal instead of starting afresh
  std::optional<WorkSlice> shard;  ///< compute one slice and write it as a shard file
  const MpiContext* mpi = nullptr; ///< spread the items over the ranks when active
  std::function<void(const StudyProgress&)> on_progress;
  /// Set (e.g. by a SIGINT handler) to stop starting new items; finished ones stay journaled.
  const std::atomic<bool>* stop = nullptr;
  /// Stop after about this many newly computed items (0: no limit), e.g. for time-boxed jobs;
  /// the run then ends as interrupted and resumes with `resume`.
  std::size_t max_new_items = 0;
};

/// What execute_study() did.
struct StudyExecutionSummary {
  enum class Outcome {
    kWritten,       ///< the study's outputs are written
    kShardWritten,  ///< this shard's predictions are written to `file`
    kInterrupted,   ///< stopped early; the finished items are in the journal `file`
    kOtherRank,     ///< an MPI rank other than 0: its predictions went to rank 0
  };
  Outcome outcome = Outcome::kWritten;
  std::string file;       ///< the journal or shard file
  StudyResult result;     ///< complete when outcome is kWritten
  int processes = 1;      ///< worker processes used (1: none)
};

/// The fingerprint that ties journals and shards to a config (its text and the version).
std::string study_fingerprint(const StudyConfig& config);
/// "<output>/journal.txt".
std::string journal_path(const StudyConfig& config);
/// "<output>/journal-rank-R.txt": the journal of MPI rank R. A resumed run (one process or any
/// number of ranks) takes the items of every journal in the output folder.
std::string rank_journal_path(const StudyConfig& config, int rank);
/// "<output>/shard-I-of-N.txt" (1-based I).
std::string shard_path(const StudyConfig& config, const WorkSlice& slice);

/// The worker processes execute_study() would use for `config` (see StudyExecutionOptions).
int worker_processes(const StudyConfig& config, const StudyExecutionOptions& options);

/// Runs the study as the options say and writes what this process owns.
StudyExecutionSummary execute_study(const StudyConfig& config, const StudyExecutionOptions& options);

/// Joins the shard files of `config`'s output folder (all N of one split, same fingerprint),
/// and writes the study's outputs. Throws InputError naming what is missing or mismatched.
StudyResult merge_study_shards(const StudyConfig& config, int threads);

}  // namespace wristlab
