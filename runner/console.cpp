#include "runner/console.hpp"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace automode::runner {

namespace {
bool stderr_is_a_terminal() {
  const char* term = std::getenv("TERM");
  return ::isatty(STDERR_FILENO) == 1 && (term == nullptr || std::strcmp(term, "dumb") != 0);
}
// The terminal's width in columns (80 when it cannot be read): a progress line longer than
// that would wrap, and rewriting it would leave its first rows behind.
std::size_t terminal_width() {
  winsize size{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 1) return size.ws_col;
  return 80;
}

}  // namespace

Console& Console::err() {
  static Console console(stderr_is_a_terminal());
  return console;
}

Console::~Console() { end_progress(); }

std::string Console::bar(std::int64_t used, std::int64_t total, int width) {
  const double part = total > 0 ? static_cast<double>(used) / static_cast<double>(total) : 0.0;
  int filled = static_cast<int>(part * width + 0.5);
  if (filled < 0) filled = 0;
  if (filled > width) filled = width;
  std::string out = "[";
  for (int k = 0; k < width; ++k) out.push_back(k < filled ? '#' : '.');
  out.push_back(']');
  return out;
}

void Console::clear_locked() {
  // Back to the start of the line and erase it ("\x1b[K": erase to the end of the line).
  if (!shown_.empty()) std::fputs("\r\x1b[K", stderr);
}

void Console::progress(const std::string& line, std::int64_t used, std::int64_t total) {
  const std::lock_guard lock(mutex_);
  if (!terminal_) {
    std::fputs(line.c_str(), stderr);
    std::fputc('\n', stderr);
    return;
  }
  clear_locked();
  shown_ = total > 0 ? fmt::format("{} {}", bar(used, total), line) : line;
  // One row at most: cut to the width (less one column, so the cursor stays on the row).
  const std::size_t width = terminal_width() - 1;
  if (shown_.size() > width) shown_.resize(width);
  std::fputs(shown_.c_str(), stderr);
  std::fflush(stderr);
}

void Console::print(const std::string& text) {
  const std::lock_guard lock(mutex_);
  if (!terminal_ || shown_.empty()) {
    std::fputs(text.c_str(), stderr);
    return;
  }
  clear_locked();
  std::fputs(text.c_str(), stderr);
  std::fputs(shown_.c_str(), stderr);  // the progress line again, below
  std::fflush(stderr);
}

void Console::end_progress() {
  const std::lock_guard lock(mutex_);
  if (terminal_ && !shown_.empty()) std::fputs("\n", stderr);
  shown_.clear();
}

}  // namespace automode::runner
