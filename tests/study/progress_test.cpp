// Progress lines of a running study: the text, quiet short runs, live lines on a terminal,
// plain lines every 5 s otherwise.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "wristlab/study/progress.hpp"

namespace wristlab {
namespace {

TEST(ProgressLine, NamesDoneTotalRateAndTimeLeft) {
  EXPECT_EQ(progress_line("run", {120, 480, 2.0}),
            "run: 120/480 predictions (25 %), 60.0/s, 2 s elapsed, ~6 s left");
}

struct Captured {
  std::vector<std::string> writes;
  ProgressPrinter printer(bool terminal) {
    return ProgressPrinter("run", terminal, [this](std::string_view s) { writes.emplace_back(s); });
  }
};

TEST(ProgressPrinter, IsQuietDuringTheFirstSecond) {
  Captured c;
  ProgressPrinter p = c.printer(false);
  p({10, 100, 0.5});
  p({100, 100, 0.9});
  EXPECT_TRUE(c.writes.empty());
}

TEST(ProgressPrinter, PlainLinesEveryFiveSecondsAndAtTheEnd) {
  Captured c;
  ProgressPrinter p = c.printer(false);
  for (double t : {1.0, 2.0, 5.9, 6.0, 7.0}) p({static_cast<std::size_t>(10 * t), 100, t});
  p({100, 100, 8.0});
  ASSERT_EQ(c.writes.size(), 3u);
  EXPECT_EQ(c.writes[0], "run: 10/100 predictions (10 %), 10.0/s, 1 s elapsed, ~9 s left\n");
  EXPECT_EQ(c.writes[1], "run: 60/100 predictions (60 %), 10.0/s, 6 s elapsed, ~4 s left\n");
  EXPECT_EQ(c.writes[2], "run: 100/100 predictions (100 %), 12.5/s, 8 s elapsed, ~0 s left\n");
}

TEST(ProgressPrinter, TerminalLinesAreRewrittenInPlace) {
  Captured c;
  ProgressPrinter p = c.printer(true);
  p({50, 100, 1.0});
  p({100, 100, 2.0});
  ASSERT_EQ(c.writes.size(), 2u);
  EXPECT_EQ(c.writes[0], "\rrun: 50/100 predictions (50 %), 50.0/s, 1 s elapsed, ~1 s left\033[K");
  EXPECT_EQ(c.writes[1], "\rrun: 100/100 predictions (100 %), 50.0/s, 2 s elapsed, ~0 s left\033[K\n");
}

}  // namespace
}  // namespace wristlab
