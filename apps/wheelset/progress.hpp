#pragma once
// A command's progress line on standard error (docs/cli.md): shown on a terminal only, redrawn at most twice a
// second, and erased when the work ends, so that a pipe or a log file receives none of it (a sweep of thousands of
// points had written a line per point into its log).

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <mutex>

namespace wheelset::cli {

class ProgressLine {
 public:
  ProgressLine() : tty_(::isatty(2) != 0), t0_(clock::now()), next_(t0_) {}
  ~ProgressLine() { clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Whether the line is shown at all (standard error is a terminal).
  bool shown() const { return tty_; }
  /// Seconds since the line was made [s].
  double elapsed() const { return std::chrono::duration<double>(clock::now() - t0_).count(); }
  /// Redraws the line with the text text() makes, unless it was drawn less than half a second ago (or is not
  /// shown: text() is not called then). Safe to call from several threads.
  template <class Text>
  void update(Text&& text) {
    if (!tty_) return;
    const std::lock_guard lock(mutex_);
    const auto now = clock::now();
    if (now < next_) return;
    next_ = now + std::chrono::milliseconds(500);
    fmt::print(stderr, "\r\033[K{}", text());
    drawn_ = true;
  }
  /// Erases the line, so that what follows starts on a clean one.
  void clear() {
    const std::lock_guard lock(mutex_);
    if (!drawn_) return;
    fmt::print(stderr, "\r\033[K");
    drawn_ = false;
  }

 private:
  using clock = std::chrono::steady_clock;
  bool tty_, drawn_ = false;
  clock::time_point t0_, next_;
  std::mutex mutex_;
};

}  // namespace wheelset::cli
