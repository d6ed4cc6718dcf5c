#include "src/run/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace cosim::app {

namespace {

std::string rate_text(double per_second) {
  char buf[32];
  if (per_second >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.1fM", per_second / 1e6);
  } else if (per_second >= 1e4) {
    std::snprintf(buf, sizeof buf, "%.1fk", per_second / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f", per_second);
  }
  return buf;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

}  // namespace

std::string ProgressBar::format_line(const std::string& label, double time, double end_time, std::int64_t steps,
                                     double elapsed_s, int bar_width) {
  const double fraction = end_time > 0 ? std::clamp(time / end_time, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(std::floor(fraction * bar_width + 1e-9));
  std::string bar(static_cast<std::size_t>(std::max(bar_width, 0)), '.');
  std::fill(bar.begin(), bar.begin() + std::clamp(filled, 0, bar_width), '#');
  const double rate = elapsed_s > 0 ? static_cast<double>(steps) / elapsed_s : 0.0;
  // ETA from the simulated-time rate so far.
  const double eta = fraction > 0 && elapsed_s > 0 ? elapsed_s * (1.0 - fraction) / fraction : NAN;
  char head[96];
  std::snprintf(head, sizeof head, "t %.4g / %.4g s [", time, end_time);
  char tail[96];
  std::snprintf(tail, sizeof tail, "] %5.1f%%  %s steps/s  ETA %s", 100.0 * fraction, rate_text(rate).c_str(),
                duration_text(eta).c_str());
  return (label.empty() ? "" : label + ": ") + head + bar + tail;
}

ProgressBar::ProgressBar(double end_time, ProgressOptions options) : end_time_(end_time), options_(std::move(options)) {
  active_ = options_.enabled && options_.stream && (options_.force || ::isatty(::fileno(options_.stream)) == 1);
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double time, std::int64_t steps) {
  if (!active_ || finished_) return;
  last_time_ = time;
  last_steps_ = steps;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && std::chrono::duration<double>(now - last_draw_).count() < options_.min_interval_s) return;
  last_draw_ = now;
  draw(time, steps);
}

void ProgressBar::draw(double time, std::int64_t steps) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string line = format_line(options_.label, time, end_time_, steps, elapsed, options_.bar_width);
  std::fprintf(options_.stream, "\r%s\x1b[K", line.c_str());
  std::fflush(options_.stream);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (!active_ || finished_) return;
  finished_ = true;
  if (!drawn_ && last_steps_ == 0) return;  // nothing happened: print nothing
  draw(last_time_, last_steps_);
  std::fputc('\n', options_.stream);
  std::fflush(options_.stream);
}

}  // namespace cosim::app
