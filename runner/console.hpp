#pragma once
// stderr for people. On a terminal, the progress of a long job (the race, the evolution) is
// one line rewritten in place, with a budget bar; every other message is printed above it.
// When stderr is not a terminal (a file, a pipe, CI), every progress line is a line of its
// own, so logs keep the whole history. Thread-safe; the libraries report through callbacks,
// and the commands print them here.
#include <cstdint>
#include <mutex>
#include <string>

namespace automode::runner {

class Console {
 public:
  // The process's stderr; a terminal when isatty(2) and TERM is not "dumb".
  static Console& err();

  bool terminal() const { return terminal_; }
  // One progress line (no newline at the end): in place on a terminal, after a budget bar
  // of `used` of `total` when total > 0; a line of its own otherwise.
  void progress(const std::string& line, std::int64_t used = 0, std::int64_t total = 0);
  // Whole lines (each ending in '\n'), printed above the progress line.
  void print(const std::string& text);
  // Leaves the progress line as it is and moves below it (the job's last progress).
  void end_progress();

  // "[########............]" of `width` cells, '#' for the part used.
  static std::string bar(std::int64_t used, std::int64_t total, int width = 20);

 private:
  explicit Console(bool terminal) : terminal_(terminal) {}
  ~Console();
  void clear_locked();

  bool terminal_;
  std::mutex mutex_;
  std::string shown_;  // the progress line on screen ("" = none)
};

}  // namespace automode::runner
