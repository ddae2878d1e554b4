#include "wristlab/execution/study_run.hpp"

#include <filesystem>
#include <sstream>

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

// "index prediction" lines of the items this run computed.
std::string serialize_computed(const StudyResult& r, std::size_t items, const WorkSlice& slice,
                               const std::map<std::size_t, Prediction>* finished) {
  std::ostringstream os;
  for (std::size_t i = 0; i < items; ++i) {
    if (!slice.owns(i) || (finished && finished->count(i))) continue;
    os << i << ' ' << serialize_prediction(r.item(i)) << '\n';
  }
  return os.str();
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

}  // namespace

std::string study_fingerprint(const StudyConfig& c) {
  return fingerprint(std::string("wristlab ") + WRISTLAB_VERSION + "\n" + c.text);
}

std::string journal_path(const StudyConfig& c) { return (fs::path(c.output_dir) / "journal.txt").string(); }

std::string shard_path(const StudyConfig& c, const WorkSlice& s) {
  return (fs::path(c.output_dir) / ("shard-" + std::to_string(s.part + 1) + "-of-" +
                                    std::to_string(s.parts) + ".txt")).string();
}

StudyExecutionSummary execute_study(const StudyConfig& c, const StudyExecutionOptions& o) {
  StudyExecutionSummary out;
  const std::size_t items = study_items(c);
  std::atomic<std::size_t> started{0};
  StudyRunOptions ro = run_options(o, started);

  // Over MPI: each rank computes its slice, rank 0 gathers them and finishes the study.
  if (o.mpi && o.mpi->active() && o.mpi->size() > 1) {
    ro.slice = o.mpi->slice();
    const StudyResult mine = run_study(c, ro);
    const std::vector<std::string> all = o.mpi->gather(serialize_computed(mine, items, ro.slice, nullptr));
    if (o.mpi->rank() != 0) {
      out.outcome = StudyExecutionSummary::Outcome::kOtherRank;
      return out;
    }
    std::map<std::size_t, Prediction> finished;
    for (std::size_t r = 0; r < all.size(); ++r) parse_items(all[r], "MPI rank " + std::to_string(r), finished);
    StudyRunOptions merge;
    merge.threads = o.threads;
    merge.finished = &finished;
    out.result = run_study(c, merge);
    if (!out.result.complete) throw NumericalError("MPI: the ranks' predictions do not cover the study");
    write_study_outputs(c, out.result, c.output_dir);
    return out;
  }

  // One process, or one shard: every finished item goes to the journal as it completes.
  const std::string file = o.shard ? shard_path(c, *o.shard) : journal_path(c);
  Journal journal(file, study_fingerprint(c), o.resume);
  if (o.shard) ro.slice = *o.shard;
  ro.finished = &journal.finished();
  ro.on_item_done = [&journal](std::size_t i, const Prediction& p) { journal.record(i, p); };
  out.result = run_study(c, ro);
  out.file = file;
  const bool slice_done = [&] {
    for (std::size_t i = 0; i < items; ++i)
      if (ro.slice.owns(i) && out.result.item(i).reason == kNotComputedHere &&
          !journal.finished().count(i))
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
