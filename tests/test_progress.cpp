// The tools' progress line (apps/progress.hpp): fitted to the width, plain lines off a terminal,
// silent when quiet or short. Times are given, not measured.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "apps/progress.hpp"

using namespace fivebar::cli;

namespace {

ProgressText sample(long done, long total, double seconds) {
  return ProgressText{done, total, seconds, "trials", {"117 validated", "3 reused"}};
}

// What a printer wrote, fed `n` reports one second apart (done = i of n).
std::string printed(bool tty, bool quiet, int width, int n, double step = 1.0) {
  char* buf = nullptr;
  size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  {
    ProgressPrinter p("fivebar-sim", quiet, f, tty ? 1 : 0, width);
    for (int i = 0; i <= n; ++i) p.show(sample(i, n, i * step));
    p.finish();
  }
  std::fclose(f);
  std::string s(buf, size);
  std::free(buf);
  return s;
}

}  // namespace

TEST(Progress, LineFitsEveryWidthAndKeepsTheCounts) {
  for (int w = 20; w <= 300; ++w)
    for (long done : {0L, 1L, 120L, 999999L}) {
      const std::string line = progress_line(sample(done, 999999, 12.5), w, true, "fivebar-sim");
      EXPECT_LE(line.size(), static_cast<size_t>(w - 1)) << w << ": " << line;
      EXPECT_NE(line.find(std::to_string(done) + "/999999"), std::string::npos) << w << ": " << line;
      EXPECT_EQ(line.find('\n'), std::string::npos);
    }
  // Wide: the bar and every part; narrow: the counts alone.
  const std::string wide = progress_line(sample(50, 100, 10), 200, true, "fivebar-sim");
  EXPECT_EQ(wide.rfind("[####################....................] 50/100 trials  117 validated", 0), 0u) << wide;
  EXPECT_NE(wide.find("ETA 10 s  5.0/s"), std::string::npos) << wide;
  EXPECT_EQ(progress_line(sample(50, 100, 10), 20, true, "x"), "50/100 trials");
  EXPECT_EQ(progress_line(sample(50, 100, 10), 8, true, "x"), "50/100 ");
}

TEST(Progress, NoTotalShowsElapsedTime) {
  const ProgressText t{312, 0, 42.4, "iterations", {"objective 1.5 N m"}};
  EXPECT_EQ(progress_line(t, 80, true, "fivebar-plan"), "312 iterations  objective 1.5 N m  42 s");
  EXPECT_EQ(progress_line(t, 80, false, "fivebar-plan"), "fivebar-plan: 312 iterations, objective 1.5 N m, 42 s");
}

TEST(Progress, TerminalRedrawsOneLineFittedToTheWidth) {
  for (int w : {20, 40, 80, 200}) {
    const std::string s = printed(true, false, w, 30, 0.1);
    ASSERT_FALSE(s.empty());
    EXPECT_EQ(s.back(), '\n');
    EXPECT_EQ(s.find('\n'), s.size() - 1) << "one line only";
    size_t from = 0;
    for (size_t cr; (cr = s.find('\r', from)) != std::string::npos; from = cr + 1) {
      const size_t end = std::min(s.find('\r', cr + 1), s.size() - 1);
      EXPECT_LE(end - cr - 1, static_cast<size_t>(w - 1)) << w;
    }
    EXPECT_NE(s.find("30/30 trials"), std::string::npos) << s;  // the last state stays
  }
}

TEST(Progress, NotATerminalWritesAPlainLineEveryTenSeconds) {
  const std::string s = printed(false, false, 0, 35);  // 35 s: lines at 10, 20, 30 s and the last
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_EQ(s,
            "fivebar-sim: 10/35 trials, 117 validated, 3 reused, ETA 25 s, 1.0/s\n"
            "fivebar-sim: 20/35 trials, 117 validated, 3 reused, ETA 15 s, 1.0/s\n"
            "fivebar-sim: 30/35 trials, 117 validated, 3 reused, ETA 5 s, 1.0/s\n"
            "fivebar-sim: 35/35 trials, 117 validated, 3 reused, 1.0/s\n");
}

TEST(Progress, TheLastStateIsWrittenOnce) {
  const std::string s = printed(false, false, 0, 20);  // the last report, at 20 s, is due anyway
  EXPECT_EQ(s,
            "fivebar-sim: 10/20 trials, 117 validated, 3 reused, ETA 10 s, 1.0/s\n"
            "fivebar-sim: 20/20 trials, 117 validated, 3 reused, 1.0/s\n");
}

TEST(Progress, QuietOrShortJobsPrintNothing) {
  EXPECT_EQ(printed(true, true, 80, 30), "");
  EXPECT_EQ(printed(false, true, 80, 30), "");
  EXPECT_EQ(printed(true, false, 80, 9, 0.1), "");   // done in 0.9 s
  EXPECT_EQ(printed(false, false, 80, 9, 1.0), "");  // done in 9 s
  ProgressPrinter quiet("x", true);
  EXPECT_FALSE(quiet.callback<int>([](int) { return ProgressText{}; }));  // no callback at all
}
