// The progress bar (src/run/progress.cpp): the line's content, silence when the stream is
// not a terminal or the bar is disabled, and the redraw rate limit.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "src/run/progress.hpp"

using cosim::app::ProgressBar;
using cosim::app::ProgressOptions;

namespace {

// Everything written to a tmpfile stream.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

std::size_t count(const std::string& s, char c) {
  std::size_t n = 0;
  for (char x : s) n += x == c;
  return n;
}

}  // namespace

TEST(ProgressBar, FormatLine) {
  const std::string line = ProgressBar::format_line("grasp", 1.5, 3.0, 2000, 10.0, 10);
  EXPECT_EQ(line, "grasp: t 1.5 / 3 s [#####.....]  50.0%  200 steps/s  ETA 0:10");
  EXPECT_EQ(ProgressBar::format_line("", 0.0, 3.0, 0, 0.0, 4), "t 0 / 3 s [....]   0.0%  0 steps/s  ETA --:--");
  const std::string done = ProgressBar::format_line("", 3.0, 3.0, 3000000, 2.0, 4);
  EXPECT_EQ(done, "t 3 / 3 s [####] 100.0%  1.5M steps/s  ETA 0:00");
  EXPECT_NE(ProgressBar::format_line("", 0.001, 3.0, 25000, 1.0, 4).find("25.0k steps/s  ETA 49:59"),
            std::string::npos);
  EXPECT_NE(ProgressBar::format_line("", 0.0001, 3.0, 1, 1.0, 4).find("ETA 8:19:59"), std::string::npos);
}

TEST(ProgressBar, SilentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressOptions o;
    o.stream = f;
    ProgressBar bar(1.0, o);
    EXPECT_FALSE(bar.active());
    for (int i = 0; i < 100; ++i) bar.update(i * 0.01, i);
    bar.finish();
  }
  EXPECT_EQ(contents(f), "");
  std::fclose(f);
}

TEST(ProgressBar, SilentWhenDisabled) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressOptions o;
    o.stream = f;
    o.force = true;
    o.enabled = false;
    ProgressBar bar(1.0, o);
    EXPECT_FALSE(bar.active());
    bar.update(0.5, 10);
  }
  EXPECT_EQ(contents(f), "");
  std::fclose(f);
}

TEST(ProgressBar, RedrawsAtMostAtTheRateLimit) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressOptions o;
    o.stream = f;
    o.force = true;
    o.min_interval_s = 3600.0;  // only the first update draws
    ProgressBar bar(1.0, o);
    EXPECT_TRUE(bar.active());
    for (int i = 1; i <= 10000; ++i) bar.update(i * 1e-4, i);
    bar.finish();
    bar.finish();  // idempotent
  }
  const std::string s = contents(f);
  EXPECT_EQ(count(s, '\r'), 2u) << s;  // first update + finish
  EXPECT_EQ(count(s, '\n'), 1u) << s;
  EXPECT_EQ(s.back(), '\n');
  EXPECT_NE(s.find("t 1 / 1 s"), std::string::npos) << s;  // finish draws the last state
  EXPECT_NE(s.find("\x1b[K"), std::string::npos);
  std::fclose(f);
}

TEST(ProgressBar, DestructorEndsTheLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressOptions o;
    o.stream = f;
    o.force = true;
    ProgressBar bar(2.0, o);
    bar.update(0.5, 100);  // then the run throws
  }
  const std::string s = contents(f);
  EXPECT_EQ(s.back(), '\n');
  EXPECT_NE(s.find("t 0.5 / 2 s"), std::string::npos) << s;
  std::fclose(f);
}
