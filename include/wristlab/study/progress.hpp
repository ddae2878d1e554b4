#pragma once
/// \file study/progress.hpp
/// The progress lines of a running study, as every front end prints them: quiet for the first
/// second, then on a terminal one live line rewritten in place, otherwise a plain line every
/// 5 s and one at the end.

#include <functional>
#include <string>
#include <string_view>

#include "wristlab/study/runner.hpp"

namespace wristlab {

/// "run: 120/504 predictions (24 %), 80.0/s, 1.5 s elapsed, ~4 s left" for `who` = "run".
std::string progress_line(const std::string& who, const StudyProgress& p);

/// A StudyRunOptions::on_progress that writes progress_line()s through `write`.
class ProgressPrinter {
 public:
  /// `terminal`: the output is a terminal (lines are rewritten in place with '\r').
  ProgressPrinter(std::string who, bool terminal, std::function<void(std::string_view)> write);
  void operator()(const StudyProgress& p);

 private:
  std::string who_;
  bool terminal_;
  std::function<void(std::string_view)> write_;
  double next_plain_s_ = 0.0;  ///< elapsed time of the next plain line [s]
};

}  // namespace wristlab
