#pragma once
// A minimal headless-Chromium driver for tests: it speaks the DevTools protocol over
// --remote-debugging-pipe (no websockets, no downloads), loads a page, evaluates JavaScript,
// takes PNG screenshots and records the page's console errors and network requests. Plus the
// two decoders a screenshot needs: base64 and PNG (libpng).
//
// Not thread-safe: one Browser belongs to one thread (the one that made it; Chromium is killed
// when that thread ends, see the constructor).
#include <sys/types.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace automode::testing {

// An 8-bit RGBA picture, row-major from the top-left corner: pixel (x, y) is the four bytes
// at rgba[4 * (y * width + x)].
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;

  // {red, green, blue, alpha} of pixel (x, y); throws std::out_of_range outside the image.
  std::array<std::uint8_t, 4> at(int x, int y) const;
};

// Decodes any PNG (palette, grey, 16-bit, with or without alpha) to 8-bit RGBA; throws
// std::runtime_error with libpng's reason on bad or truncated data.
Image decode_png(std::string_view bytes);

// Standard base64 (RFC 4648, '+' and '/'); padding optional, ASCII whitespace skipped. Throws
// std::runtime_error on any other character or on a truncated final group.
std::string base64_decode(std::string_view text);

// The Chromium binary to use: $AUTOMODE_CHROMIUM if set and not empty (returned as it is, so a
// wrong value fails loudly), else /usr/bin/chromium if executable, else the first executable
// `chromium` on $PATH; "" if none.
std::string find_chromium();

class Browser {
 public:
  // Starts `chromium` (fork/exec) with exactly these flags: --headless --no-sandbox
  // --disable-gpu --disable-background-networking --disable-component-update --disable-sync
  // --no-first-run --remote-debugging-pipe --user-data-dir=<a fresh temp folder>
  // --window-size=W,H about:blank. The pipe is on the child's fds 3 (it reads commands) and 4
  // (it writes answers and events); every message is JSON followed by '\0'. Chromium's stdout
  // and stderr go to a log in the temp folder, whose last lines join every error message.
  // It then opens a page (Target.createTarget), attaches to it (flatten: commands carry the
  // sessionId), enables Runtime, Log, Network and Page, and sets the viewport to
  // width x height CSS pixels at deviceScaleFactor 1.
  // `timeout` bounds every wait for an answer or an event (each command, each navigation);
  // the default is 30 s. Throws std::runtime_error if Chromium cannot be started, dies, or
  // does not answer in time; the browser it started is then killed and its folder removed.
  // Once Chromium has died or timed out, every later call throws that same error at once.
  // Chromium runs in a process group of its own and gets SIGKILL if this thread ends first.
  Browser(const std::string& chromium, int width, int height,
          std::chrono::milliseconds timeout = std::chrono::seconds(30));
  // Browser.close, then waits up to 10 s for Chromium to exit (not at all if it died or timed
  // out), then kills its process group (whatever is left of it, always), reaps it and removes
  // the temp folder. Never throws.
  ~Browser();
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  // Page.navigate to `url`, then waits for Page.loadEventFired (within the timeout). Throws
  // std::runtime_error if the navigation fails at once (its errorText, e.g.
  // net::ERR_FILE_NOT_FOUND), on timeout, or if the browser dies.
  void navigate(const std::string& url);

  // Runtime.evaluate with returnByValue and awaitPromise: the value as JSON (undefined is
  // null; NaN, Infinity, -0 and BigInts as their text, e.g. "NaN"). Throws std::runtime_error
  // with the exception's text (e.g. "Uncaught Error: boom ...") if the expression throws or
  // its promise rejects. Also the way to let the page run for a while and collect its events:
  // evaluate("new Promise(r => setTimeout(r, 500))").
  nlohmann::json evaluate(const std::string& expression);

  // Page.captureScreenshot as PNG bytes (decode_png reads them): width x height pixels.
  std::string screenshot_png();

  // What the page reported so far, in arrival order, one entry each (an exception's entry
  // holds its stack, so it may span lines):
  //   "console.<error|warning|assert>: <arguments joined by spaces>"  (Runtime.consoleAPICalled)
  //   "exception: <text> <description> (<url>:<line>:<column>)"  (Runtime.exceptionThrown)
  //   "log <source> <warning|error>: <text> (<url>)"  (Log.entryAdded)
  // Events are read from the pipe only while a call above waits, so an event the page sent
  // after the last call shows up after the next one.
  std::vector<std::string> console_messages() const { return console_; }
  // Every URL of Network.requestWillBeSent, in arrival order (the page itself included).
  std::vector<std::string> requests() const { return requests_; }

 private:
  using Clock = std::chrono::steady_clock;

  // Sends `method` (in the page's session when `in_session`), records the events that arrive
  // meanwhile, and returns the answer's "result"; throws on an error answer.
  nlohmann::json command(const std::string& method, const nlohmann::json& params, bool in_session,
                         Clock::time_point deadline);
  void send(const nlohmann::json& message, Clock::time_point deadline, const std::string& what);
  // The next whole message from Chromium; throws on timeout, EOF or bad JSON.
  nlohmann::json receive(Clock::time_point deadline, const std::string& what);
  void record_event(const nlohmann::json& message);
  // Why the browser is gone: its exit status (waited for briefly) and the end of its log.
  std::string death_report();
  std::string log_tail() const;
  void shut_down() noexcept;

  std::chrono::milliseconds timeout_;
  std::string temp_dir_;  // the user-data-dir, with chromium.log in it
  pid_t pid_ = -1;        // reaped only in shut_down, so its process group id stays ours till then
  int to_chromium_ = -1, from_chromium_ = -1;
  std::string inbox_;              // bytes read but not yet split at '\0'
  std::size_t inbox_scanned_ = 0;  // inbox_[0, inbox_scanned_) holds no '\0'
  std::string dead_;  // set when the pipe broke or timed out: every later call throws it
  long long next_id_ = 1;
  std::string session_id_;
  bool load_fired_ = false;
  std::vector<std::string> console_, requests_;
};

inline constexpr const char* kChromiumMissing =
    "chromium is missing: scripts/setup installs it (Debian package chromium); "
    "AUTOMODE_CHROMIUM names another binary";

}  // namespace automode::testing

// Sets `chromium` to the browser to drive. Without one the test fails when CI=true, since CI
// must run it, and is skipped elsewhere.
#define AUTOMODE_REQUIRE_CHROMIUM(chromium)                          \
  const std::string chromium = ::automode::testing::find_chromium(); \
  do {                                                               \
    if (chromium.empty()) {                                          \
      const char* ci = std::getenv("CI");                            \
      if (ci != nullptr && std::string(ci) == "true")                \
        FAIL() << ::automode::testing::kChromiumMissing;             \
      GTEST_SKIP() << ::automode::testing::kChromiumMissing;         \
    }                                                                \
  } while (false)
