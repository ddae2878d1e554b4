// wristlab run CONFIG and wristlab merge CONFIG: a redundancy study from its TOML config;
// numbers first (written atomically), plots afterwards (skipped by --no-plots). Progress on
// stderr. Ctrl-C stops starting new work; what was finished stays in the journal.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "plots.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/execution/distributed.hpp"
#include "wristlab/execution/study_run.hpp"
#include "wristlab/study/analysis.hpp"
#include "wristlab/study/config.hpp"
#include "wristlab/study/progress.hpp"
#include "wristlab/study/runner.hpp"

namespace wristlab::cli {
// Named, not anonymous: the command line compiles as one translation unit (a unity build).
namespace run_command {

struct Options {
  std::string config;
  std::string out;
  int threads = -1;  // -1: the config's `threads`
  int processes = 0;
  bool no_plots = false;
  bool resume = false;
  std::string shard;
};

// Set by SIGINT; the only state a signal handler may touch.
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

void report(const StudyConfig& config, const StudyResult& result, const char* who, int processes = 1) {
  int failed = 0, warned = 0;
  for (const PointResult& p : result.points)
    for (const HypothesisResult& h : p.hypotheses) {
      failed += h.failed_targets;
      warned += h.warning_targets;
    }
  std::ostringstream msg;
  msg.setf(std::ios::fixed);
  msg.precision(3);
  msg << who << ": " << study_items(config) << " predictions (" << result.points.size() << " sweep point"
      << (result.points.size() == 1 ? "" : "s") << " x " << config.hypotheses.size() << " hypotheses x "
      << config.targets.count << " targets";
  if (result.reused) msg << "; " << result.reused << " taken from earlier runs";
  if (processes > 1)
    msg << ") in " << result.wall_seconds << " s on " << processes << " worker processes";
  else
    msg << ") in " << result.wall_seconds << " s on " << result.threads << " thread"
        << (result.threads == 1 ? "" : "s");
  if (warned) msg << ", " << warned << " warnings";
  if (failed) msg << ", " << failed << " failed";
  if (warned || failed) msg << " (see report.md)";
  const StudyAnalyses* a = result.analyses.get();
  if (a && a->estimate)
    msg << "; the estimate included: " << a->estimate->studies << " one-point studies in " << a->estimate->seconds
        << " s";
  std::cerr << msg.str() << "\n";
  if (a && a->sensitivity) {
    // The three largest |elasticities| of the first quantity, per hypothesis.
    const FitQuantity q = config.sensitivity->quantities.front();
    for (const HypothesisRun& h : config.hypotheses) {
      std::vector<const ElasticityRow*> rows;
      for (const ElasticityRow& r : a->sensitivity->rows)
        if (r.hypothesis == h.name && r.quantity == q && std::isfinite(r.elasticity)) rows.push_back(&r);
      std::stable_sort(rows.begin(), rows.end(), [](const ElasticityRow* x, const ElasticityRow* y) {
        return std::abs(x->elasticity) > std::abs(y->elasticity);
      });
      std::ostringstream line;
      line.precision(3);
      line << who << ": " << h.name << " " << to_string(q) << " elasticities:";
      for (std::size_t k = 0; k < std::min<std::size_t>(3, rows.size()); ++k)
        line << (k ? "," : "") << ' ' << rows[k]->parameter << ' ' << rows[k]->elasticity;
      std::cerr << line.str() << "\n";
    }
  }
  if (a && a->estimate) {
    const EstimateSpec& spec = *config.estimate;
    for (const EstimateOutcome& o : a->estimate->outcomes) {
      std::ostringstream line;
      line.precision(4);
      line << who << ": estimate " << spec.hypothesis << " against " << o.target.label << ":";
      for (std::size_t i = 0; i < spec.parameters.size(); ++i) line << ' ' << spec.parameters[i].key << " = " << o.fit.best[i];
      line << ", misfit " << o.fit.misfit << " (from " << o.fit.initial_misfit << "), " << o.fit.evaluations
           << " evaluations, " << o.fit.message;
      std::cerr << line.str() << "\n";
    }
  }
  std::cerr << who << ": results in " << config.output_dir << " (report.md, summary.json, predictions.csv"
            << (a && a->sensitivity ? ", elasticities.csv" : "") << (a && a->estimate ? ", estimate.csv" : "")
            << (config.trials ? ", variability.csv, variability-end.csv" : "") << ")\n";
}

void plots(const StudyConfig& config, const Options& o) {
  if (o.no_plots) return;
  const std::string summary = (std::filesystem::path(config.output_dir) / "summary.json").string();
  draw_plots("plot_study.py", {summary, config.output_dir}, "run");
  if (config.trials) draw_plots("plot_variability.py", {config.output_dir}, "run");
}

void run(const Options& o) {
  // Everything that can be wrong with the input is found here, before anything is written.
  if (o.threads < -1) throw InputError("--threads must be >= 0 (0: one per hardware thread)");
  if (o.processes < 0) throw InputError("--processes must be >= 0 (0: automatic)");
  MpiContext mpi(nullptr, nullptr);
  StudyConfig config = load_study_config(o.config);
  if (!o.out.empty()) config.output_dir = o.out;
  if (o.threads >= 0) config.threads = o.threads;

  StudyExecutionOptions eo;
  eo.threads = config.threads;
  eo.processes = o.processes;
  eo.resume = o.resume;
  if (!o.shard.empty()) {
    if (mpi.active() && mpi.size() > 1) throw InputError("--shard cannot be combined with mpirun");
    eo.shard = parse_shard(o.shard);
  }
  eo.mpi = &mpi;
  if (mpi.rank() == 0)
    eo.on_progress = ProgressPrinter("run", isatty(STDERR_FILENO) == 1,
                                     [](std::string_view text) { std::cerr << text << std::flush; });
  eo.stop = &g_interrupted;
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);

  const StudyExecutionSummary s = execute_study(config, eo);
  using Outcome = StudyExecutionSummary::Outcome;
  switch (s.outcome) {
    case Outcome::kOtherRank: return;
    case Outcome::kInterrupted:
      std::cerr << "run: interrupted; " << s.result.computed + s.result.reused
                << " finished predictions are kept in " << s.file << "; run again with --resume\n";
      std::exit(130);
    case Outcome::kShardWritten:
      std::cerr << "run: shard " << o.shard << " written to " << s.file << "; when every shard is done: "
                << "wristlab merge " << o.config << (o.out.empty() ? "" : " --out " + o.out) << "\n";
      return;
    case Outcome::kWritten:
      report(config, s.result, "run", s.processes);
      plots(config, o);
      return;
  }
}

void merge(const Options& o) {
  if (o.threads < -1) throw InputError("--threads must be >= 0 (0: one per hardware thread)");
  StudyConfig config = load_study_config(o.config);
  if (!o.out.empty()) config.output_dir = o.out;
  if (o.threads >= 0) config.threads = o.threads;
  const StudyResult r = merge_study_shards(config, config.threads);
  report(config, r, "merge");
  plots(config, o);
}

}  // namespace run_command

void add_run_command(CLI::App& app) {
  using namespace run_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "run", "Run a redundancy study (Chapter 3) from a TOML config: predictions, sine fits, verdicts, "
             "report, plots. Under mpirun the work is spread over the ranks.");
  sub->add_option("config", o->config, "study config (TOML), e.g. configs/thesis-chapter3.toml")->required();
  sub->add_option("--out", o->out, "output folder (default: the config's output, else results/<study>)");
  sub->add_option("--threads", o->threads, "worker threads (0: one per hardware thread; default: the config's threads)");
  sub->add_option("--processes", o->processes,
                  "worker processes (0: one per thread when a hypothesis solves with Ipopt, whose "
                  "solver serialises threads; 1: none)")
      ->capture_default_str();
  sub->add_flag("--no-plots", o->no_plots, "skip the plots (the numbers are the same)");
  sub->add_flag("--resume", o->resume, "continue an interrupted run from its journal, recomputing nothing finished");
  sub->add_option("--shard", o->shard, "compute only slice I of N (I/N, 1-based) for a job array; then `merge`");
  sub->callback([o] { run(*o); });
}

void add_merge_command(CLI::App& app) {
  using namespace run_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("merge", "Join the shards of a study run with --shard I/N and write its outputs");
  sub->add_option("config", o->config, "the study config the shards were run with")->required();
  sub->add_option("--out", o->out, "output folder the shards were written to (default: the config's)");
  sub->add_option("--threads", o->threads, "threads for the fits")->capture_default_str();
  sub->add_flag("--no-plots", o->no_plots, "skip the plots");
  sub->callback([o] { merge(*o); });
}

}  // namespace wristlab::cli
