#pragma once
// A one-line progress display on stderr for long runs:
//   t 0.512 / 3.000 s [######..................]  17.1%  12.3k steps/s  ETA 0:42
// redrawn in place ("\r", erase to end of line) at most every min_interval_s (0.1 s)
// of wall time. It prints nothing when disabled or when the stream is not a terminal
// (isatty), so logs, pipes and tests see no control characters; stdout is never
// touched. finish() (or the destructor, e.g. when a run throws) ends the line, so a
// following message starts on a fresh line.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace cosim::app {

struct ProgressOptions {
  bool enabled = true;          // false: never print (e.g. --quiet or --json runs)
  bool force = false;           // print even when the stream is not a terminal (tests)
  double min_interval_s = 0.1;  // least wall time between redraws
  int bar_width = 24;           // characters of the bar
  std::FILE* stream = stderr;
  std::string label;  // printed first, e.g. the scene name
};

class ProgressBar {
 public:
  explicit ProgressBar(double end_time, ProgressOptions options = {});
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Cheap when no redraw is due (one clock read).
  void update(double time, std::int64_t steps);
  // Draws the last state and ends the line; idempotent.
  void finish();
  // Whether anything is printed at all.
  bool active() const { return active_; }

  // The text of one line (no "\r", no escape codes), for tests.
  static std::string format_line(const std::string& label, double time, double end_time, std::int64_t steps,
                                 double elapsed_s, int bar_width);

 private:
  void draw(double time, std::int64_t steps);

  double end_time_;
  ProgressOptions options_;
  bool active_ = false, drawn_ = false, finished_ = false;
  double last_time_ = 0.0;
  std::int64_t last_steps_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace cosim::app
