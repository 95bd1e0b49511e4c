#include "runner/log.hpp"

#include <fmt/format.h>
#include <spdlog/logger.h>
#include <spdlog/sinks/base_sink.h>

#include <cstdlib>
#include <memory>
#include <mutex>

#include "race/error.hpp"
#include "runner/console.hpp"
#include "sim/error.hpp"

namespace automode::runner {
namespace {

// Prints each message as it was worded: no time stamp, no level tag (the caller's text says
// "warning:" where it is one), through Console so that the progress line stays below.
class ConsoleSink final : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    std::string text(msg.payload.data(), msg.payload.size());
    if (text.empty() || text.back() != '\n') text.push_back('\n');
    Console::err().print(text);
  }
  void flush_() override {}
};

spdlog::logger& logger() {
  static spdlog::logger instance = [] {
    Console::err();  // constructed first, so destroyed after the logger
    spdlog::logger l("automode", std::make_shared<ConsoleSink>());
    l.set_level(spdlog::level::info);
    return l;
  }();
  return instance;
}

constexpr spdlog::level::level_enum kLevels[] = {spdlog::level::err, spdlog::level::warn,
                                                 spdlog::level::info, spdlog::level::debug,
                                                 spdlog::level::trace};

}  // namespace

const char* log_level_name(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::err:
      return "error";
    case spdlog::level::warn:
      return "warn";
    case spdlog::level::info:
      return "info";
    case spdlog::level::debug:
      return "debug";
    case spdlog::level::trace:
      return "trace";
    default:
      return "off";
  }
}

spdlog::level::level_enum parse_log_level(const std::string& text, const std::string& what) {
  for (spdlog::level::level_enum level : kLevels)
    if (text == log_level_name(level)) return level;
  throw Error(
      fmt::format("{}: unknown log level \"{}\" (error, warn, info, debug or trace)", what, text));
}

void init_log() {
  const char* env = std::getenv("AUTOMODE_LOG_LEVEL");
  set_log_level(env == nullptr || *env == '\0' ? spdlog::level::info
                                               : parse_log_level(env, "AUTOMODE_LOG_LEVEL"));
}

void set_log_level(spdlog::level::level_enum level) { logger().set_level(level); }
spdlog::level::level_enum log_level() { return logger().level(); }
bool log_enabled(spdlog::level::level_enum level) { return logger().should_log(level); }

// The text is a message, never a format string: "{}" in a path stays as it is.
void log_error(const std::string& text) { logger().log(spdlog::level::err, "{}", text); }

void log_failure(const std::exception& error) {
  Console::err().end_progress();  // the error starts a line of its own
  const bool ours = dynamic_cast<const Error*>(&error) != nullptr ||
                    dynamic_cast<const race::RaceError*>(&error) != nullptr;
  if (ours)
    log_error(fmt::format("automode: {}", error.what()));
  else
    log_error(fmt::format("automode: internal error: {}", error.what()));
}
void log_warn(const std::string& text) { logger().log(spdlog::level::warn, "{}", text); }
void log_info(const std::string& text) { logger().log(spdlog::level::info, "{}", text); }
void log_debug(const std::string& text) { logger().log(spdlog::level::debug, "{}", text); }
void log_trace(const std::string& text) { logger().log(spdlog::level::trace, "{}", text); }

}  // namespace automode::runner
