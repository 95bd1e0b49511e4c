#include "tests/support/browser.hpp"

#include <fcntl.h>
#include <png.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

namespace automode::testing {

namespace {

using nlohmann::json;

std::string errno_text(int error) { return std::strerror(error); }

// Lookups that never throw nor assert on a message whose shape is not the expected one.
const json* member(const json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

std::string string_member(const json& object, const char* key) {
  const json* value = member(object, key);
  if (value == nullptr) return "";
  return value->is_string() ? value->get<std::string>() : value->dump();
}

// A console argument (a Runtime.RemoteObject) as the console would print it.
std::string remote_object_text(const json& object) {
  if (const json* value = member(object, "value"))
    return value->is_string() ? value->get<std::string>() : value->dump();
  for (const char* key : {"unserializableValue", "description", "type"}) {
    std::string text = string_member(object, key);
    if (!text.empty()) return text;
  }
  return object.dump();
}

// "Uncaught Error: boom\n    at ..." from a Runtime.ExceptionDetails.
std::string exception_text(const json& details) {
  std::string text = string_member(details, "text");
  std::string description;
  if (const json* exception = member(details, "exception"))
    description = remote_object_text(*exception);
  if (description.empty()) return text;
  return text.empty() ? description : text + " " + description;
}

// Chromium's status without reaping it, so that its pid (and process group id) cannot be
// reused before shut_down kills the group.
bool has_exited(pid_t pid, siginfo_t* info) {
  std::memset(info, 0, sizeof *info);
  return ::waitid(P_PID, static_cast<id_t>(pid), info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info->si_pid == pid;
}

// Writing to a pipe whose reader is gone raises SIGPIPE, whose default action would end the
// whole test run: block it on this thread for the write, and swallow the one the write raised.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigemptyset(&sigpipe_);
    sigaddset(&sigpipe_, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &sigpipe_, &previous_);
  }
  ~SigpipeBlocked() {
    if (!was_pending_) {
      sigset_t pending;
      sigpending(&pending);
      if (sigismember(&pending, SIGPIPE) == 1) {
        timespec no_wait{};
        sigtimedwait(&sigpipe_, nullptr, &no_wait);
      }
    }
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  SigpipeBlocked(const SigpipeBlocked&) = delete;
  SigpipeBlocked& operator=(const SigpipeBlocked&) = delete;

 private:
  sigset_t sigpipe_, previous_;
  bool was_pending_ = false;
};

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

int milliseconds_until(std::chrono::steady_clock::time_point deadline) {
  auto left =
      std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return static_cast<int>(std::clamp<long long>(left.count(), 0, INT_MAX));
}

std::string seconds_text(std::chrono::milliseconds duration) {
  const long long ms = duration.count();
  return ms % 1000 == 0 ? std::to_string(ms / 1000) + " s" : std::to_string(ms) + " ms";
}

}  // namespace

std::array<std::uint8_t, 4> Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height ||
      rgba.size() < 4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::out_of_range("Image::at(" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the " + std::to_string(width) + "x" +
                            std::to_string(height) + " image");
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * width + x);
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

Image decode_png(std::string_view bytes) {
  if (bytes.size() < 8) throw std::runtime_error("decode_png: too short for a PNG");
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  // The simplified API keeps libpng's longjmp error handling inside libpng.
  auto fail = [&png](const char* stage) {
    std::string message = "decode_png: " + std::string(stage) + ": " + png.message;
    png_image_free(&png);
    throw std::runtime_error(message);
  };
  if (png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()) == 0) fail("header");
  // A cap so that a corrupt header fails here rather than in a huge allocation.
  constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;
  if (static_cast<std::uint64_t>(png.width) * png.height > kMaxPixels) {
    png_image_free(&png);
    throw std::runtime_error("decode_png: " + std::to_string(png.width) + "x" +
                             std::to_string(png.height) + " is too large");
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr) == 0) fail("pixels");
  png_image_free(&png);
  return image;
}

std::string base64_decode(std::string_view text) {
  std::string out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t bits = 0;
  int bit_count = 0;
  std::size_t digits = 0, padding = 0;
  for (char ch : text) {
    if (ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t') continue;
    if (ch == '=') {
      ++padding;
      continue;
    }
    if (padding > 0) throw std::runtime_error("base64_decode: data after the '=' padding");
    int value;
    if (ch >= 'A' && ch <= 'Z') {
      value = ch - 'A';
    } else if (ch >= 'a' && ch <= 'z') {
      value = ch - 'a' + 26;
    } else if (ch >= '0' && ch <= '9') {
      value = ch - '0' + 52;
    } else if (ch == '+') {
      value = 62;
    } else if (ch == '/') {
      value = 63;
    } else {
      throw std::runtime_error("base64_decode: invalid character (code " +
                               std::to_string(static_cast<unsigned char>(ch)) + ")");
    }
    bits = (bits << 6) | static_cast<std::uint32_t>(value);
    bit_count += 6;
    ++digits;
    if (bit_count >= 8) {
      bit_count -= 8;
      out.push_back(static_cast<char>((bits >> bit_count) & 0xFF));
    }
  }
  // A final group of one digit carries no whole byte; padding, if any, completes the group.
  if (digits % 4 == 1) throw std::runtime_error("base64_decode: truncated final group");
  if (padding > 2 || (padding > 0 && (digits + padding) % 4 != 0))
    throw std::runtime_error("base64_decode: wrong '=' padding");
  return out;
}

std::string find_chromium() {
  if (const char* chosen = std::getenv("AUTOMODE_CHROMIUM"); chosen != nullptr && *chosen != 0)
    return chosen;
  auto executable = [](const std::string& path) {
    struct stat info;
    return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
           ::access(path.c_str(), X_OK) == 0;
  };
  if (executable("/usr/bin/chromium")) return "/usr/bin/chromium";
  const char* path = std::getenv("PATH");
  std::string_view dirs = path != nullptr ? path : "";
  while (!dirs.empty()) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    dirs = colon == std::string_view::npos ? std::string_view() : dirs.substr(colon + 1);
    if (dir.empty()) continue;
    std::string candidate = std::string(dir) + "/chromium";
    if (executable(candidate)) return candidate;
  }
  return "";
}

Browser::Browser(const std::string& chromium, int width, int height,
                 std::chrono::milliseconds timeout)
    : timeout_(timeout) {
  if (chromium.empty())
    throw std::runtime_error("Browser: no chromium binary given (find_chromium() found none)");
  if (width <= 0 || height <= 0)
    throw std::runtime_error("Browser: the window size must be positive, not " +
                             std::to_string(width) + "x" + std::to_string(height));
  try {
    std::string dir =
        (std::filesystem::temp_directory_path() / "automode-chromium-XXXXXX").string();
    if (::mkdtemp(dir.data()) == nullptr)
      throw std::runtime_error("Browser: mkdtemp " + dir + ": " + errno_text(errno));
    temp_dir_ = dir;

    const std::vector<std::string> args = {
        chromium,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--remote-debugging-pipe",
        "--user-data-dir=" + temp_dir_,
        "--window-size=" + std::to_string(width) + "," + std::to_string(height),
        "about:blank"};
    std::vector<char*> argv;
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);

    const std::string log_path = temp_dir_ + "/chromium.log";
    int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log < 0) throw std::runtime_error("Browser: open " + log_path + ": " + errno_text(errno));
    // [0] read end, [1] write end; exec_error reports a failed execv (it closes on success).
    int commands[2] = {-1, -1}, events[2] = {-1, -1}, exec_error[2] = {-1, -1};
    if (::pipe2(commands, O_CLOEXEC) != 0 || ::pipe2(events, O_CLOEXEC) != 0 ||
        ::pipe2(exec_error, O_CLOEXEC) != 0) {
      const int error = errno;
      for (int* fd : {&commands[0], &commands[1], &events[0], &events[1], &exec_error[0],
                      &exec_error[1], &log})
        close_fd(*fd);
      throw std::runtime_error("Browser: pipe: " + errno_text(error));
    }
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // Only async-signal-safe calls from here to execv: the test may have other threads.
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      // Above fd 9 first, so that no dup2 below overwrites a descriptor still to be moved.
      const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
      const int moved[4] = {::fcntl(null, F_DUPFD_CLOEXEC, 10), ::fcntl(log, F_DUPFD_CLOEXEC, 10),
                            ::fcntl(commands[0], F_DUPFD_CLOEXEC, 10),
                            ::fcntl(events[1], F_DUPFD_CLOEXEC, 10)};
      int error = 0;
      if (null < 0 || moved[0] < 0 || moved[1] < 0 || moved[2] < 0 || moved[3] < 0 ||
          ::dup2(moved[0], 0) < 0 || ::dup2(moved[1], 1) < 0 || ::dup2(moved[1], 2) < 0 ||
          ::dup2(moved[2], 3) < 0 || ::dup2(moved[3], 4) < 0) {
        error = errno;
      } else {
        // Nothing else of the test process leaks into the browser (best effort).
        ::close_range(5, ~0U, CLOSE_RANGE_CLOEXEC);
        struct sigaction default_action;
        std::memset(&default_action, 0, sizeof default_action);
        default_action.sa_handler = SIG_DFL;
        ::sigaction(SIGPIPE, &default_action, nullptr);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        ::execv(argv[0], argv.data());
        error = errno;
      }
      [[maybe_unused]] ssize_t ignored = ::write(exec_error[1], &error, sizeof error);
      ::_exit(127);
    }
    const int fork_error = errno;
    if (pid_ > 0) ::setpgid(pid_, pid_);  // also here, so a kill of the group cannot miss it
    close_fd(commands[0]);
    close_fd(events[1]);
    close_fd(exec_error[1]);
    close_fd(log);
    to_chromium_ = commands[1];
    from_chromium_ = events[0];
    if (pid_ < 0) {
      close_fd(exec_error[0]);
      throw std::runtime_error("Browser: fork: " + errno_text(fork_error));
    }
    int exec_errno = 0;
    ssize_t got;
    do {
      got = ::read(exec_error[0], &exec_errno, sizeof exec_errno);
    } while (got < 0 && errno == EINTR);
    close_fd(exec_error[0]);
    if (got == static_cast<ssize_t>(sizeof exec_errno))
      throw std::runtime_error("Browser: cannot run " + chromium + ": " + errno_text(exec_errno));
    for (int fd : {to_chromium_, from_chromium_})
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);

    auto deadline = [this] { return Clock::now() + timeout_; };
    const json target = command("Target.createTarget", {{"url", "about:blank"}}, false, deadline());
    const std::string target_id = string_member(target, "targetId");
    if (target_id.empty())
      throw std::runtime_error("Browser: Target.createTarget gave no targetId: " + target.dump());
    const json attached = command("Target.attachToTarget",
                                  {{"targetId", target_id}, {"flatten", true}}, false, deadline());
    session_id_ = string_member(attached, "sessionId");
    if (session_id_.empty())
      throw std::runtime_error("Browser: Target.attachToTarget gave no sessionId: " +
                               attached.dump());
    for (const char* domain : {"Runtime.enable", "Log.enable", "Network.enable", "Page.enable"})
      command(domain, json::object(), true, deadline());
    command("Emulation.setDeviceMetricsOverride",
            {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}},
            true, deadline());
  } catch (...) {
    shut_down();
    throw;
  }
}

Browser::~Browser() { shut_down(); }

void Browser::navigate(const std::string& url) {
  const Clock::time_point deadline = Clock::now() + timeout_;
  // Set by record_event, which also runs while the answer to Page.navigate is awaited.
  load_fired_ = false;
  const json result = command("Page.navigate", {{"url", url}}, true, deadline);
  const std::string error = string_member(result, "errorText");
  if (!error.empty()) throw std::runtime_error("Browser: cannot load " + url + ": " + error);
  // No loaderId: a same-document navigation (a #fragment), which fires no load event.
  if (member(result, "loaderId") == nullptr) return;
  while (!load_fired_) {
    const json message = receive(deadline, "Page.loadEventFired of " + url);
    if (member(message, "id") == nullptr) record_event(message);
  }
}

json Browser::evaluate(const std::string& expression) {
  const json answer =
      command("Runtime.evaluate",
              {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}}, true,
              Clock::now() + timeout_);
  if (const json* details = member(answer, "exceptionDetails")) {
    const std::string shown =
        expression.size() > 80 ? expression.substr(0, 77) + "..." : expression;
    throw std::runtime_error("Browser: evaluate(" + shown + "): " + exception_text(*details));
  }
  const json* result = member(answer, "result");
  if (result == nullptr) return nullptr;
  if (const json* value = member(*result, "value")) return *value;
  if (const json* special = member(*result, "unserializableValue")) return *special;
  return nullptr;
}

std::string Browser::screenshot_png() {
  const json answer =
      command("Page.captureScreenshot", {{"format", "png"}}, true, Clock::now() + timeout_);
  const json* data = member(answer, "data");
  if (data == nullptr || !data->is_string())
    throw std::runtime_error("Browser: Page.captureScreenshot gave no data");
  return base64_decode(data->get_ref<const std::string&>());
}

json Browser::command(const std::string& method, const json& params, bool in_session,
                      Clock::time_point deadline) {
  const long long id = next_id_++;
  json message = {{"id", id}, {"method", method}, {"params", params}};
  if (in_session) message["sessionId"] = session_id_;
  send(message, deadline, method);
  for (;;) {
    json reply = receive(deadline, "the answer to " + method);
    const json* reply_id = member(reply, "id");
    if (reply_id == nullptr) {
      record_event(reply);
      continue;
    }
    // Another id is the late answer to a command that timed out: nobody waits for it.
    if (!reply_id->is_number_integer() || reply_id->get<long long>() != id) continue;
    if (const json* error = member(reply, "error")) {
      std::string text = string_member(*error, "message");
      throw std::runtime_error("Browser: " + method +
                               " failed: " + (text.empty() ? error->dump() : text));
    }
    const json* result = member(reply, "result");
    return result != nullptr ? *result : json::object();
  }
}

void Browser::send(const json& message, Clock::time_point deadline, const std::string& what) {
  if (!dead_.empty()) throw std::runtime_error(dead_);
  const std::string text =
      message.dump(-1, ' ', false, json::error_handler_t::replace) + std::string(1, '\0');
  SigpipeBlocked blocked;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(to_chromium_, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EPIPE) {
      dead_ =
          "Browser: chromium closed the DevTools pipe (sending " + what + "): " + death_report();
      throw std::runtime_error(dead_);
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
      throw std::runtime_error("Browser: write to chromium: " + errno_text(errno));
    pollfd ready{to_chromium_, POLLOUT, 0};
    const int polled = ::poll(&ready, 1, milliseconds_until(deadline));
    if (polled < 0 && errno != EINTR)
      throw std::runtime_error("Browser: poll: " + errno_text(errno));
    if (polled == 0) {
      dead_ = "Browser: chromium read no command within " + seconds_text(timeout_) + " (sending " +
              what + "; hung?)";
      throw std::runtime_error(dead_);
    }
  }
}

json Browser::receive(Clock::time_point deadline, const std::string& what) {
  if (!dead_.empty()) throw std::runtime_error(dead_);
  for (;;) {
    const std::size_t end = inbox_.find('\0', inbox_scanned_);
    if (end != std::string::npos) {
      std::string text = inbox_.substr(0, end);
      inbox_.erase(0, end + 1);
      inbox_scanned_ = 0;
      try {
        return json::parse(text);
      } catch (const json::parse_error& e) {
        throw std::runtime_error("Browser: chromium sent a message that is not JSON (" +
                                 std::string(e.what()) + "): " + text.substr(0, 200));
      }
    }
    inbox_scanned_ = inbox_.size();
    pollfd ready{from_chromium_, POLLIN, 0};
    const int polled = ::poll(&ready, 1, milliseconds_until(deadline));
    if (polled < 0 && errno != EINTR)
      throw std::runtime_error("Browser: poll: " + errno_text(errno));
    if (polled == 0) {
      dead_ = "Browser: no word from chromium within " + seconds_text(timeout_) +
              " while waiting for " + what + " (hung?); its log ends with:\n" + log_tail();
      throw std::runtime_error(dead_);
    }
    if (polled < 0) continue;
    char buffer[1 << 16];
    const ssize_t n = ::read(from_chromium_, buffer, sizeof buffer);
    if (n > 0) {
      inbox_.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      dead_ = "Browser: chromium closed the DevTools pipe while we waited for " + what + ": " +
              death_report();
      throw std::runtime_error(dead_);
    } else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      throw std::runtime_error("Browser: read from chromium: " + errno_text(errno));
    }
  }
}

void Browser::record_event(const json& message) {
  const std::string method = string_member(message, "method");
  if (method.empty() || string_member(message, "sessionId") != session_id_) return;
  static const json kNone = json::object();
  const json* found = member(message, "params");
  const json& params = found != nullptr ? *found : kNone;

  if (method == "Page.loadEventFired") {
    load_fired_ = true;
  } else if (method == "Runtime.consoleAPICalled") {
    const std::string type = string_member(params, "type");
    if (type != "error" && type != "warning" && type != "assert") return;
    std::string text = "console." + type + ":";
    if (const json* args = member(params, "args"); args != nullptr && args->is_array())
      for (const json& arg : *args) text += " " + remote_object_text(arg);
    console_.push_back(std::move(text));
  } else if (method == "Runtime.exceptionThrown") {
    const json* details = member(params, "exceptionDetails");
    if (details == nullptr) return;
    std::string text = "exception: " + exception_text(*details);
    const std::string url = string_member(*details, "url");
    if (!url.empty()) {
      // The protocol counts lines and columns from 0; people count from 1.
      auto one_based = [&](const char* key) {
        const json* n = member(*details, key);
        return n != nullptr && n->is_number_integer() ? std::to_string(n->get<long long>() + 1)
                                                      : std::string("?");
      };
      text += " (" + url + ":" + one_based("lineNumber") + ":" + one_based("columnNumber") + ")";
    }
    console_.push_back(std::move(text));
  } else if (method == "Log.entryAdded") {
    const json* entry = member(params, "entry");
    if (entry == nullptr) return;
    const std::string level = string_member(*entry, "level");
    if (level != "warning" && level != "error") return;
    std::string text = "log " + string_member(*entry, "source") + " " + level + ": " +
                       string_member(*entry, "text");
    const std::string url = string_member(*entry, "url");
    if (!url.empty()) text += " (" + url + ")";
    console_.push_back(std::move(text));
  } else if (method == "Network.requestWillBeSent") {
    if (const json* request = member(params, "request"))
      requests_.push_back(string_member(*request, "url"));
  }
}

std::string Browser::death_report() {
  std::string status = "it is still running";
  if (pid_ > 0) {
    // It closes the pipe a moment before it exits.
    const Clock::time_point until = Clock::now() + std::chrono::seconds(2);
    siginfo_t info;
    bool exited = has_exited(pid_, &info);
    while (!exited && Clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      exited = has_exited(pid_, &info);
    }
    if (exited && info.si_code == CLD_EXITED)
      status = "it exited with status " + std::to_string(info.si_status);
    else if (exited)
      status = "it was killed by signal " + std::to_string(info.si_status) + " (" +
               strsignal(info.si_status) + ")";
  }
  return status + "; its log ends with:\n" + log_tail();
}

std::string Browser::log_tail() const {
  constexpr std::streamoff kTail = 2000;
  std::ifstream in(temp_dir_ + "/chromium.log", std::ios::binary);
  if (!in) return "(no log)";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = std::max<std::streamoff>(0, size - kTail);
  in.seekg(start);
  std::string tail(static_cast<std::size_t>(size - start), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  // Start at a whole line when cut.
  if (start > 0) {
    const std::size_t newline = tail.find('\n');
    if (newline != std::string::npos) tail.erase(0, newline + 1);
  }
  return tail.empty() ? "(empty log)" : tail;
}

void Browser::shut_down() noexcept {
  if (pid_ > 0 && dead_.empty() && to_chromium_ >= 0) {
    try {
      command("Browser.close", json::object(), false, Clock::now() + std::chrono::seconds(5));
    } catch (...) {
      // It may close the pipe before it answers; it is killed below if it lingers.
    }
  }
  close_fd(to_chromium_);  // EOF on its fd 3 also tells it to quit
  if (pid_ > 0) {
    // A browser that stopped answering is not waited for.
    const Clock::time_point until =
        Clock::now() + (dead_.empty() ? std::chrono::seconds(10) : std::chrono::seconds(0));
    siginfo_t info;
    while (!has_exited(pid_, &info) && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // Its renderer and helper processes share its process group; nothing else is in it.
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    int status;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  close_fd(from_chromium_);
  if (!temp_dir_.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(temp_dir_, ignored);
    temp_dir_.clear();
  }
}

}  // namespace automode::testing
