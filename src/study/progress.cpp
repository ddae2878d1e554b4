#include "wristlab/study/progress.hpp"

#include <cstdio>

namespace wristlab {
namespace {

constexpr double kQuietS = 1.0;        // no progress for runs shorter than this [s]
constexpr double kPlainEveryS = 5.0;   // spacing of plain (non-terminal) lines [s]

}  // namespace

std::string progress_line(const std::string& who, const StudyProgress& p) {
  const double rate = p.elapsed_s > 0 ? p.done / p.elapsed_s : 0.0;
  const double left = rate > 0 ? (p.total - p.done) / rate : 0.0;
  const double percent = p.total ? 100.0 * p.done / p.total : 100.0;
  char line[160];
  std::snprintf(line, sizeof line, "%s: %zu/%zu predictions (%.0f %%), %.1f/s, %.0f s elapsed, ~%.0f s left",
                who.c_str(), p.done, p.total, percent, rate, p.elapsed_s, left);
  return line;
}

ProgressPrinter::ProgressPrinter(std::string who, bool terminal, std::function<void(std::string_view)> write)
    : who_(std::move(who)), terminal_(terminal), write_(std::move(write)) {}

void ProgressPrinter::operator()(const StudyProgress& p) {
  if (p.elapsed_s < kQuietS || p.total == 0) return;
  const std::string line = progress_line(who_, p);
  if (terminal_) {
    write_("\r" + line + "\033[K" + (p.done == p.total ? "\n" : ""));
  } else if (p.done == p.total || p.elapsed_s >= next_plain_s_) {
    write_(line + "\n");
    next_plain_s_ = p.elapsed_s + kPlainEveryS;
  }
}

}  // namespace wristlab
