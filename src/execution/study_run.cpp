#include "wristlab/execution/study_run.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include "wristlab/common/error.hpp"
#include "wristlab/execution/journal.hpp"
#include "wristlab/study/report.hpp"

namespace wristlab {
namespace {

namespace fs = std::filesystem;

StudyRunOptions run_options(const StudyExecutionOptions& o, std::atomic<std::size_t>& started) {
  StudyRunOptions ro;
  ro.threads = o.threads;
  ro.on_progress = o.on_progress;
  ro.stop_requested = [stop = o.stop, max = o.max_new_items, &started] {
    if (stop && stop->load()) return true;
    return max > 0 && started++ >= max;
  };
  return ro;
}

// "journal-rank-R.txt" (an MPI rank's journal) -> true.
bool is_rank_journal(const std::string& f) {
  const std::string pre = "journal-rank-", suf = ".txt";
  if (f.rfind(pre, 0) != 0 || f.size() <= pre.size() + suf.size() || !f.ends_with(suf)) return false;
  const std::string r = f.substr(pre.size(), f.size() - pre.size() - suf.size());
  return r.find_first_not_of("0123456789") == std::string::npos;
}

// Every journal of the output folder: journal.txt and the MPI ranks' journal-rank-R.txt.
std::vector<std::string> journal_files(const StudyConfig& c) {
  std::vector<std::string> out;
  if (!fs::is_directory(c.output_dir)) return out;
  for (const auto& entry : fs::directory_iterator(c.output_dir)) {
    const std::string f = entry.path().filename().string();
    if (f == "journal.txt" || is_rank_journal(f)) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The finished items of every journal of the output folder (whatever split wrote them).
std::map<std::size_t, Prediction> read_all_journals(const StudyConfig& c) {
  std::map<std::size_t, Prediction> out;
  for (const std::string& f : journal_files(c))
    for (auto& [i, p] : read_journal(f, study_fingerprint(c))) out.emplace(i, std::move(p));
  return out;
}

void remove_journals(const StudyConfig& c) {
  for (const std::string& f : journal_files(c)) {
    std::error_code ec;
    fs::remove(f, ec);
  }
}

// "shard-I-of-N.txt" -> (I, N); nothing for other names.
std::optional<std::pair<std::size_t, std::size_t>> shard_name(const std::string& f) {
  const std::string pre = "shard-", mid = "-of-", suf = ".txt";
  if (f.rfind(pre, 0) != 0 || f.size() < pre.size() + suf.size() || !f.ends_with(suf)) return std::nullopt;
  const std::string body = f.substr(pre.size(), f.size() - pre.size() - suf.size());
  const auto at = body.find(mid);
  if (at == std::string::npos) return std::nullopt;
  const std::string i = body.substr(0, at), n = body.substr(at + mid.size());
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() < 10 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(i) || !digits(n)) return std::nullopt;
  return std::pair{std::stoul(i), std::stoul(n)};
}

void parse_items(const std::string& text, const std::string& where, std::map<std::size_t, Prediction>& out) {
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    const auto space = line.find(' ');
    if (space == std::string::npos) throw InputError(where + ": malformed record");
    out[std::stoul(line.substr(0, space))] = parse_prediction(line.substr(space + 1), where);
  }
}

// Writes all of `text` to a pipe (retrying short writes and signals).
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The study's items computed by `n` forked workers (worker w: items i with i mod n = w, one
// thread), each sending "index prediction" lines through a pipe; the parent journals them as
// they arrive. Items the workers did not send (a worker died) are left out of `finished`.
void run_in_workers(const StudyConfig& c, const StudyExecutionOptions& o, int n, Journal& journal,
                    const std::map<std::size_t, Prediction>& earlier, std::map<std::size_t, Prediction>& finished) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::size_t items = study_items(c);
  finished = earlier;
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    std::string pending;
  };
  std::vector<Worker> workers;
  std::fflush(nullptr);  // nothing buffered is written twice by the children
  for (int w = 0; w < n; ++w) {
    int fds[2];
    if (::pipe(fds) != 0) throw NumericalError(std::string("worker processes: pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw NumericalError(std::string("worker processes: fork: ") + std::strerror(errno));
    if (pid == 0) {
      // The worker: its slice on one thread, each item sent as soon as it is done.
      ::close(fds[0]);
      for (const Worker& other : workers) ::close(other.fd);
      StudyRunOptions ro;
      ro.threads = 1;
      ro.slice = {static_cast<std::size_t>(w), static_cast<std::size_t>(n)};
      ro.finished = &finished;
      ro.stop_requested = [stop = o.stop] { return stop && stop->load(); };
      bool ok = true;
      ro.on_item_done = [&ok, fd = fds[1]](std::size_t i, const Prediction& p) {
        ok = write_all(fd, std::to_string(i) + ' ' + serialize_prediction(p) + '\n') && ok;
      };
      int code = 0;
      try {
        run_study(c, ro);
      } catch (...) {
        code = 3;
      }
      ::close(fds[1]);
      ::_exit(ok ? code : 4);
    }
    ::close(fds[1]);
    workers.push_back({pid, fds[0], ""});
  }
  // The parent: read every worker's lines until all pipes are closed.
  std::size_t open = workers.size();
  char buffer[65536];
  auto last_progress = Clock::now();
  while (open > 0) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers)
      if (w.fd >= 0) fds.push_back({w.fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), 250);
    if (ready < 0 && errno != EINTR) throw NumericalError(std::string("worker processes: poll: ") + std::strerror(errno));
    for (Worker& w : workers) {
      if (w.fd < 0) continue;
      const auto it = std::find_if(fds.begin(), fds.end(), [&](const pollfd& p) { return p.fd == w.fd; });
      if (it == fds.end() || !(it->revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = ::read(w.fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        ::close(w.fd);
        w.fd = -1;
        --open;
        continue;
      }
      w.pending.append(buffer, static_cast<std::size_t>(got));
      std::size_t start = 0, end;
      while ((end = w.pending.find('\n', start)) != std::string::npos) {
        const std::string line = w.pending.substr(start, end - start);
        start = end + 1;
        const auto space = line.find(' ');
        if (space == std::string::npos) throw NumericalError("worker processes: malformed record");
        const std::size_t i = std::stoul(line.substr(0, space));
        const Prediction p = parse_prediction(line.substr(space + 1), "worker process");
        journal.record(i, p);
        finished[i] = p;
      }
      w.pending.erase(0, start);
    }
    if (o.on_progress && Clock::now() - last_progress > std::chrono::milliseconds(250)) {
      o.on_progress({finished.size(), items, std::chrono::duration<double>(Clock::now() - t0).count()});
      last_progress = Clock::now();
    }
  }
  for (const Worker& w : workers) {
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

}  // namespace

int worker_processes(const StudyConfig& c, const StudyExecutionOptions& o) {
  if (o.processes >= 1) return o.processes;
  const unsigned hw = std::max(std::thread::hardware_concurrency(), 1u);
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(hw);
  for (const HypothesisRun& h : c.hypotheses)
    if (h.traits.serial_solver) return threads;
  return 1;
}

std::string study_fingerprint(const StudyConfig& c) {
  return fingerprint(std::string("wristlab ") + WRISTLAB_VERSION + "\n" + c.text);
}

std::string journal_path(const StudyConfig& c) { return (fs::path(c.output_dir) / "journal.txt").string(); }

std::string rank_journal_path(const StudyConfig& c, int rank) {
  return (fs::path(c.output_dir) / ("journal-rank-" + std::to_string(rank) + ".txt")).string();
}

std::string shard_path(const StudyConfig& c, const WorkSlice& s) {
  return (fs::path(c.output_dir) / ("shard-" + std::to_string(s.part + 1) + "-of-" +
                                    std::to_string(s.parts) + ".txt")).string();
}

StudyExecutionSummary execute_study(const StudyConfig& c, const StudyExecutionOptions& o) {
  StudyExecutionSummary out;
  const std::size_t items = study_items(c);
  std::atomic<std::size_t> started{0};
  StudyRunOptions ro = run_options(o, started);

  // Over MPI: the ranks take items from a shared counter as they become free (dynamic
  // scheduling), each journals what it finishes in its own file, and rank 0 gathers the
  // predictions and finishes the study.
  if (o.mpi && o.mpi->active() && o.mpi->size() > 1) {
    const MpiContext& mpi = *o.mpi;
    // Every rank reads the same journals (any earlier split: one process or any rank count)
    // before any rank writes, so all agree on what is left.
    if (!o.resume && mpi.rank() == 0) remove_journals(c);
    std::map<std::size_t, Prediction> earlier;
    if (o.resume) earlier = read_all_journals(c);
    mpi.barrier();
    Journal journal(rank_journal_path(c, mpi.rank()), study_fingerprint(c), o.resume);
    ro.finished = &earlier;
    ro.on_item_done = [&journal](std::size_t i, const Prediction& p) { journal.record(i, p); };
    StudyResult mine;
    {
      SharedCounter counter(mpi);
      ro.deal = [&counter] { return counter.next(); };
      mine = run_study(c, ro);
    }
    std::ostringstream computed;
    for (std::size_t i = 0; i < items; ++i) {
      const Prediction& p = mine.item(i);
      if (earlier.count(i) || p.reason == kNotComputedHere) continue;
      computed << i << ' ' << serialize_prediction(p) << '\n';
    }
    const std::vector<std::string> all = mpi.gather(computed.str());
    if (mpi.rank() != 0) {
      out.outcome = StudyExecutionSummary::Outcome::kOtherRank;
      return out;
    }
    std::map<std::size_t, Prediction> finished = earlier;
    for (std::size_t r = 0; r < all.size(); ++r) parse_items(all[r], "MPI rank " + std::to_string(r), finished);
    StudyRunOptions merge;
    merge.threads = o.threads;
    merge.finished = &finished;
    merge.stop_requested = [] { return true; };  // nothing is computed here
    out.result = run_study(c, merge);
    out.file = journal.path();
    if (!out.result.complete) {  // stopped early (Ctrl-C, max_new_items): the journals hold the rest
      out.outcome = StudyExecutionSummary::Outcome::kInterrupted;
      return out;
    }
    out.result.reused = earlier.size();
    out.result.computed = finished.size() - earlier.size();
    write_study_outputs(c, out.result, c.output_dir);
    remove_journals(c);
    return out;
  }

  // One process, or one shard: every finished item goes to the journal as it completes.
  const std::string file = o.shard ? shard_path(c, *o.shard) : journal_path(c);
  if (!o.shard && !o.resume) remove_journals(c);
  Journal journal(file, study_fingerprint(c), o.resume);
  // Resuming a run of MPI ranks (any number): their journals count too.
  std::map<std::size_t, Prediction> earlier = journal.finished();
  if (!o.shard && o.resume) earlier.merge(read_all_journals(c));
  if (o.shard) ro.slice = *o.shard;
  ro.finished = &earlier;
  ro.on_item_done = [&journal](std::size_t i, const Prediction& p) { journal.record(i, p); };
  // Hypotheses that serialise (Ipopt) run in worker processes; the parent then computes only
  // what they left (nothing, unless a worker died) and fits the curves.
  std::map<std::size_t, Prediction> from_workers;
  const int processes = o.shard ? 1 : worker_processes(c, o);
  const auto t0 = std::chrono::steady_clock::now();
  if (processes > 1) {
    run_in_workers(c, o, processes, journal, earlier, from_workers);
    ro.finished = &from_workers;
    out.processes = processes;
  }
  out.result = run_study(c, ro);
  if (processes > 1) {
    // Report the workers' run as this process's: its wall time, what it computed and reused.
    out.result.threads = processes;
    out.result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.result.reused = earlier.size();
    out.result.computed = from_workers.size() - earlier.size() + out.result.computed;
  }
  out.file = file;
  const bool slice_done = [&] {
    for (std::size_t i = 0; i < items; ++i)
      if (ro.slice.owns(i) && out.result.item(i).reason == kNotComputedHere && !earlier.count(i))
        return false;
    return true;
  }();
  if (!slice_done) {
    out.outcome = StudyExecutionSummary::Outcome::kInterrupted;
    return out;
  }
  if (o.shard) {
    out.outcome = StudyExecutionSummary::Outcome::kShardWritten;
    return out;
  }
  write_study_outputs(c, out.result, c.output_dir);
  journal.remove();
  remove_journals(c);
  return out;
}

StudyResult merge_study_shards(const StudyConfig& c, int threads) {
  std::map<std::size_t, Prediction> finished;
  std::size_t parts = 0;
  std::vector<bool> seen;
  if (!fs::is_directory(c.output_dir)) throw InputError(c.output_dir + ": no such folder (no shards to merge)");
  for (const auto& entry : fs::directory_iterator(c.output_dir)) {
    const auto shard = shard_name(entry.path().filename().string());
    if (!shard) continue;
    const auto [i, n] = *shard;
    if (parts == 0) {
      parts = n;
      seen.assign(n, false);
    }
    if (n != parts)
      throw InputError(entry.path().string() + ": a shard of a " + std::to_string(n) +
                       "-way split beside shards of a " + std::to_string(parts) + "-way split");
    if (i < 1 || i > n) throw InputError(entry.path().string() + ": shard number out of range");
    seen[i - 1] = true;
    Journal j(entry.path().string(), study_fingerprint(c), true);  // refuses another config's shard
    for (const auto& [k, p] : j.finished()) finished[k] = p;
  }
  if (parts == 0) throw InputError(c.output_dir + ": no shard files (shard-I-of-N.txt) to merge");
  for (std::size_t i = 0; i < parts; ++i)
    if (!seen[i])
      throw InputError(c.output_dir + ": shard " + std::to_string(i + 1) + " of " + std::to_string(parts) +
                       " is missing (run it with --shard " + std::to_string(i + 1) + "/" +
                       std::to_string(parts) + ")");
  StudyRunOptions ro;
  ro.threads = threads;
  ro.finished = &finished;
  ro.slice = {0, 1};
  // Nothing is computed: a missing item stays "not computed" and is reported.
  ro.stop_requested = [] { return true; };
  StudyResult r = run_study(c, ro);
  if (!r.complete) {
    const std::size_t missing = study_items(c) - r.reused;
    throw InputError(c.output_dir + ": the shards hold " + std::to_string(r.reused) + " of " +
                     std::to_string(study_items(c)) + " predictions (" + std::to_string(missing) +
                     " missing: finish the incomplete shard with --resume)");
  }
  write_study_outputs(c, r, c.output_dir);
  return r;
}

}  // namespace wristlab
