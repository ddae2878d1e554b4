// wristlab run CONFIG: a redundancy study from its TOML config; numbers first (written
// atomically), plots afterwards (skipped by --no-plots). Progress on stderr.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "wristlab/error.hpp"
#include "wristlab/study.hpp"
#include "wristlab/study_config.hpp"
#include "wristlab/study_report.hpp"

extern char** environ;

namespace wristlab::cli {
namespace {

struct Options {
  std::string config;
  std::string out;
  int threads = 0;
  bool no_plots = false;
};

// Runs argv without a shell; returns the exit status (or -1 when it could not start).
int run_process(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The first interpreter that imports matplotlib: Debian's own, then python3 on PATH.
std::string find_matplotlib_python() {
  for (const char* py : {"/usr/bin/python3", "python3"})
    if (run_process({py, "-c", "import matplotlib"}, true) == 0) return py;
  return {};
}

class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool terminal) : terminal_(terminal) {}
  void operator()(const StudyProgress& p) {
    // Quiet for short runs; then a live line on a terminal, a plain line every 5 s otherwise.
    if (p.elapsed_s < 1.0 || p.total == 0) return;
    const double rate = p.done / p.elapsed_s;
    const double left = rate > 0 ? (p.total - p.done) / rate : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "run: %zu/%zu predictions (%.0f %%), %.1f/s, %.0f s elapsed, ~%.0f s left",
                  p.done, p.total, 100.0 * p.done / p.total, rate, p.elapsed_s, left);
    if (terminal_) {
      std::cerr << '\r' << line << "\033[K" << (p.done == p.total ? "\n" : "") << std::flush;
    } else if (p.done == p.total || p.elapsed_s >= next_plain_) {
      std::cerr << line << '\n';
      next_plain_ = p.elapsed_s + 5.0;
    }
  }

 private:
  bool terminal_;
  double next_plain_ = 0.0;
};

void run(const Options& o) {
  // Everything that can be wrong with the input is found here, before anything is written.
  if (o.threads < 0) throw InputError("--threads must be >= 0 (0: one per hardware thread)");
  StudyConfig config = load_study_config(o.config);
  if (!o.out.empty()) config.output_dir = o.out;

  StudyRunOptions ro;
  ro.threads = o.threads;
  ro.on_progress = ProgressPrinter(isatty(STDERR_FILENO) == 1);
  const StudyResult result = run_study(config, ro);
  write_study_outputs(config, result, config.output_dir);

  int failed = 0;
  for (const PointResult& p : result.points)
    for (const HypothesisResult& h : p.hypotheses) failed += h.failed_targets;
  std::ostringstream msg;
  msg.setf(std::ios::fixed);
  msg.precision(3);
  const std::size_t n = result.points.size() * config.hypotheses.size() * config.targets.count;
  msg << "run: " << n << " predictions (" << result.points.size() << " sweep point"
      << (result.points.size() == 1 ? "" : "s") << " x " << config.hypotheses.size() << " hypotheses x "
      << config.targets.count << " targets) in " << result.wall_seconds << " s on " << result.threads
      << " thread" << (result.threads == 1 ? "" : "s");
  if (failed) msg << ", " << failed << " failed (see report.md)";
  std::cerr << msg.str() << "\nrun: results in " << config.output_dir << " (report.md, summary.json, predictions.csv)\n";

  if (o.no_plots) return;
  // Plots come after the numbers and never change them; a missing matplotlib is reported, not fatal.
  const std::string script = std::string(WRISTLAB_SOURCE_DIR) + "/scripts/plot_study.py";
  const std::string py = find_matplotlib_python();
  if (py.empty()) {
    std::cerr << "run: no plots: no python3 that imports matplotlib (tried /usr/bin/python3, python3); "
                 "install python3-matplotlib or use --no-plots\n";
    return;
  }
  const std::string summary = (std::filesystem::path(config.output_dir) / "summary.json").string();
  if (run_process({py, script, summary, config.output_dir}, false) != 0)
    std::cerr << "run: the plot script failed (the numbers are written)\n";
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "run", "Run a redundancy study (Chapter 3) from a TOML config: predictions, sine fits, verdicts, report, plots");
  sub->add_option("config", o->config, "study config (TOML), e.g. configs/thesis-chapter3.toml")->required();
  sub->add_option("--out", o->out, "output folder (default: the config's output, else results/<study>)");
  sub->add_option("--threads", o->threads, "worker threads (0: one per hardware thread)")->capture_default_str();
  sub->add_flag("--no-plots", o->no_plots, "skip the plots (the numbers are the same)");
  sub->callback([o] { run(*o); });
}

}  // namespace wristlab::cli
